#include "teleprog_session.h"

#include <fmt/format.h>
#include <jig/teleprog/cause_table.h>

#include <stdexcept>

namespace jig::client {

namespace {

Eigen::Isometry3d At(const Eigen::Vector3d& p) {
  return Eigen::Isometry3d(Eigen::Translation3d(p));
}

bool Answered(const teleprog::HistoryEntry& e) {
  using S = teleprog::HistoryEntry::Status;
  return e.status != S::kGenerated && e.status != S::kSent && e.status != S::kReceived;
}

teleprog::StationOptions Options(const teleprog::BoltsLayout& layout) {
  teleprog::StationOptions options;
  options.bolt_length_m = layout.site.bolt_length;
  return options;
}

}  // namespace

TeleprogSession::TeleprogSession(dds::Participant& participant, Printer& printer)
    : printer_(printer),
      layout_(teleprog::DefaultBoltsLayout()),
      station_(layout_.Labels(), Options(layout_)),
      hand_(layout_, teleprog::BoltsPlaybook()),
      channel_(
          participant,
          [this](const teleprog::Ack& ack) {
            std::lock_guard<std::mutex> lock(mutex_);
            acks_.push_back(ack);
          },
          [this](const teleprog::ActualSample& s) {
            std::lock_guard<std::mutex> lock(mutex_);
            last_sample_ = s;
            ++tally_.samples;
          }) {}

TeleprogSession::~TeleprogSession() { Stop(); }

double TeleprogSession::Now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

double TeleprogSession::Connect(std::chrono::milliseconds wait) {
  const auto asked = std::chrono::steady_clock::now();
  if (!channel_.WaitForSite(wait)) {
    throw std::runtime_error(fmt::format(
        "no remote site answered within {} s (is jig-executor --teleprog running on this "
        "domain?)",
        wait.count() / 1000.0));
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
}

double TeleprogSession::Start(std::chrono::milliseconds wait) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tally_.running) throw std::runtime_error("teleprogramming is already running");
    if (station_.started()) {
      throw std::runtime_error("teleprogramming ran in this client already (its history stays)");
    }
  }
  const double matched_s = Connect(wait);
  std::lock_guard<std::mutex> lock(mutex_);
  started_ = std::chrono::steady_clock::now();
  station_.Start(hand_.Tick(0, hand_.site().compliance().dt));
  hand_t_ = 0;
  tally_.running = true;
  stop_ = false;
  thread_ = std::thread([this] { Loop(); });
  return matched_s;
}

void TeleprogSession::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  tally_.running = false;
  changed_.notify_all();
}

void TeleprogSession::SendLocked(const std::vector<teleprog::Command>& commands) {
  for (const auto& c : commands) {
    tally_.payload += channel_.Send(c);
    ++tally_.sent;
    phase_of_[c.id] = hand_.phase();
    station_.MarkSent(c.id, Now());
  }
}

void TeleprogSession::Loop() {
  using Clock = std::chrono::steady_clock;
  const double dt = hand_.site().compliance().dt;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  auto next = Clock::now();
  while (!stop_) {
    next += period;
    if (Clock::now() - next > 20 * period) next = Clock::now();
    std::this_thread::sleep_until(next);
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = Now();
    for (const auto& ack : acks_) {
      ++tally_.acks;
      if (!station_.OnAck(ack, t)) continue;
      ++tally_.errors_detected;
      tally_.failed = ack.id;
      redo_phase_.reset();
      const Json fields = {{"event", "teleprogram failure"},
                           {"command", ack.id},
                           {"detection", ack.detection.Text()},
                           {"direction", ack.detection.DirectionText()},
                           {"state", teleprog::BehaviourStateName(ack.state)},
                           {"cause", teleprog::CauseText(ack.cause)},
                           {"before", {ack.before.x(), ack.before.y(), ack.before.z()}},
                           {"after", {ack.after.x(), ack.after.y(), ack.after.z()}},
                           {"at_s", t}};
      printer_.JsonEvent(
          fields,
          fmt::format("* command {} failed: {} while {}; likely: {}", ack.id, ack.detection.Text(),
                      teleprog::BehaviourStateName(ack.state), teleprog::CauseText(ack.cause)));
      changed_.notify_all();
    }
    acks_.clear();
    if (station_.recovering() || tally_.done) continue;
    if (!hand_.done()) {
      // The hand moves in steps of the model's cycle, as many as the wall clock has gone
      // on (a late wake-up is caught up), and the station hears it every 10 ms.
      while (hand_t_ + dt <= t && !hand_.done()) {
        hand_t_ += dt;
        const teleprog::HandSample s = hand_.Tick(hand_t_, dt);
        if (++hand_ticks_ % 10 == 0) SendLocked(station_.Record(s));
      }
      continue;
    }
    SendLocked(station_.Flush(t));
    bool all = !station_.history().empty();
    for (const auto& e : station_.history()) all = all && Answered(e);
    if (all) {
      tally_.done = true;
      printer_.JsonEvent({{"event", "teleprogram done"}, {"at_s", t}},
                         fmt::format("* teleprogramming done after {:.1f} s", t));
      changed_.notify_all();
    }
  }
}

