#include <fmt/format.h>
#include <jig/execution/pacer.h>
#include <jig/robot_executor/teleprog_server.h>
#include <jig/teleprog/cause_table.h>
#include <jig/teleprog/encoding.h>

#include <algorithm>
#include <chrono>
#include <ostream>

namespace jig::robot_executor {

namespace {

// A sample's datagram: RTPS header 20, INFO_DST 16, INFO_TS 12, DATA 24, encapsulation
// and the sequence's length 8, then IP and UDP 28.
constexpr double kSampleWireBytes = teleprog::kSampleBytes + 20 + 16 + 12 + 24 + 8 + 28;

Eigen::Isometry3d At(const Eigen::Vector3d& p) {
  return Eigen::Isometry3d(Eigen::Translation3d(p));
}

// The true site with the tool where the station's model starts it (teleprog::ModelHand):
// placed before the executor takes the tool's position as its first reference.
teleprog::BoltsSite PlacedSite(const teleprog::BoltsLayout& layout) {
  teleprog::BoltsSite site(layout.TrueHoles(), layout.site);
  site.Place(layout.site.box_center + Eigen::Vector3d(-0.2, 0, 0.2), false);
  return site;
}

}  // namespace

double TeleprogSamplePeriod(const link::DdsSizing& sizing) {
  const double budget = sizing.flow_bytes_per_s();
  if (budget <= 0) return 0.1;
  return std::max(0.1, kSampleWireBytes / (0.2 * budget));
}

TeleprogServer::TeleprogServer(dds::Participant& participant, const teleprog::BoltsLayout& layout,
                               TeleprogServerOptions options)
    : site_(PlacedSite(layout)),
      remote_(&site_),
      options_(options),
      channel_(
          participant,
          [this](const teleprog::Command& c) {
            std::lock_guard<std::mutex> lock(mutex_);
            commands_.push_back(c);
          },
          [this](const dds::TeleprogControl& c) {
            std::lock_guard<std::mutex> lock(mutex_);
            controls_.push_back(c);
          }) {
  for (const auto& h : layout.holes) remote_.SetFeature(h.name, At(h.position));
}

void TeleprogServer::Log(const std::string& line) const {
  if (options_.log) *options_.log << "jig-executor: " << line << std::endl;
}

void TeleprogServer::Tick() {
  std::deque<teleprog::Command> commands;
  std::deque<dds::TeleprogControl> controls;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    commands.swap(commands_);
    controls.swap(controls_);
  }
  for (const auto& c : controls) {
    if (c.kind == dds::TeleprogControl::Kind::kResume) {
      remote_.Resume(c.seq);
      Log(fmt::format("resumed: commands from sequence number {} on", c.seq));
    } else {
      remote_.SetFeature(c.feature, At(c.position));
      Log(fmt::format("fixture {} moved to ({:.4f} {:.4f} {:.4f})", c.feature, c.position.x(),
                      c.position.y(), c.position.z()));
    }
  }
  for (const auto& c : commands) {
    ++delivered_;
    const bool again = std::find(seen_.begin(), seen_.end(), c.id) != seen_.end();
    if (again) {
      ++duplicates_;
      Log(fmt::format("command {} delivered again: acknowledged, not run again", c.id));
    } else {
      seen_.push_back(c.id);
    }
    const bool in_window = c.id + 16 >= report_.received_top;
    report_.MarkReceived(c.id);
    receipts_ = kReceiptReports;
    const teleprog::Ack ack = remote_.Submit(c);
    // A new command's arrival is in the report's received mask; a record is needed for
    // what the mask cannot say: a status past received (a duplicate of a command that
    // ran, a withdrawal), or an id too far below the highest.
    if (ack.status != teleprog::Ack::Status::kReceived || !in_window) Record(ack);
  }
  remote_.Step();
  bool urgent = false;
  for (const auto& ack : remote_.TakeAcks()) {
    if (ack.status == teleprog::Ack::Status::kFailed) {
      Log(fmt::format("command {} failed: {} while {}; {}", ack.id, ack.detection.Text(),
                      teleprog::BehaviourStateName(ack.state), teleprog::CauseText(ack.cause)));
      // The report goes at once on its own topic, and again in the next site report.
      failure_bytes_ += channel_.Send(ack);
      ++failure_reports_;
      urgent = true;
    } else if (ack.status == teleprog::Ack::Status::kWithdrawn) {
      Log(fmt::format("command {} withdrawn", ack.id));
    } else if (ack.status == teleprog::Ack::Status::kExecuted) {
      Log(fmt::format("command {} executed", ack.id));
    }
    Record(ack);
  }
  ++ticks_;
  const double t = ticks_ * site_.compliance().dt;
  if (t >= next_sample_ || urgent) {
    next_sample_ = t + options_.sample_period_s;
    SendReport();
  }
}

void TeleprogServer::Record(const teleprog::Ack& ack) {
  // The last word on a command replaces an earlier one not yet sent.
  for (auto& a : report_.acks) {
    if (a.id == ack.id) {
      a = ack;
      return;
    }
  }
  report_.acks.push_back(ack);
}

void TeleprogServer::SendReport() {
  teleprog::SiteReport report = report_;
  report.sample = remote_.Sample();
  report.has_acks = receipts_ > 0 || !report_.acks.empty();
  if (receipts_ > 0) --receipts_;
  // As many records as one sample holds; the rest go with the next.
  std::size_t bytes = teleprog::kSampleBytes + 7;
  std::size_t take = 0;
  while (take < report_.acks.size() &&
         bytes + teleprog::RecordBytes(report_.acks[take]) <= teleprog::kMaxBatchBytes) {
    bytes += teleprog::RecordBytes(report_.acks[take]);
    ++take;
  }
  report.acks.assign(report_.acks.begin(), report_.acks.begin() + take);
  report_.acks.erase(report_.acks.begin(), report_.acks.begin() + take);
  channel_.Send(report);
  ++reports_;
  if (report.has_acks) {
    ++ack_reports_;
    records_ += report.acks.size();
    ack_bytes_ += bytes - teleprog::kSampleBytes;
  }
  if (!report_.acks.empty()) next_sample_ = 0;  // the rest at the next cycle
}

std::string TeleprogServer::AckText() const {
  return fmt::format(
      "{} acknowledgements in {} of {} site reports ({} bytes added to the actual samples), {} "
      "failure reports at once ({} bytes)",
      records_, ack_reports_, reports_, ack_bytes_, failure_reports_, failure_bytes_);
}

long TeleprogServer::Run(const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(site_.compliance().dt / options_.speed));
  auto next = Clock::now();
  long ran = 0;
  while (!stop) {
    Tick();
    ++ran;
    next += period;
    // Behind by more than a few cycles (a loaded machine): catch up without a burst.
    if (Clock::now() - next > 20 * period) next = Clock::now();
    execution::WaitUntil(next);
  }
  return ran;
}

std::string TeleprogServer::TruthText() const {
  std::string text;
  for (const auto& h : site_.holes()) {
    if (!text.empty()) text += ", ";
    text += h.has_bolt ? fmt::format("{} bolt in ({:.1f} mm out)", h.name, h.bolt_out * 1000)
                       : h.name + " empty";
  }
  return text + (site_.carrying() ? "; socket carrying a bolt" : "; socket empty");
}

}  // namespace jig::robot_executor
