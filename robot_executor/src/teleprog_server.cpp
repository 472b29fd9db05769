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

// A sample's datagram: RTPS header 20, INFO_TS 12, DATA 24, encapsulation and the
// sequence's length 8, then IP and UDP 28.
constexpr double kSampleWireBytes = teleprog::kSampleBytes + 20 + 12 + 24 + 8 + 28;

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
    if (std::find(seen_.begin(), seen_.end(), c.id) != seen_.end()) {
      ++duplicates_;
      Log(fmt::format("command {} delivered again: acknowledged, not run again", c.id));
    } else {
      seen_.push_back(c.id);
    }
    channel_.Send(remote_.Submit(c));
  }
  remote_.Step();
  for (const auto& ack : remote_.TakeAcks()) {
    if (ack.status == teleprog::Ack::Status::kFailed) {
      Log(fmt::format("command {} failed: {} while {}; {}", ack.id, ack.detection.Text(),
                      teleprog::BehaviourStateName(ack.state), teleprog::CauseText(ack.cause)));
    } else if (ack.status == teleprog::Ack::Status::kWithdrawn) {
      Log(fmt::format("command {} withdrawn", ack.id));
    } else if (ack.status == teleprog::Ack::Status::kExecuted) {
      Log(fmt::format("command {} executed", ack.id));
    }
    channel_.Send(ack);
  }
  ++ticks_;
  const double t = ticks_ * site_.compliance().dt;
  if (t >= next_sample_) {
    next_sample_ = t + options_.sample_period_s;
    channel_.Send(remote_.Sample());
  }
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
