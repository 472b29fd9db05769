#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/teleprog/bolts_task.h>
#include <jig/teleprog/cause_table.h>
#include <jig/teleprog/encoding.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

namespace jig::teleprog {

namespace {

double Smooth(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

Eigen::Isometry3d HoleFrame(const Eigen::Vector3d& p) {
  return Eigen::Isometry3d(Eigen::Translation3d(p));
}

const Eigen::Vector3d kDown(0, 0, -1);

}  // namespace

std::vector<BoltHole> BoltsLayout::TrueHoles() const {
  std::vector<BoltHole> out = holes;
  for (auto& h : out) {
    if (h.name == off_hole) h.position += off;
    if (h.name == stuck_hole) h.stuck = true;
  }
  return out;
}

LabelTable BoltsLayout::Labels() const {
  LabelTable labels;
  for (const auto& h : holes) labels.SetFixture(h.name, HoleFrame(h.position));
  return labels;
}

std::vector<std::string> BoltsLayout::Facts(const BoltsSite& site) {
  std::vector<std::string> facts;
  for (const auto& h : site.holes()) {
    if (h.has_bolt) facts.push_back(h.name + "_has_bolt");
  }
  if (site.carrying()) facts.emplace_back(kSocketHasBolt);
  std::sort(facts.begin(), facts.end());
  return facts;
}

BoltsLayout DefaultBoltsLayout() {
  BoltsLayout layout;
  const double top = layout.site.box_center.z();
  layout.holes = {
      {"Hole1", {0.85, -0.15, top}, true, false, 0},
      {"Hole2", {0.85, 0.15, top}, true, false, 0},
      {"Hole3", {0.95, 0.0, top}, false, false, 0},
  };
  layout.off_hole = "Hole3";
  layout.off = {0.008, 0, 0};
  return layout;
}

std::vector<HandStep> BoltsPlaybook() {
  auto move = [](const std::string& hole, double z, int phase) {
    HandStep s;
    s.kind = HandStep::Kind::kMoveTo;
    s.hole = hole;
    s.offset = {0, 0, z};
    s.phase = phase;
    return s;
  };
  auto descend = [](int phase) {
    HandStep s;
    s.kind = HandStep::Kind::kDescend;
    s.phase = phase;
    return s;
  };
  auto wrench = [](int phase) {
    HandStep s;
    s.kind = HandStep::Kind::kWrench;
    s.seconds = 1.7;
    s.phase = phase;
    return s;
  };
  return {
      move("Hole1", 0.05, 0),
      descend(0),
      wrench(0),
      move("Hole1", 0.1, 0),
      move("Hole3", 0.1, 1),
      move("Hole3", 0.06, 1),
      descend(1),
      wrench(1),
      move("Hole3", 0.1, 1),
      move("Hole2", 0.05, 2),
      descend(2),
      wrench(2),
      move("Hole2", 0.1, 2),
  };
}

ModelHand::ModelHand(const BoltsLayout& layout, std::vector<HandStep> steps, double speed,
                     double reaction_s)
    : model_(layout.holes, layout.site),
      steps_(std::move(steps)),
      speed_(speed),
      reaction_s_(reaction_s) {
  model_.Place(layout.site.box_center + Eigen::Vector3d(-0.2, 0, 0.2), false);
  ref_ = model_.tool();
}

Eigen::Vector3d ModelHand::PointOf(const HandStep& step) const {
  if (step.hole.empty()) return step.point;
  for (const auto& h : model_.holes()) {
    if (h.name == step.hole) return h.position + step.offset;
  }
  return step.point;
}

std::vector<std::string> ModelHand::HoleNames() const {
  std::vector<std::string> names;
  for (const auto& h : model_.holes()) names.push_back(h.name);
  return names;
}

int ModelHand::phase() const {
  if (steps_.empty()) return 0;
  return steps_[std::min(step_, steps_.size() - 1)].phase;
}

void ModelHand::MoveHole(const std::string& name, const Eigen::Vector3d& position) {
  model_.hole(name).position = position;
}

void ModelHand::Reset(const ModelState& state, int phase) {
  for (const auto& name : HoleNames()) {
    BoltHole& h = model_.hole(name);
    h.has_bolt = state.Holds(h.name + "_has_bolt");
    h.bolt_out = 0;
  }
  model_.Place(state.tool, state.Holds(kSocketHasBolt));
  ref_ = state.tool;
  tool_on_ = false;
  step_started_ = false;
  between_ = false;
  wait_s_ = reaction_s_;
  step_ = 0;
  while (step_ < steps_.size() && steps_[step_].phase != phase) ++step_;
}

HandSample ModelHand::Tick(double t_s, double dt) {
  const double preload = model_.compliance().preload_m;
  bool finished = false;
  if (step_ < steps_.size() && !between_ && wait_s_ > 0) {
    wait_s_ -= dt;
  } else if (step_ < steps_.size() && !between_) {
    const HandStep& step = steps_[step_];
    if (!step_started_) {
      step_started_ = true;
      step_t_ = 0;
      contact_t_ = 0;
      from_ = model_.tool();
      if (step.kind == HandStep::Kind::kWrench) {
        model_.StartWrench();
        tool_on_ = true;
      }
    }
    step_t_ += dt;
    switch (step.kind) {
      case HandStep::Kind::kMoveTo: {
        const Eigen::Vector3d target = PointOf(step);
        const double T = std::max(0.2, (target - from_).norm() / speed_);
        ref_ = from_ + Smooth(step_t_ / T) * (target - from_);
        finished = step_t_ >= T + 0.1;
        break;
      }
      case HandStep::Kind::kDescend:
        if (model_.contact() || contact_t_ > 0) {
          contact_t_ += dt;
          ref_ = model_.tool() + kDown * preload;
          finished = contact_t_ >= 0.15;
        } else {
          ref_ = from_ + kDown * (speed_ * step_t_);
        }
        break;
      case HandStep::Kind::kWrench:
        model_.RunWrench(dt);
        ref_ = model_.tool() + kDown * preload;
        finished = step_t_ >= step.seconds;
        if (finished) tool_on_ = false;
        break;
      case HandStep::Kind::kPause:
        finished = step_t_ >= step.seconds;
        break;
    }
  }
  model_.Step(ref_, Eigen::Vector3d::Zero());
  if (finished) {
    ++step_;
    step_started_ = false;
    between_ = gated_;
    wait_s_ = reaction_s_;
  }
  HandSample s;
  s.t_s = t_s;
  s.position = model_.tool();
  s.contact = model_.contact();
  s.gripper_width = model_.gripper_width();
  s.tool_on = tool_on_;
  s.facts = BoltsLayout::Facts(model_);
  return s;
}

LinkModel::LinkModel(double rate_bps, double delay_s, double loss, std::uint64_t seed)
    : rate_bps_(rate_bps), delay_s_(delay_s), loss_(loss), rng_(seed) {}

double LinkModel::Send(double t_s, std::size_t bytes) {
  double start = std::max(t_s, busy_until_);
  for (;;) {
    busy_until_ = start + static_cast<double>(bytes) * 8.0 / rate_bps_;
    bytes_ += bytes;
    if (uniform_(rng_) >= loss_) return busy_until_ + delay_s_;
    // Lost: the reader's negative acknowledgement comes back after a round trip.
    start = std::max(busy_until_ + 2 * delay_s_, busy_until_);
  }
}

namespace {

struct Message {
  enum class Kind { kCommand, kResume, kFixture, kAck, kSample } kind;
  Command command;
  Ack ack;
  ActualSample sample;
  std::uint16_t seq = 0;
  std::string fixture;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct Arrival {
  double t;
  std::size_t order;
  Message message;
  bool operator>(const Arrival& o) const { return t != o.t ? t > o.t : order > o.order; }
};

}  // namespace

BoltsRunResult RunBolts(const BoltsRunOptions& o) {
  BoltsRunResult r;
  const BoltsLayout& layout = o.layout;
  r.errors_injected = (layout.off_hole.empty() ? 0 : 1) + (layout.stuck_hole.empty() ? 0 : 1);
  BoltsSite site(layout.TrueHoles(), layout.site);
  ModelHand hand(layout, BoltsPlaybook());
  hand.set_gated(o.move_and_wait);
  site.Place(hand.site().tool(), false);
  RemoteExecutor remote(&site);
  for (const auto& h : layout.holes) remote.SetFeature(h.name, HoleFrame(h.position));
  StationOptions so;
  so.conservativeness = o.conservativeness;
  so.bolt_length_m = layout.site.bolt_length;
  Station station(layout.Labels(), so);
  LinkModel up(o.rate_bps, o.delay_s, o.loss, o.seed);
  LinkModel down(o.rate_bps, o.delay_s, o.loss, o.seed + 1);
  std::priority_queue<Arrival, std::vector<Arrival>, std::greater<Arrival>> to_remote, to_station;
  std::size_t order = 0;
  std::map<std::uint32_t, int> phase_of;
  std::size_t command_bytes = 0;
  bool corrected = false;
  double act_at = -1;  // when the operator acts on a failure
  std::uint32_t failed = 0;
  const double dt = site.compliance().dt;
  const std::size_t overhead = o.overhead_bytes;
  auto send_down = [&](double t, Message m, std::size_t payload) {
    to_station.push({down.Send(t, payload + overhead), order++, std::move(m)});
  };
  auto send_up = [&](double t, Message m, std::size_t payload) {
    to_remote.push({up.Send(t, payload + overhead), order++, std::move(m)});
  };
  auto send_commands = [&](double t, const std::vector<Command>& commands) {
    for (const Command& c : commands) {
      const std::size_t bytes = EncodeCommand(c).size();
      command_bytes += bytes + o.rtps_bytes;
      r.max_command_bytes = std::max(r.max_command_bytes, static_cast<int>(bytes + o.rtps_bytes));
      phase_of[c.id] = hand.phase();
      Message m{Message::Kind::kCommand, c, {}, {}, 0, ""};
      send_up(t, m, bytes);
      station.MarkSent(c.id, t);
    }
  };
  double t = 0;
  double next_sample = 0;
  double done_at = -1;
  station.Start(hand.Tick(0, dt));
  for (long long tick = 1; t < o.max_s; ++tick) {
    t = tick * dt;
    // Deliveries due now.
    while (!to_remote.empty() && to_remote.top().t <= t) {
      Message m = to_remote.top().message;
      to_remote.pop();
      if (m.kind == Message::Kind::kCommand) {
        Ack ack = remote.Submit(m.command);
        send_down(t, Message{Message::Kind::kAck, {}, ack, {}, 0, ""}, EncodeAck(ack).size());
      } else if (m.kind == Message::Kind::kResume) {
        remote.Resume(m.seq);
      } else if (m.kind == Message::Kind::kFixture) {
        remote.SetFeature(m.fixture, HoleFrame(m.position));
      }
    }
    while (!to_station.empty() && to_station.top().t <= t) {
      Message m = to_station.top().message;
      to_station.pop();
      if (m.kind != Message::Kind::kAck) continue;
      if (station.OnAck(m.ack, t)) {
        ++r.errors_detected;
        failed = m.ack.id;
        act_at = t + o.operator_reaction_s;
        BoltsError e;
        e.command = m.ack.id;
        e.detection = m.ack.detection.Text();
        e.state = BehaviourStateName(m.ack.state);
        e.cause = CauseText(m.ack.cause);
        e.reported_s = t;
        const bool verification = station.Find(failed).command.verification;
        e.commands_after_faulty = verification ? 1 : 0;
        r.errors.push_back(e);
      }
    }
    // The operator acts on a failure: wind back (done), diagnose, edit, resume.
    if (act_at >= 0 && t >= act_at) {
      act_at = -1;
      const HistoryEntry& entry = station.Find(failed);
      int phase = phase_of[failed];
      if (entry.command.verification) {
        // The tap says the unscrew did not work: the last tool_on before it failed.
        for (auto it = station.history().rbegin(); it != station.history().rend(); ++it) {
          if (it->command.id < failed && it->command.type == CommandType::kToolOn) {
            station.Override(it->command.id, false);
            phase = phase_of[it->command.id];
            break;
          }
        }
      } else if (!corrected && !layout.off_hole.empty() && entry.failure &&
                 entry.failure->state == BehaviourState::kInserting) {
        corrected = true;
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        for (const auto& h : layout.holes) {
          if (h.name == layout.off_hole) p = h.position + layout.off;
        }
        station.MoveFixture(layout.off_hole, HoleFrame(p));
        hand.MoveHole(layout.off_hole, p);
        Message m{Message::Kind::kFixture, {}, {}, {}, 0, layout.off_hole, p};
        send_up(t, m, 96);  // a fixture sample of the world model
      }
      hand.Reset(station.model(), phase);
      const std::uint16_t seq = station.Resume(t);
      send_up(t, Message{Message::Kind::kResume, {}, {}, {}, seq, ""}, 4);
      station.Start(hand.Tick(t, dt));
      continue;
    }
    // The hand (paused while the operator reads an error).
    if (!station.recovering()) {
      if (o.move_and_wait && hand.between_steps()) {
        const auto flushed = station.Flush(t);
        send_commands(t, flushed);
        if (station.in_flight() == 0) hand.Continue();
      }
      const HandSample s = hand.Tick(t, dt);
      if (tick % 10 == 0) send_commands(t, station.Record(s));
    }
    remote.Step();
    for (const Ack& a : remote.TakeAcks()) {
      send_down(t, Message{Message::Kind::kAck, {}, a, {}, 0, ""}, EncodeAck(a).size());
    }
    if (t >= next_sample) {
      next_sample += o.sample_period_s;
      send_down(t, Message{Message::Kind::kSample, {}, {}, remote.Sample(), 0, ""}, kSampleBytes);
    }
    if (hand.done() && !station.recovering() && act_at < 0) {
      send_commands(t, station.Flush(t));
      bool all = !station.history().empty();
      for (const auto& e : station.history()) {
        if (e.status == HistoryEntry::Status::kGenerated ||
            e.status == HistoryEntry::Status::kSent ||
            e.status == HistoryEntry::Status::kReceived) {
          all = false;
        }
      }
      if (all) {
        done_at = t;
        break;
      }
    }
  }
  r.completed = done_at >= 0;
  r.task_s = r.completed ? done_at : t;
  r.commands = static_cast<int>(station.history().size());
  for (const auto& e : station.history()) {
    if (e.status == HistoryEntry::Status::kWithdrawn) ++r.withdrawn;
  }
  r.bytes_per_command = r.commands > 0 ? static_cast<double>(command_bytes) / r.commands : 0;
  const double capacity = o.rate_bps * r.task_s / 8.0;
  r.link_use =
      capacity > 0 ? static_cast<double>(std::max(up.bytes(), down.bytes())) / capacity : 0;
  // Judged against the truth.
  for (const auto& h : site.holes()) {
    const BoltHole* model = nullptr;
    for (const auto& m : layout.holes) {
      if (m.name == h.name) model = &m;
    }
    if (model == nullptr) continue;
    if (model->has_bolt && !h.has_bolt) {
      ++r.points;
      r.score.push_back(h.name + ": bolt removed");
    } else if (!model->has_bolt && h.has_bolt && h.bolt_out < 0.001) {
      ++r.points;
      r.score.push_back(h.name + ": bolt inserted");
    } else {
      r.score.push_back(h.name + (h.has_bolt ? ": bolt still in" : ": still empty"));
    }
  }
  for (const auto& e : station.history()) {
    r.log.push_back(fmt::format("{} [{}] commanded ({}) actual ({})", Describe(e.command),
                                StatusName(e.status), core::FormatVector(e.commanded),
                                e.actual ? core::FormatVector(*e.actual) : "-"));
  }
  return r;
}

}  // namespace jig::teleprog
