#include "teleprog_session.h"

#include <fmt/format.h>
#include <jig/dds/link_transport.h>
#include <jig/dds/teleprog_command_conversion.h>
#include <jig/dds/teleprog_control_conversion.h>
#include <jig/teleprog/cause_table.h>

#include <algorithm>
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

// Over a shaped link commands wait to share a sample, five of them at most and never
// longer than 3 s or the motion they belong to (the loop sends what is held once the hand
// rests): the site, which runs a one-way delay behind the hand, would otherwise wait for
// commands it could be running. They are sent again when a site report made after they
// should have arrived does not say they did (or, failing reports, a round trip and 6 s
// later); on loopback every
// command goes at once and is sent again after 2 s.
teleprog::OutboxOptions OutboxFor(const dds::Participant& participant) {
  teleprog::OutboxOptions o;
  if (!participant.sizing().shaped) return o;
  const double rtt = participant.link() ? 2 * participant.link()->max_delay_s() : 0;
  o.hold_s = 3;
  o.resend_s = rtt + 6;
  o.done_resend_s = 3 * (rtt + 6);
  o.rtt_s = rtt;
  // A batch's transmission (0.3 s at 10 kbit/s) and an announcement ahead of it or of the
  // report (about 1 kB, 0.8 s): a report made 2 s past the expected arrival is sure.
  o.arrival_margin_s = 2;
  return o;
}

}  // namespace

