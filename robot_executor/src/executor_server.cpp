#include <fmt/format.h>
#include <jig/core/clock.h>
#include <jig/dds/executor_command_conversion.h>
#include <jig/dds/executor_status_conversion.h>
#include <jig/dds/robot_description_conversion.h>
#include <jig/dds/robot_state_conversion.h>
#include <jig/dds/topics.h>
#include <jig/dds/truth_conversion.h>
#include <jig/execution/pacer.h>
#include <jig/idl/executorPubSubTypes.h>
#include <jig/robot_executor/executor_server.h>
#include <jig/world/scene.h>
#include <jig/world/world_map.h>
#include <octomap/octomap.h>

#include <algorithm>
#include <cmath>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>
#include <sstream>

namespace jig::robot_executor {

using namespace eprosima::fastdds::dds;
using execution::Executor;
using execution::ExecutorEvent;
using Kind = execution::ExecutorEvent::Kind;

namespace {

const char* ObjectKindName(execution::TaskObject::Type type) {
  using T = execution::TaskObject::Type;
  switch (type) {
    case T::kValve:
      return "valve";
    case T::kDoor:
      return "door";
    case T::kDebris:
      return "debris";
    case T::kDrill:
      return "drill";
    case T::kWall:
      return "wall";
    case T::kHose:
      return "hose";
    case T::kWye:
      return "wye";
  }
  return "?";
}

const char* StateName(Executor::State state) {
  switch (state) {
    case Executor::State::kIdle:
      return "idle";
    case Executor::State::kExecuting:
      return "executing";
    case Executor::State::kPaused:
      return "paused";
    case Executor::State::kEStopped:
      return "estopped";
  }
  return "?";
}

dds::ExecutorEventView ToView(const ExecutorEvent& e) {
  dds::ExecutorEventView v;
  v.stamp_ns = e.wall_ns;
  v.sim_time_s = e.time;
  v.type = execution::EventKindName(e.kind);
  v.segment = e.segment_id;
  v.detail = e.text;
  v.command = e.command;
  v.operator_name = e.operator_name;
  v.plan_id = e.plan_id;
  v.step = e.step;
  v.delay_ms = e.delay_ms;
  return v;
}

}  // namespace

class ExecutorServer::CommandListener : public DataReaderListener {
 public:
  CommandListener(ExecutorServer* server, bool estop_topic)
      : server_(server), estop_topic_(estop_topic) {}
  void on_data_available(DataReader*) override {
    try {
      server_->OnCommands(estop_topic_);
    } catch (const std::exception& e) {
      std::cerr << "jig-executor: error while reading commands: " << e.what() << '\n';
    }
  }