std::vector<teleprog::HistoryEntry> TeleprogSession::History() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return station_.history();
}

teleprog::HistoryEntry TeleprogSession::Show(std::uint32_t id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return station_.Find(id);
}

std::pair<std::uint32_t, std::size_t> TeleprogSession::Rewind(std::optional<std::uint32_t> id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint32_t target = id ? *id : station_.RewindTarget();
  return {target, station_.Rewind(target)};
}

teleprog::HistoryEntry TeleprogSession::Step(int delta) {
  std::lock_guard<std::mutex> lock(mutex_);
  return station_.Step(delta);
}

void TeleprogSession::Override(std::uint32_t id, bool success) {
  std::lock_guard<std::mutex> lock(mutex_);
  station_.Override(id, success);
  // Redo from the phase of the earliest command said to have failed.
  if (!success && phase_of_.count(id)) {
    redo_phase_ = redo_phase_ ? std::min(*redo_phase_, phase_of_[id]) : phase_of_[id];
  }
}

std::uint16_t TeleprogSession::Resume() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!station_.recovering()) {
    throw std::runtime_error("nothing to resume: no failure was reported");
  }
  int phase = 0;
  if (redo_phase_) {
    phase = *redo_phase_;
  } else if (tally_.failed && phase_of_.count(*tally_.failed)) {
    phase = phase_of_[*tally_.failed];
  }
  hand_.Reset(station_.model(), phase);
  const double t = Now();
  const std::uint16_t seq = station_.Resume(t);
  dds::TeleprogControl control;
  control.kind = dds::TeleprogControl::Kind::kResume;
  control.seq = seq;
  channel_.Control(control);
  station_.Start(hand_.Tick(t, hand_.site().compliance().dt));
  hand_t_ = t;
  redo_phase_.reset();
  changed_.notify_all();
  return seq;
}

void TeleprogSession::SetConservativeness(int level) {
  std::lock_guard<std::mutex> lock(mutex_);
  station_.SetConservativeness(level);
}

int TeleprogSession::conservativeness() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return station_.conservativeness();
}

Eigen::Vector3d TeleprogSession::MoveFixture(const std::string& name,
                                             const Eigen::Vector3d& offset) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string known;
  for (const auto& h : hand_.site().holes()) {
    if (h.name != name) {
      known += (known.empty() ? "" : ", ") + h.name;
      continue;
    }
    const Eigen::Vector3d p = h.position + offset;
    station_.MoveFixture(name, At(p));
    hand_.MoveHole(name, p);
    dds::TeleprogControl control;
    control.kind = dds::TeleprogControl::Kind::kFeature;
    control.feature = name;
    control.position = p;
    channel_.Control(control);
    return p;
  }
  throw std::invalid_argument("no fixture '" + name + "' (known: " + known + ")");
}

bool TeleprogSession::Wait(const std::string& what, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  const int errors = tally_.errors_detected;
  return changed_.wait_for(lock, timeout, [&] {
    if (what == "done") return tally_.done;
    return station_.recovering() || tally_.errors_detected > errors;
  });
}

TeleprogTally TeleprogSession::Tally() const {
  std::lock_guard<std::mutex> lock(mutex_);
  TeleprogTally t = tally_;
  t.recovering = station_.recovering();
  t.commands = station_.history().size();
  t.elapsed_s = tally_.running ? Now() : 0;
  return t;
}

}  // namespace jig::client
