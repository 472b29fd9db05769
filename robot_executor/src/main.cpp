// jig-executor: the robot executor over DDS. It wires the execution core (the
// queue of tagged segments, its validation, the controllers and the simulated
// robot) to the plan results, fixtures and operator commands, and publishes the
// robot's state and the executor's status.
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <jig/idl/executorPubSubTypes.h>

#include "jig/core/cli.h"
#include "jig/core/clock.h"
#include "jig/dds/fixture_session.h"
#include "jig/dds/participant.h"
#include "jig/dds/plan_channel.h"
#include "jig/dds/topics.h"
#include "jig/execution/executor.h"
#include "jig/execution/pacer.h"
#include "jig/execution/simulator.h"
#include "jig/world/scene.h"

namespace {

using namespace eprosima::fastdds::dds;
using jig::execution::Executor;
using jig::execution::ExecutorEvent;

std::atomic<bool> g_stop{false};

const char* kUsage =
    "usage: jig-executor --domain N --scene FILE [--robot URDF] [--speed X] [--base POSE]\n"
    "                    [--model-error OBJECT=POSE]... [--link PROFILE] [--state-rate HZ]\n"
    "\n"
    "Runs the robot: a queue of trajectory segments from plans, each validated against\n"
    "the current fixtures right before it runs, executed with the controller it needs,\n"
    "on the built-in simulated robot (1 kHz).\n"
    "\n"
    "  --domain N          DDS domain id 0..232 (default: $JIG_DOMAIN)\n"
    "  --scene FILE        the scene whose task objects the simulator models\n"
    "  --robot URDF        the robot (default: the built-in CHIMP-like robot)\n"
    "  --speed X           simulated seconds per wall second (default 1: real time)\n"
    "  --base POSE         the base's start pose \"x y z roll pitch yaw\" (default origin)\n"
    "  --model-error O=P   the true pose of scene object O is its nominal pose times P\n"
    "                      (\"x y z roll pitch yaw\" in the object's frame); repeatable\n"
    "  --link PROFILE      the link to the operators, which sets the robot state rate so\n"
    "                      it takes about 12% of the link: local (100 Hz, default),\n"
    "                      drc-good (1 Mbit/s, 100 ms: 50 Hz), drc-bad (100 kbit/s, 1 s:\n"
    "                      5 Hz), teleprogramming (10 kbit/s, 10 s: 0.5 Hz)\n"
    "  --state-rate HZ     robot state publications per simulated second (overrides --link)\n"
    "  --help              this text\n";

struct Command {
  std::string name, plan_id, operator_name;
  int step = -1;
  std::vector<double> values;
  std::int64_t sent_ns = 0;  // the operator's wall clock when sent
  std::chrono::steady_clock::time_point received = std::chrono::steady_clock::now();
};

// A plan result and the command that names it can arrive in either order.
constexpr auto kPlanWait = std::chrono::seconds(3);

class CommandListener : public DataReaderListener {
 public:
  CommandListener(std::mutex& m, std::deque<Command>& q) : mutex_(m), queue_(q) {}
  void on_data_available(DataReader* reader) override {
    try {
      jig::idl::ExecutorCommandMsg msg;
      SampleInfo info;
      while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        queue_.push_back({msg.command(), msg.plan_id(), msg.operator_name(), msg.step(), msg.values(), msg.stamp_ns()});
      }
    } catch (...) {
    }
  }

 private:
  std::mutex& mutex_;
  std::deque<Command>& queue_;
};