 private:
  ExecutorServer* server_;
  bool estop_topic_;
};

ExecutorServer::ExecutorServer(dds::Participant& participant, Executor& executor,
                               const execution::SimulatedRobot& simulator,
                               const robot::RobotModel& model, ExecutorServerOptions options)
    : participant_(participant),
      executor_(executor),
      simulator_(simulator),
      model_(model),
      options_(options),
      truth_writer_(participant),
      fixtures_(participant, {"jig-executor", dds::NewSessionId()},
                [](const dds::SessionEvent&) {}),
      plans_(participant, nullptr),
      world_reader_(participant, [this](world::WorldMap map) {
        try {
          std::shared_ptr<const octomap::OcTree> tree = world::DecodeOctree(map.octree);
          std::lock_guard<std::mutex> lock(world_mutex_);
          world_ = std::move(tree);
          world_changed_ = true;
        } catch (const std::exception& e) {
          std::cerr << "jig-executor: dropped a world map: " << e.what() << "\n";
        }
      }) {
  since_ns_ = core::WallClockNs();
  fixtures_.SetOnApplied([this](const core::Fixture&) { ++fixture_changes_; });
  executor_.SetEventCallback([this](const ExecutorEvent& e) { OnEvent(e); });
  Topic* commands = participant_.GetTopic(dds::kExecutorCommandsTopic,
                                          TypeSupport(new idl::ExecutorCommandMsgPubSubType()));
  Topic* state =
      participant_.GetTopic(dds::kRobotStateTopic, TypeSupport(new idl::RobotStateMsgPubSubType()));
  Topic* status = participant_.GetTopic(dds::kExecutorStatusTopic,
                                        TypeSupport(new idl::ExecutorStatusMsgPubSubType()));
  state_writer_.Open(participant_, state, dds::RobotStateWriterQos(), "robot state");
  // The joint names once, for every state sample that follows (and late joiners).
  Topic* description = participant_.GetTopic(dds::kRobotDescriptionTopic,
                                             TypeSupport(new idl::RobotDescriptionMsgPubSubType()));
  description_writer_.Open(participant_, description, dds::RobotDescriptionWriterQos(),
                           "robot description");
  dds::RobotDescriptionView d;
  d.robot = model_.name();
  d.joint_names = model_.VariableNames();
  d.joint_names_id = joint_names_id_ = dds::JointNamesId(d.joint_names);
  idl::RobotDescriptionMsg description_msg = dds::ToMsg(d);
  description_writer_.Write(&description_msg, "the robot description");
  status_writer_.Open(participant_, status, dds::ExecutorStatusWriterQos(), "executor status");
  Topic* estop =
      participant_.GetTopic(dds::kEStopTopic, TypeSupport(new idl::ExecutorCommandMsgPubSubType()));
  command_listener_ = std::make_unique<CommandListener>(this, false);
  estop_listener_ = std::make_unique<CommandListener>(this, true);
  command_reader_.Open(participant_, commands, dds::ExecutorCommandsReaderQos(),
                       command_listener_.get(), StatusMask::data_available(), "executor command");
  estop_reader_.Open(participant_, estop, dds::ExecutorCommandsReaderQos(), estop_listener_.get(),
                     StatusMask::data_available(), "emergency stop");
}

ExecutorServer::~ExecutorServer() {
  estop_reader_.Close();
  command_reader_.Close();
  executor_.SetEventCallback(nullptr);
}

const std::map<std::string, ExecutorServer::Handler>& ExecutorServer::Handlers() {
  // Commands that take no values forward to the executor as they are.
  const auto forward = [](void (execution::Executor::*call)()) {
    return [call](ExecutorServer& s, const dds::ExecutorCommand&) {
      (s.executor_.*call)();
      return true;
    };
  };
  using S = ExecutorServer;
  static const std::map<std::string, Handler> kHandlers = {
      {"execute", &S::Execute},
      {"preview", &S::Preview},
      {"step", forward(&execution::Executor::Step)},
      {"pause", forward(&execution::Executor::Pause)},
      {"resume", forward(&execution::Executor::Resume)},
      {"abort",
       [](S& s, const dds::ExecutorCommand& c) {
         s.executor_.Abort("aborted by " + c.operator_name);
         return true;
       }},
      {"clear", forward(&execution::Executor::Clear)},
      {"estop", forward(&execution::Executor::EStop)},
      {"release", forward(&execution::Executor::ReleaseEStop)},
      {"teleop", &S::Teleop},
      {"drive", &S::Drive},
      {"gripper", &S::Gripper},
  };
  return kHandlers;
}

std::vector<std::string> ExecutorServer::CommandNames() {
  std::vector<std::string> names;
  for (const auto& [name, handler] : Handlers()) names.push_back(name);
  return names;
}

void ExecutorServer::OnCommands(bool estop_topic) {
  idl::ExecutorCommandMsg msg;
  SampleInfo info;
  dds::Reader& reader = estop_topic ? estop_reader_ : command_reader_;
  while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    // Every role may write the stop topic; anything else on it would bypass the
    // permissions of the executor commands (a release among them).
    if (estop_topic && msg.command() != "estop") {
      std::cerr << "jig-executor: ignored '" << msg.command() << "' from " << msg.operator_name()
                << " on the emergency-stop topic\n";
      continue;
    }
    std::lock_guard<std::mutex> lock(command_mutex_);
    std::ostringstream writer;
    writer << info.sample_identity.writer_guid();
    arrived_.push_back({dds::FromMsg(msg), std::chrono::steady_clock::now(), writer.str()});
  }
}