TeleprogSession::TeleprogSession(dds::Participant& participant, Printer& printer)
    : printer_(printer),
      layout_(teleprog::DefaultBoltsLayout()),
      station_(layout_.Labels(), Options(layout_)),
      hand_(layout_, teleprog::BoltsPlaybook()),
      participant_(participant),
      outbox_(OutboxFor(participant)),
      channel_(
          participant,
          [this](const teleprog::Ack& ack) {
            std::lock_guard<std::mutex> lock(mutex_);
            acks_.push_back(ack);
          },
          [this](const teleprog::SiteReport& r) {
            std::lock_guard<std::mutex> lock(mutex_);
            last_sample_ = r.sample;
            ++tally_.samples;
            reports_.push_back(r);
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

double TeleprogSession::Start(std::chrono::milliseconds wait, bool move_and_wait) {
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
  move_and_wait_ = move_and_wait;
  tally_.move_and_wait = move_and_wait;
  hand_.set_gated(move_and_wait);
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
  const double t = Now();
  for (const auto& c : commands) {
    outbox_.Add(c, t);
    phase_of_[c.id] = hand_.phase();
  }
  // Move-and-wait waits for each step's commands anyway: nothing is held.
  FlushLocked(t, move_and_wait_);
}

void TeleprogSession::FlushLocked(double t, bool all) {
  const std::vector<teleprog::Command> due = outbox_.Due(t, all);
  if (due.empty()) return;
  tally_.payload += channel_.Send(due);
  tally_.sent += due.size();
  tally_.resends = outbox_.resends();
  tally_.batches = channel_.batches();
  for (const auto& c : due) station_.MarkSent(c.id, t);
}

void TeleprogSession::OnAckLocked(const teleprog::Ack& ack, double t) {
  // A repeat (the failure report's second copy, a duplicate's answer) says nothing new.
  if (!outbox_.OnAck(ack, t)) return;
  ++tally_.acks;
  changed_.notify_all();
  bool failed = false;
  try {
    failed = station_.OnAck(ack, t);
  } catch (const std::exception& e) {
    // A report the history cannot take (a wind-back past a command that ran) is said,
    // never thrown out of the station's thread.
    printer_.JsonEvent({{"event", "teleprogram error"}, {"command", ack.id}, {"error", e.what()}},
                       fmt::format("* command {}: {}", ack.id, e.what()));
    return;
  }
  if (!failed) return;
  // Wound back: the commands after the failing one will never need to arrive.
  for (const auto& e : station_.history()) {
    if (e.status == teleprog::HistoryEntry::Status::kWithdrawn) outbox_.Forget(e.command.id);
  }
  const bool tap_of_search =
      std::find(search_taps_.begin(), search_taps_.end(), ack.id) != search_taps_.end();
  if (tap_of_search && ack.detection.kind == teleprog::ErrorKind::kNoContact) {
    // The bolt went deeper than the box top: this tap is over the hole. Where the site
    // says the tool stopped is where the hole is (at the hole's height).
    Found f;
    f.tap = ack.id;
    f.taps = static_cast<int>(search_taps_.size());
    for (const auto& h : hand_.site().holes()) {
      if (h.name != search_hole_) continue;
      const Eigen::Vector3d at(ack.after.x(), ack.after.y(), h.position.z());
      f.offset = at - h.position;
      f.position = MoveFixtureLocked(search_hole_, f.offset);
    }
    found_ = f;
    printer_.JsonEvent({{"event", "teleprogram found"},
                        {"fixture", search_hole_},
                        {"tap", ack.id},
                        {"position", {f.position.x(), f.position.y(), f.position.z()}},
                        {"offset", {f.offset.x(), f.offset.y(), f.offset.z()}},
                        {"at_s", t}},
                       fmt::format("* tap {} found {} {:.1f} mm {:+.1f} {:+.1f} from the model",
                                   ack.id, search_hole_, f.offset.norm() * 1000,
                                   f.offset.x() * 1000, f.offset.y() * 1000));
    changed_.notify_all();
    return;
  }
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
    for (const auto& report : reports_) {
      for (std::uint32_t id : outbox_.OnReport(report, t)) {
        teleprog::Ack received;
        received.id = id;
        received.status = teleprog::Ack::Status::kReceived;
        station_.OnAck(received, t);
      }
      for (const auto& ack : report.acks) OnAckLocked(ack, t);
    }
    reports_.clear();
    for (const auto& ack : acks_) OnAckLocked(ack, t);
    acks_.clear();
    if (const dds::LinkCounters* counters = participant_.link_counters()) {
      const auto per = counters->PerTopic();
      if (const auto it = per.find(dds::kTeleprogCommandsTopic); it != per.end()) {
        tally_.command_wire_bytes = it->second.wire_tx;
      }
      if (const auto it = per.find(dds::kTeleprogControlTopic); it != per.end()) {
        tally_.control_wire_bytes = it->second.wire_tx;
      }
    }
    // Resends, and the held commands once the hand rests between motions (the last of a
    // motion, the guarded move into a contact and the wrench's run, goes at once), is done
    // or stopped for a failure.
    FlushLocked(t, hand_.resting() || station_.recovering());
    if (station_.recovering() || tally_.done) continue;
    if (!hand_.done()) {
      if (move_and_wait_ && hand_.between_steps()) {
        // Move-and-wait: the step's last motion goes, then the operator waits until the
        // robot's state says every command of it ran.
        SendLocked(station_.Flush(t));
        if (station_.in_flight() == 0 && outbox_.pending() == 0) hand_.Continue();
      }
      // The hand moves in steps of the model's cycle, as many as the wall clock has gone
      // on (a late wake-up is caught up), and the station hears it every 10 ms.
      while (hand_t_ + dt <= t && !hand_.done()) {
        hand_t_ += dt;
        const bool was_between = hand_.between_steps();
        const teleprog::HandSample s = hand_.Tick(hand_t_, dt);
        // The sample that ends a step is heard too: the wrench's run becomes its command
        // only once the station hears it stop, and move-and-wait waits for that command
        // (it went on at once when the step ended between two of the 10 ms samples).
        const bool step_ended = hand_.between_steps() && !was_between;
        if (++hand_ticks_ % 10 == 0 || step_ended) SendLocked(station_.Record(s));
      }
      continue;
    }
    SendLocked(station_.Flush(t));
    FlushLocked(t, true);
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
  return MoveFixtureLocked(name, offset);
}

TeleprogSession::Found TeleprogSession::Search(const std::string& name,
                                               const teleprog::SearchOptions& options,
                                               std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const double t = Now();
  const std::vector<teleprog::Command> taps = station_.Search(name, options, t);
  const int phase =
      tally_.failed && phase_of_.count(*tally_.failed) ? phase_of_[*tally_.failed] : 0;
  search_hole_ = name;
  search_taps_.clear();
  found_.reset();
  for (const auto& c : taps) search_taps_.push_back(c.id);
  // The site accepts commands again from the first tap on; the hand, when resumed, redoes
  // the step that failed (the taps count as its).
  dds::TeleprogControl control;
  control.kind = dds::TeleprogControl::Kind::kResume;
  control.seq = taps.front().seq;
  channel_.Control(control);
  for (const auto& c : taps) {
    outbox_.Add(c, t);
    phase_of_[c.id] = phase;
  }
  FlushLocked(t, true);
  const auto ended = [&] {
    if (found_) return true;
    for (std::uint32_t id : search_taps_) {
      const auto& e = station_.Find(id);
      if (e.status != teleprog::HistoryEntry::Status::kExecuted &&
          e.status != teleprog::HistoryEntry::Status::kWithdrawn &&
          e.status != teleprog::HistoryEntry::Status::kFailed) {
        return false;
      }
    }
    return true;
  };
  if (!changed_.wait_for(lock, timeout, ended) && !ended()) {
    throw std::runtime_error(
        fmt::format("the search for {} did not end within {} s", name, timeout.count() / 1000.0));
  }
  if (!found_) {
    throw std::runtime_error(fmt::format("no hole found within {:.0f} mm of {} ({} taps ran)",
                                         options.radius_m * 1000, name, taps.size()));
  }
  return *found_;
}

Eigen::Vector3d TeleprogSession::MoveFixtureLocked(const std::string& name,
                                                   const Eigen::Vector3d& offset) {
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