std::string Fmt(double v, int digits = 2) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string scene_path, robot_path = JIG_DEFAULT_ROBOT;
  double speed = 1.0, state_rate = 0;
  std::string link = "local";
  jig::core::Pose base;
  std::vector<std::pair<std::string, jig::core::Pose>> model_errors;
  try {
    jig::core::ArgReader args(argc, argv);
    while (args.Next()) {
      if (args.IsHelp()) {
        std::cout << kUsage;
        return 0;
      } else if (args.Is("--domain")) {
        domain = jig::dds::ParseDomain(args.Value());
      } else if (args.Is("--scene")) {
        scene_path = args.Value();
      } else if (args.Is("--robot")) {
        robot_path = args.Value();
      } else if (args.Is("--speed") || args.Is("--state-rate")) {
        const std::string name = args.option(), text = args.Value();
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || v <= 0 || v > 10000) {
          throw std::invalid_argument(name + " must be a number in (0, 10000] (got '" + text + "')");
        }
        (name == "--speed" ? speed : state_rate) = v;
      } else if (args.Is("--link")) {
        link = args.Value();
      } else if (args.Is("--base")) {
        base = jig::core::Pose::Parse(args.Value());
      } else if (args.Is("--model-error")) {
        model_errors.push_back(jig::core::ParseNamedPose("--model-error", args.Value()));
      } else {
        args.Unknown();
      }
    }
    if (domain < 0) domain = jig::dds::DomainFromEnv(-1);
    if (domain < 0) throw std::invalid_argument("--domain N is required");
    if (scene_path.empty()) throw std::invalid_argument("--scene FILE is required");
    // A robot state sample is about 300 bytes on the wire.
    const std::map<std::string, double> kLinkRates = {
        {"local", 100}, {"drc-good", 50}, {"drc-bad", 5}, {"teleprogramming", 0.5}};
    auto profile = kLinkRates.find(link);
    if (profile == kLinkRates.end()) {
      throw std::invalid_argument("--link must be local, drc-good, drc-bad or teleprogramming (got '" + link + "')");
    }
    if (state_rate == 0) state_rate = profile->second;
  } catch (const std::exception& e) {
    std::cerr << "jig-executor: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
  std::optional<jig::robot::RobotModel> model;
  std::optional<jig::world::Scene> scene;
  try {
    model = jig::robot::RobotModel::FromUrdfFile(robot_path);
    scene = jig::world::Scene::FromFile(scene_path);
  } catch (const std::exception& e) {
    std::cerr << "jig-executor: " << e.what() << "\n";
    return 2;
  }
  jig::core::StopOnSignals(&g_stop);

  try {
    auto sim = std::make_unique<jig::execution::SimulatedRobot>(*model);
    sim->LoadScene(*scene);
    for (const auto& [object, delta] : model_errors) {
      if (!sim->FindObject(object)) {
        std::cerr << "jig-executor: --model-error: the scene has no task object '" << object << "'\n";
        return 2;
      }
      sim->SetModelError(object, delta);
    }
    sim->SetBase(base);
    const jig::execution::SimulatedRobot* simulator = sim.get();  // owned by the executor
    Executor executor(*model, std::move(sim));

    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-executor"));
    std::atomic<std::uint64_t> fixture_changes{1};
    std::random_device rd;
    jig::dds::FixtureSession fixtures(participant, {"jig-executor", (static_cast<std::uint64_t>(rd()) << 32) ^ rd()},
                                      [](const jig::dds::SessionEvent&) {});
    fixtures.SetOnApplied([&fixture_changes](const jig::core::Fixture&) { ++fixture_changes; });
    jig::dds::PlanClient plans(participant, nullptr);

    std::mutex command_mutex;
    std::deque<Command> commands;
    CommandListener command_listener(command_mutex, commands);
    Topic* command_topic = participant.GetTopic(jig::dds::kExecutorCommandsTopic, TypeSupport(new jig::idl::ExecutorCommandMsgPubSubType()));
    Topic* state_topic = participant.GetTopic(jig::dds::kRobotStateTopic, TypeSupport(new jig::idl::RobotStateMsgPubSubType()));
    Topic* status_topic = participant.GetTopic(jig::dds::kExecutorStatusTopic, TypeSupport(new jig::idl::ExecutorStatusMsgPubSubType()));
    DataReader* command_reader = participant.subscriber()->create_datareader(
        command_topic, jig::dds::ExecutorCommandsReaderQos(), &command_listener, StatusMask::data_available());
    DataWriter* state_writer = participant.publisher()->create_datawriter(state_topic, jig::dds::RobotStateWriterQos());
    DataWriter* status_writer = participant.publisher()->create_datawriter(status_topic, jig::dds::ExecutorStatusWriterQos());
    if (!command_reader || !state_writer || !status_writer) throw std::runtime_error("Fast DDS refused the executor topics");

    std::vector<ExecutorEvent> recent;
    std::uint64_t event_count = 0;
    std::string last_stop;
    bool status_dirty = true;
    auto record = [&](const ExecutorEvent& e) {
      recent.push_back(e);
      if (recent.size() > 32) recent.erase(recent.begin());
      ++event_count;
      status_dirty = true;
      if (e.kind == ExecutorEvent::Kind::kSegmentRefused || e.kind == ExecutorEvent::Kind::kStopped ||
          e.kind == ExecutorEvent::Kind::kEStop || e.kind == ExecutorEvent::Kind::kAborted) {
        last_stop = e.text;
      }
      std::cout << "jig-executor: t=" << Fmt(e.time, 3) << " " << jig::execution::EventKindName(e.kind)
                << (e.segment_id.empty() ? "" : " " + e.segment_id) << (e.text.empty() ? "" : ": " + e.text)
                << std::endl;
    };
    executor.SetEventCallback(record);
    // Events raised outside the executor (a plan it does not know) look the same.
    auto note = [&](ExecutorEvent::Kind kind, const std::string& text) { executor.Note(kind, "", text); };

    auto publish_state = [&] {
      const auto& s = executor.robot_state();
      jig::idl::RobotStateMsg msg;
      msg.robot(model->name());
      msg.stamp_ns(jig::core::WallClockNs());
      msg.sim_time_s(s.time);
      msg.joint_names(model->VariableNames());
      msg.positions(std::vector<double>(s.q.data(), s.q.data() + s.q.size()));
      msg.velocities(std::vector<double>(s.qd.data(), s.qd.data() + s.qd.size()));
      msg.base_x(s.base.position.x());
      msg.base_y(s.base.position.y());
      msg.base_yaw(s.base.Rpy().z());
      const auto& t = s.tcp;
      msg.tcp_pose({t.position.x(), t.position.y(), t.position.z(), t.orientation.w(), t.orientation.x(),
                    t.orientation.y(), t.orientation.z()});
      msg.wrist_wrench({s.wrist.force.x(), s.wrist.force.y(), s.wrist.force.z(), s.wrist.torque.x(),
                        s.wrist.torque.y(), s.wrist.torque.z()});
      msg.gripper_opening(s.gripper_closed ? 0.0 : 0.1);
      msg.grasped(s.holding ? "object" : "");
      msg.mode(jig::execution::ModeName(executor.mode()));
      static const char* kKinds[] = {"valve", "door", "debris", "drill", "wall"};
      static std::map<std::string, std::pair<std::size_t, std::chrono::steady_clock::time_point>> trace_sent;
      for (const auto& o : simulator->objects()) {
        jig::idl::ObjectStateMsg om;
        om.name(o.name);
        om.kind(kKinds[static_cast<int>(o.type)]);
        const bool free_body = o.type == jig::execution::TaskObject::Type::kDebris ||
                               o.type == jig::execution::TaskObject::Type::kDrill;
        const jig::core::Pose p = free_body ? o.body_pose : o.TruePose();
        om.pose({p.position.x(), p.position.y(), p.position.z(), p.orientation.w(), p.orientation.x(),
                 p.orientation.y(), p.orientation.z()});
        for (std::size_t j = 0; j < o.joints.size(); ++j) {
          om.angles().push_back(simulator->ObjectAngle(o.name, static_cast<int>(j)));
        }
        om.trace_count(static_cast<std::uint32_t>(o.trace.size()));
        // The trace is the judge's, not the operators': keep it off most state
        // samples so a slow link is not filled with it.
        auto& sent = trace_sent[o.name];
        const auto now = std::chrono::steady_clock::now();
        if (o.trace.size() != sent.first && now - sent.second >= std::chrono::seconds(1)) {
          for (const Eigen::Vector3d& p : o.trace) om.trace().insert(om.trace().end(), {p.x(), p.y(), p.z()});
          sent = {o.trace.size(), now};
        }
        msg.objects().push_back(om);
      }
      state_writer->write(&msg);
    };
    auto publish_status = [&] {
      jig::idl::ExecutorStatusMsg msg;
      msg.robot(model->name());
      msg.stamp_ns(jig::core::WallClockNs());
      msg.mode(jig::execution::ModeName(executor.mode()));
      static const char* kStates[] = {"idle", "executing", "paused", "estopped"};
      msg.state(kStates[static_cast<int>(executor.state())]);
      msg.current_segment(executor.active_id());
      msg.last_stop_reason(last_stop);
      msg.event_count(event_count);
      for (const auto& e : recent) {
        jig::idl::ExecutorEventMsg m;
        m.stamp_ns(e.wall_ns);
        m.sim_time_s(e.time);
        m.type(jig::execution::EventKindName(e.kind));
        m.segment(e.segment_id);
        m.detail(e.text);
        m.command(e.command);
        m.operator_name(e.operator_name);
        m.plan_id(e.plan_id);
        m.step(e.step);
        m.delay_ms(e.delay_ms);
        msg.recent_events().push_back(m);
      }
      status_writer->write(&msg);
      status_dirty = false;
    };

    std::deque<Command> deferred;
    // Returns false when the command names a plan not seen yet and should wait for it.
    auto handle = [&](const Command& c) -> bool {
      if ((c.name == "execute" || c.name == "preview") && std::chrono::steady_clock::now() - c.received < kPlanWait) {
        const auto plan = plans.Get(c.plan_id);
        if (!plan) return false;
        // Likewise the fixtures its segments are tagged with: an operator who
        // just joined may have written them a moment ago, and a fixture not
        // heard of yet must not read as deleted.
        for (const auto& seg : plan->segments) {
          for (const auto& tag : seg.tags) {
            if (!fixtures.Get(tag.name)) return false;
          }
        }
      }
      // The link delay, on the operators' clocks (the same machine's here).
      executor.NoteCommand(c.name, c.operator_name, c.plan_id, c.step,
                           std::max<std::int64_t>(0, jig::core::WallClockNs() - c.sent_ns) * 1e-6);
      if (c.name == "execute") {
        auto plan = plans.Get(c.plan_id);
        if (!plan) {
          note(ExecutorEvent::Kind::kSegmentRefused, "no plan named '" + c.plan_id + "' is known to the executor");
          return true;
        }
        if (!plan->ok()) {
          note(ExecutorEvent::Kind::kSegmentRefused, "plan " + c.plan_id + " failed (" +
                                                         jig::plan::StatusName(plan->status) + "): nothing to execute");
          return true;
        }
        int queued = 0;
        for (const auto& seg : plan->segments) {
          if (c.step >= 0 && seg.step != c.step) continue;
          queued += executor.Enqueue(plan->id, seg) ? 1 : 0;
        }
        if (c.step >= 0 && queued == 0 && static_cast<std::size_t>(c.step) >= plan->segments.size()) {
          note(ExecutorEvent::Kind::kSegmentRefused, "plan " + c.plan_id + " has no step " + std::to_string(c.step + 1));
          return true;
        }
        executor.Run();
      } else if (c.name == "preview") {
        auto plan = plans.Get(c.plan_id);
        const int step = c.step < 0 ? 0 : c.step;
        if (!plan || !plan->ok() || static_cast<std::size_t>(step) >= plan->segments.size()) {
          note(ExecutorEvent::Kind::kPreview, "cannot preview " + c.plan_id + " step " + std::to_string(step + 1) +
                                                  ": no such planned segment");
          return true;
        }
        const auto r = executor.Preview(plan->segments[step]);
        const std::string id = Executor::SegmentId(c.plan_id, step);
        executor.Note(ExecutorEvent::Kind::kPreview, id,
                      r.ok ? "ok in " + Fmt(r.duration) + " s, gripper ends at " + r.tcp.ToShortString() +
                                 ", peak force " + Fmt(r.peak.force.norm(), 1) + " N"
                           : "would stop: " + r.reason);
      } else if (c.name == "step") {
        executor.Step();
      } else if (c.name == "pause") {
        executor.Pause();
      } else if (c.name == "resume") {
        executor.Resume();
      } else if (c.name == "abort") {
        executor.Abort("aborted by " + c.operator_name);
      } else if (c.name == "clear") {
        executor.Clear();
      } else if (c.name == "estop") {
        executor.EStop();
      } else if (c.name == "release") {
        executor.ReleaseEStop();
      } else if (c.name == "teleop" && (c.values.size() == 3 || c.values.size() == 6)) {
        Eigen::Vector3d rot = Eigen::Vector3d::Zero();
        if (c.values.size() == 6) rot = Eigen::Vector3d(c.values[3], c.values[4], c.values[5]);
        executor.Teleop(Eigen::Vector3d(c.values[0], c.values[1], c.values[2]), rot);
      } else if (c.name == "drive" && c.values.size() == 3) {
        executor.Drive(Eigen::Vector3d(c.values[0], c.values[1], c.values[2]));
      } else if (c.name == "gripper" && c.values.size() == 1) {
        executor.SetGripper(c.values[0] > 0.5);
      } else {
        note(ExecutorEvent::Kind::kSegmentRefused, "unknown or malformed command '" + c.name + "' from " + c.operator_name);
      }
      return true;
    };

    // Real time needs a real-time thread where the system grants one.
    const bool realtime = speed <= 1.0 && jig::execution::TryRealTimePriority();
    std::cout << "jig-executor: " << model->name() << " in " << scene_path << ", speed x" << speed
              << ", domain " << domain << ", state at " << state_rate << " Hz (" << link << ")"
              << (realtime ? ", real-time priority" : "") << std::endl;
    std::cout << "jig-executor: ready" << std::endl;
    const double dt = 1e-3;
    const auto wall_start = std::chrono::steady_clock::now();
    const double sim_start = executor.robot_state().time;
    double next_state = 0, next_status = 0;
    std::uint64_t fixtures_seen = 0;
    long ticks = 0;
    while (!g_stop) {
      std::deque<Command> batch;
      {
        std::lock_guard<std::mutex> lock(command_mutex);
        batch.swap(commands);
      }
      if (const auto changes = fixture_changes.load(); changes != fixtures_seen) {
        fixtures_seen = changes;
        jig::core::FixtureMap map;
        for (const auto& f : fixtures.All()) map.emplace(f.name, f);
        executor.SetFixtures(std::move(map));
      }
      // Commands keep their order: once one waits for its plan, later ones wait too.
      for (auto& c : batch) deferred.push_back(std::move(c));
      while (!deferred.empty() && handle(deferred.front())) deferred.pop_front();
      executor.Tick();
      ++ticks;
      const double t = executor.robot_state().time;
      if (t >= next_state) {
        publish_state();
        next_state = t + 1.0 / state_rate;
      }
      if (status_dirty || t >= next_status) {
        publish_status();
        next_status = t + 0.5;
      }
      // Pace the simulation: `speed` simulated seconds per wall second.
      const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>((t - sim_start) / speed));
      jig::execution::WaitUntil(due);
      (void)dt;
    }
    command_reader->set_listener(nullptr);
    participant.subscriber()->delete_datareader(command_reader);
    participant.publisher()->delete_datawriter(state_writer);
    participant.publisher()->delete_datawriter(status_writer);
    std::cout << "jig-executor: stopped after " << ticks << " ticks" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "jig-executor: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