void ExecutorServer::OnEvent(const ExecutorEvent& e) {
  recent_.push_back(e);
  if (recent_.size() > options_.recent_events) recent_.pop_front();
  ++event_count_;
  status_dirty_ = true;
  // A segment that starts, and a command that is handled, are on file before the robot
  // moves for them, so a restart never runs them again; other events are saved after this
  // cycle, before the status says them.
  save_now_ = true;
  if (e.kind == Kind::kSegmentStarted || e.kind == Kind::kCommand) SaveState();
  if (e.kind == Kind::kSegmentRefused || e.kind == Kind::kStopped || e.kind == Kind::kEStop ||
      e.kind == Kind::kAborted) {
    last_stop_ = e.text;
  }
  std::cout << fmt::format("jig-executor: t={:.3f} {}{}{}", e.time,
                           execution::EventKindName(e.kind),
                           e.segment_id.empty() ? "" : " " + e.segment_id,
                           e.text.empty() ? "" : ": " + e.text)
            << std::endl;
}

// A plan result and the command that names it can arrive in either order; so can
// the fixtures its segments are tagged with: an operator who just joined may have
// written them a moment ago, and a fixture not heard of yet must not read as deleted.
bool ExecutorServer::Ready(const Pending& p) const {
  const auto& c = p.command;
  if (c.command != "execute" && c.command != "preview") return true;
  if (std::chrono::steady_clock::now() - p.received >= options_.plan_wait) return true;
  const auto plan = plans_.Get(c.plan_id);
  if (!plan) return false;
  for (const auto& seg : plan->segments) {
    for (const auto& tag : seg.tags) {
      if (!fixtures_.Get(tag.name)) return false;
    }
  }
  return true;
}

void ExecutorServer::Refuse(Kind kind, const std::string& text) { executor_.Note(kind, "", text); }

void ExecutorServer::Handle(const Pending& p) {
  const auto& c = p.command;
  auto& handled = handled_ns_[p.writer];
  handled = std::max(handled, c.stamp_ns);
  // The link delay, on the operators' clocks (the same machine's here).
  executor_.NoteCommand(c.command, c.operator_name, c.plan_id, c.step,
                        std::max<std::int64_t>(0, core::WallClockNs() - c.stamp_ns) * 1e-6);
  const auto& handlers = Handlers();
  const auto it = handlers.find(c.command);
  if (it == handlers.end() || !it->second(*this, c)) {
    Refuse(Kind::kSegmentRefused,
           "unknown or malformed command '" + c.command + "' from " + c.operator_name);
  }
}

bool ExecutorServer::Execute(const dds::ExecutorCommand& c) {
  const auto plan = plans_.Get(c.plan_id);
  if (!plan) {
    Refuse(Kind::kSegmentRefused, "no plan named '" + c.plan_id + "' is known to the executor");
    return true;
  }
  if (!plan->ok()) {
    Refuse(Kind::kSegmentRefused, "plan " + c.plan_id + " failed (" +
                                      plan::StatusName(plan->status) + "): nothing to execute");
    return true;
  }
  int queued = 0;
  for (const auto& seg : plan->segments) {
    if (c.step >= 0 && seg.step != c.step) continue;
    queued += executor_.Enqueue(plan->id, seg) ? 1 : 0;
  }
  if (c.step >= 0 && queued == 0 && static_cast<std::size_t>(c.step) >= plan->segments.size()) {
    Refuse(Kind::kSegmentRefused, fmt::format("plan {} has no step {}", c.plan_id, c.step + 1));
    return true;
  }
  executor_.Run();
  return true;
}

bool ExecutorServer::Preview(const dds::ExecutorCommand& c) {
  const auto plan = plans_.Get(c.plan_id);
  const int step = c.step < 0 ? 0 : c.step;
  if (!plan || !plan->ok() || static_cast<std::size_t>(step) >= plan->segments.size()) {
    Refuse(Kind::kPreview,
           fmt::format("cannot preview {} step {}: no such planned segment", c.plan_id, step + 1));
    return true;
  }
  const auto r = executor_.Preview(plan->segments[step]);
  executor_.Note(Kind::kPreview, Executor::SegmentId(c.plan_id, step),
                 r.ok ? fmt::format("ok in {:.2f} s, gripper ends at {}, peak force {:.1f} N",
                                    r.duration, r.tcp.ToShortString(), r.peak.force.norm())
                      : "would stop: " + r.reason);
  return true;
}

bool ExecutorServer::Teleop(const dds::ExecutorCommand& c) {
  const auto& v = c.values;
  if (v.size() != 3 && v.size() != 6) return false;
  const Eigen::Vector3d rot =
      v.size() == 6 ? Eigen::Vector3d(v[3], v[4], v[5]) : Eigen::Vector3d::Zero();
  executor_.Teleop(Eigen::Vector3d(v[0], v[1], v[2]), rot);
  return true;
}

bool ExecutorServer::Drive(const dds::ExecutorCommand& c) {
  if (c.values.size() != 3) return false;
  executor_.Drive(Eigen::Vector3d(c.values[0], c.values[1], c.values[2]));
  return true;
}

bool ExecutorServer::Gripper(const dds::ExecutorCommand& c) {
  if (c.values.size() != 1) return false;
  executor_.SetGripper(c.values[0] > 0.5);
  return true;
}

bool ExecutorServer::StateDue() {
  if (options_.idle_repeat_s <= 0) return true;
  const auto& s = executor_.robot_state();
  // What an operator sees of the robot; time moves on at rest and is left out.
  std::vector<double> now(s.q.data(), s.q.data() + s.q.size());
  now.insert(now.end(), s.qd.data(), s.qd.data() + s.qd.size());
  now.insert(now.end(),
             {s.base.position.x(), s.base.position.y(), s.base.Rpy().z(), s.wrist.force.x(),
              s.wrist.force.y(), s.wrist.force.z(), s.wrist.torque.x(), s.wrist.torque.y(),
              s.wrist.torque.z(), s.gripper_closed ? 1.0 : 0.0, s.holding ? 1.0 : 0.0});
  const std::string mode = execution::ModeName(executor_.mode());
  const int readers = state_writer_.MatchedReaders();
  const auto clock = std::chrono::steady_clock::now();
  // A newly matched reader (best effort, volatile) would otherwise wait a whole repeat
  // period for its first state.
  bool due = readers > state_readers_ || mode != state_mode_sent_ ||
             now.size() != state_sent_.size() ||
             clock - state_sent_at_ >= std::chrono::duration<double>(options_.idle_repeat_s);
  // Below a micrometre, a microradian or a millinewton nothing moved.
  for (std::size_t i = 0; !due && i < now.size(); ++i)
    due = std::abs(now[i] - state_sent_[i]) > 1e-6;
  state_readers_ = readers;
  if (!due) return false;
  state_sent_ = std::move(now);
  state_mode_sent_ = mode;
  state_sent_at_ = clock;
  return true;
}

void ExecutorServer::PublishState() {
  const auto& s = executor_.robot_state();
  dds::RobotStateView v;
  v.robot = model_.name();
  v.stamp_ns = core::WallClockNs();
  v.sim_time_s = s.time;
  v.joint_names_id = joint_names_id_;
  v.q = s.q;
  v.qd = s.qd;
  v.base_x = s.base.position.x();
  v.base_y = s.base.position.y();
  v.base_yaw = s.base.Rpy().z();
  v.tcp = s.tcp;
  v.wrench << s.wrist.force, s.wrist.torque;
  v.gripper_opening = s.gripper_closed ? 0.0 : 0.1;
  v.grasped = s.holding ? "object" : "";
  v.mode = execution::ModeName(executor_.mode());
  idl::RobotStateMsg msg = dds::ToMsg(v);
  state_writer_.Write(&msg, "the robot state");
}

void ExecutorServer::PublishTruth() {
  dds::TaskTruthView truth;
  truth.robot = model_.name();
  truth.stamp_ns = core::WallClockNs();
  truth.sim_time_s = executor_.robot_state().time;
  const auto now = std::chrono::steady_clock::now();
  for (const auto& o : simulator_.objects()) {
    using T = execution::TaskObject::Type;
    dds::TaskTruthView::Object obj;
    obj.name = o.name;
    obj.kind = ObjectKindName(o.type);
    // Free bodies where they are (a seated hose end where its thread has turned it).
    obj.pose = core::Pose::FromIsometry(
        o.type == T::kDebris || o.type == T::kDrill || o.type == T::kHose ? o.HandleBody()
                                                                          : o.TruePose());
    for (std::size_t j = 0; j < o.joints.size(); ++j) {
      obj.angles.push_back(simulator_.ObjectAngle(o.name, static_cast<int>(j)));
    }
    obj.trace_count = o.trace.size();
    // A trace can be 100 kB: it goes out only when it grew, at most once a second.
    auto& sent = trace_sent_[o.name];
    if (o.trace.size() != sent.first && now - sent.second >= std::chrono::seconds(1)) {
      for (const Eigen::Vector3d& point : o.trace) obj.trace.push_back(point);
      sent = {o.trace.size(), now};
    }
    truth.objects.push_back(std::move(obj));
  }
  // The robot's base, for the judge of a doorway driven through.
  dds::TaskTruthView::Object robot;
  robot.name = "robot";
  robot.kind = "robot";
  robot.pose = executor_.robot_state().base;
  truth.objects.push_back(std::move(robot));
  truth_writer_.Publish(truth);
}

void ExecutorServer::PublishStatus(bool only_if_changed) {
  dds::ExecutorStatusView s;
  s.robot = model_.name();
  s.stamp_ns = core::WallClockNs();
  s.mode = execution::ModeName(executor_.mode());
  s.state = StateName(executor_.state());
  s.current_segment = executor_.active_id();
  // The operators' status lines and `queue` show what is waiting to run.
  s.queue = executor_.queued_ids();
  s.last_stop_reason = last_stop_;
  s.event_count = event_count_;
  for (const auto& e : recent_) s.recent_events.push_back(ToView(e));
  if (options_.idle_repeat_s > 0) {
    // Transient local: a late joiner gets the last one anyway, so an unchanged status is
    // only repeated now and then.
    std::string said = s.mode + '\n' + s.state + '\n' + s.current_segment + '\n' +
                       s.last_stop_reason + '\n' + std::to_string(s.event_count);
    for (const auto& q : s.queue) said += '\n' + q;
    const auto clock = std::chrono::steady_clock::now();
    if (only_if_changed && said == status_sent_ &&
        clock - status_sent_at_ < std::chrono::duration<double>(options_.idle_repeat_s)) {
      return;
    }
    status_sent_ = std::move(said);
    status_sent_at_ = clock;
  }
  idl::ExecutorStatusMsg msg = dds::ToMsg(s);
  status_dirty_ = false;  // a refused status is not retried every cycle: the next one says it all
  status_writer_.Write(&msg, "the executor status");
}

void ExecutorServer::Tick() {
  {
    std::lock_guard<std::mutex> lock(command_mutex_);
    for (auto& p : arrived_) {
      const auto handled = handled_ns_.find(p.writer);
      if (p.command.stamp_ns < since_ns_ ||
          (handled != handled_ns_.end() && p.command.stamp_ns <= handled->second)) {
        continue;
      }
      deferred_.push_back(std::move(p));
    }
    arrived_.clear();
  }
  if (const auto changes = fixture_changes_.load(); changes != fixtures_seen_) {
    fixtures_seen_ = changes;
    // One copy of the store (tombstones included: a deleted tag must read as deleted).
    core::FixtureMap map;
    fixtures_.Read([&map](const core::FixtureStore& store) { map = store.all(); });
    executor_.SetFixtures(std::move(map));
  }
  {
    std::lock_guard<std::mutex> lock(world_mutex_);
    if (world_changed_) {
      executor_.SetWorld(world_);
      world_changed_ = false;
    }
  }
  // Commands keep their order: once one waits for its plan, later ones wait too.
  while (!deferred_.empty() && Ready(deferred_.front())) {
    const Pending p = std::move(deferred_.front());
    deferred_.pop_front();
    Handle(p);
  }
  executor_.Tick();
  if (!options_.state_file.empty() &&
      (save_now_ || std::chrono::steady_clock::now() >= next_save_)) {
    SaveState();
  }
  const double t = executor_.robot_state().time;
  // A refused write is said and the robot goes on: the next sample supersedes it.
  if (t >= next_state_) {
    next_state_ = t + 1.0 / options_.state_rate_hz;
    try {
      if (StateDue()) PublishState();
    } catch (const std::exception& e) {
      std::cerr << "jig-executor: " << e.what() << '\n';
    }
  }
  if (t >= next_truth_) {
    next_truth_ = t + 1.0 / options_.truth_rate_hz;
    try {
      PublishTruth();
    } catch (const std::exception& e) {
      std::cerr << "jig-executor: " << e.what() << '\n';
    }
  }
  if (status_dirty_ || t >= next_status_) {
    next_status_ = t + options_.status_period_s;
    try {
      PublishStatus(/*only_if_changed=*/!status_dirty_);
    } catch (const std::exception& e) {
      std::cerr << "jig-executor: " << e.what() << '\n';
    }
  }
}

void ExecutorServer::Restore(const SavedExecutorState& saved) {
  event_count_ = saved.event_count;
  since_ns_ = saved.since_ns;
  handled_ns_ = saved.last_command_ns;
  executor_.RestoreStarted(saved.started, saved.active);
  SaveState();
}

void ExecutorServer::SaveState() {
  if (options_.state_file.empty()) return;
  save_now_ = false;
  next_save_ = std::chrono::steady_clock::now() + options_.state_save_period;
  SavedExecutorState s;
  s.event_count = event_count_;
  s.started = executor_.started();
  s.active = executor_.active_id();
  s.simulator = simulator_.SaveState();
  s.since_ns = since_ns_;
  s.last_command_ns = handled_ns_;
  try {
    SaveExecutorState(options_.state_file, s);
  } catch (const std::exception& e) {
    // The robot goes on; the next save may succeed.
    std::cerr << "jig-executor: " << e.what() << '\n';
  }
}

long ExecutorServer::Run(const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  const double sim_start = executor_.robot_state().time;
  const auto report_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options_.loop_report_s));
  auto next_report = wall_start + report_period;
  loop_ = LoopFigures{};
  while (!stop) {
    Tick();
    ++loop_.ticks;
    // Pace the simulation: `speed` simulated seconds per wall second. The next tick is
    // due then; this one is late when it ended after that.
    const double t = executor_.robot_state().time;
    const auto due =
        wall_start + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>((t - sim_start) / options_.speed));
    const auto now = Clock::now();
    if (now > due) {
      ++loop_.late;
      loop_.late_max_us =
          std::max(loop_.late_max_us, std::chrono::duration<double, std::micro>(now - due).count());
    }
    if (options_.loop_report_s > 0 && now >= next_report) {
      loop_.wall_s = std::chrono::duration<double>(now - wall_start).count();
      std::cout << "jig-executor: " << loop_.Text() << std::endl;
      next_report += report_period;
    }
    execution::WaitUntil(due);
  }
  loop_.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return loop_.ticks;
}

std::string LoopFigures::Text() const {
  const double rate = wall_s > 0 ? ticks / wall_s : 0;
  const double percent = ticks > 0 ? 100.0 * late / ticks : 0;
  return fmt::format(
      "loop: {} ticks in {:.3f} s ({:.1f} Hz), {} late ({:.4f} %), latest by {:.0f} us", ticks,
      wall_s, rate, late, percent, late_max_us);
}

}  // namespace jig::robot_executor
