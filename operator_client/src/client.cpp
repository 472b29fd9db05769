#include <fmt/format.h>
#include <jig/client/client.h>
#include <jig/core/fixture_kind.h>
#include <jig/core/frames.h>
#include <jig/core/text.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "hand_session.h"
#include "robot_configuration.h"
#include "teleprog_session.h"

namespace jig::client {

const std::vector<Client::Command>& Client::Commands() {
  using C = Completes;
  static const std::vector<Command> commands = {
      {"fixture create",
       "fixture create KIND [NAME] [parent=FRAME] [pose=\"x y z r p y\"] [PARAM=VALUE ...]",
       "Creates a fixture (NAME defaults to KIND1, KIND2, ...). FRAME is world, link:LINK or "
       "fixture:NAME. Poses are metres and radians, or x y z qw qx qy qz.",
       &Client::FixtureCreate, Needs::kSession, C::kKind, true},
      {"fixture set", "fixture set NAME [pose=\"x y z r p y\"] PARAM=VALUE ...",
       "Changes parameters and/or the pose of a fixture.", &Client::FixtureSet, Needs::kSession,
       C::kFixture, true},
      {"fixture attach", "fixture attach NAME parent=FRAME [pose=\"...\"]",
       "Gives a fixture a new parent frame. Without pose= it keeps its world pose (links at the "
       "robot's current state); with pose= that pose is relative to the new parent.",
       &Client::FixtureAttach, Needs::kSession, C::kFixture, true},
      {"fixture delete", "fixture delete NAME", "Deletes a fixture (leaves a tombstone).",
       &Client::FixtureDelete, Needs::kSession, C::kFixture},
      {"fixture list", "fixture list", "Lists the live fixtures.", &Client::FixtureList,
       Needs::kSession},
      {"fixture show", "fixture show NAME",
       "Shows a fixture: parameters, world pose and constraints.", &Client::FixtureShow,
       Needs::kSession, C::kFixture},
      {"fixture render", "fixture render NAME PATH.png|svg",
       "Draws a fixture in its surroundings: top and side views of the voxels near it.",
       &Client::FixtureRender, Needs::kSession, C::kFixture},
      {"fixture edit", "fixture edit NAME",
       "Tells the other operators you are editing NAME (until `fixture done`).",
       &Client::FixtureEdit, Needs::kSession, C::kFixture},
      {"fixture done", "fixture done", "Ends the activity started by `fixture edit`.",
       &Client::FixtureDone, Needs::kSession},
      {"fixture digest", "fixture digest",
       "Prints a digest of the live fixtures: equal digests mean identical state.",
       &Client::FixtureDigest, Needs::kSession},
      {"kinds", "kinds [KIND]", "Lists the fixture kinds, or one kind's parameters.",
       &Client::Kinds, Needs::kSession, C::kKind},
      {"activity", "activity", "Shows who is editing which fixture.", &Client::Activity,
       Needs::kSession},
      {"wait fixture", "wait fixture NAME [revision>=N] [timeout=S]",
       "Waits until fixture NAME exists (at revision N or later). Default timeout 10 s.",
       &Client::WaitFixture, Needs::kSession, C::kFixture},
      {"wait fixtures", "wait fixtures N [timeout=S]",
       "Waits until at least N live fixtures are known. Default timeout 10 s.",
       &Client::WaitFixtures, Needs::kSession},
      {"wait gone", "wait gone NAME [timeout=S]", "Waits until fixture NAME is deleted or absent.",
       &Client::WaitGone, Needs::kSession, C::kFixture},
      {"wait readers", "wait readers N [timeout=S]",
       "Waits until at least N other participants (jig-store, clients) read the fixtures. "
       "Default timeout 10 s.",
       &Client::WaitReaders, Needs::kSession},
      {"plan", "plan Plan(...)[; Plan(...)...] [budget=S]  |  plan {  Plan(...) lines  }",
       "Sends a composite plan request in the paper's syntax: Plan(to=F.c) or "
       "Plan(along=F.c, to=G.d). A block starts with `plan {` (or `plan budget=S {`) and ends "
       "with `}`.",
       &Client::PlanCommand, Needs::kPlanning},
      {"plan send", "plan send [budget=S]", "Sends the request the last wizard expanded.",
       &Client::PlanSend, Needs::kPlanning},
      {"plan show", "plan show ID [joints]",
       "Shows a plan: steps, status, segments, durations, tags, where it failed and why, the "
       "end-effector path and final poses per step, and with `joints` the joint trajectory.",
       &Client::PlanShow, Needs::kPlanning, C::kPlan},
      {"plan render", "plan render ID PATH.png|svg",
       "Draws a scene picture of a plan: top and side views of the voxel world, the fixtures, "
       "the robot at the start and end of each segment and the gripper path.",
       &Client::PlanRender, Needs::kPlanning, C::kPlan},
      {"plans", "plans", "Lists every plan result seen (from every operator).", &Client::Plans,
       Needs::kPlanning},
      {"wait plan", "wait plan [ID] [timeout=S]",
       "Waits for the result of plan ID (default: the last sent).", &Client::WaitPlan,
       Needs::kPlanning, C::kPlan},
      {"wizard",
       "wizard valve GRASP AXIS | hinge GRASP LATCH HINGE | pick GRASP LIFT [DROP] | place DROP "
       "| cut PATH APPROACH",
       "Expands a short command into a composite request and prints it; `plan send` sends it.",
       &Client::Wizard, Needs::kPlanning, C::kWizard},
      {"execute", "execute PLAN [step=K]",
       "Queues a plan's segments (or step K of it) on the robot and runs them.",
       &Client::ExecutePlan, Needs::kExecutor, C::kPlan},
      {"preview", "preview PLAN [step=K]",
       "Runs step K (default 1) on a copy of the simulation and reports the outcome; the robot "
       "does not move.",
       &Client::PreviewCommand, Needs::kExecutor, C::kPlan},
      {"step", "step", "Runs the next queued segment, then waits.", &Client::Supervise,
       Needs::kExecutor},
      {"pause", "pause", "Pauses the running segment.", &Client::Supervise, Needs::kExecutor},
      {"resume", "resume",
       "Resumes after pause or step; while teleprogramming recovers from a failure, resumes "
       "teleprogramming (the remote site accepts commands again, the hand redoes the phase).",
       &Client::ResumeCommand, Needs::kSession},
      {"abort", "abort", "Stops the running segment where it is and stops the queue.",
       &Client::Supervise, Needs::kExecutor},
      {"clear", "clear", "Empties the queue.", &Client::Supervise, Needs::kExecutor},
      {"estop", "estop [release]", "Emergency stop (brakes at once); `estop release` lifts it.",
       &Client::EStop, Needs::kExecutor},
      {"teleop", "teleop DX DY DZ [DROLL DPITCH DYAW]",
       "Moves the gripper by a small Cartesian step (m, rad, world frame); interrupts a "
       "trajectory.",
       &Client::Teleop, Needs::kExecutor},
      {"drive", "drive DX DY DYAW", "Drives the base by (m, m, rad) in its own frame.",
       &Client::Drive, Needs::kExecutor},
      {"hand start", "hand start [device=sim|keys|spacenav] [tool=NAME]",
       "Starts the guided hand at the robot's tool: synthetic fixtures near it give clue forces, "
       "snap it onto features and fire command fixtures; the commanded pose drives the robot in "
       "Tel mode. device: sim (a simulated operator, default), keys (keyboard jogging), spacenav "
       "(a 3D mouse). tool: gripper (default), impact_wrench, drill, cutter, probe.",
       &Client::HandStart, Needs::kExecutor},
      {"hand stop", "hand stop", "Stops the guided hand (the robot holds where it is).",
       &Client::HandStop, Needs::kExecutor},
      {"hand status", "hand status",
       "The guided hand: active fixtures and their distances, the clue force, the snapped "
       "fixture, the commanded pose and the command fixtures fired.",
       &Client::HandStatus, Needs::kExecutor},
      {"hand move",
       "hand move DX DY DZ [DROLL DPITCH DYAW] [speed=V] [timeout=S] [wait=true|false]",
       "The hand means to move by (m, rad) in the camera's screen frame (x right, y up, z "
       "towards you), at V m/s (default 0.05, at most 0.1); waits until it is at rest (for "
       "at most S s, default 30) unless wait=false.",
       &Client::HandMove, Needs::kExecutor},
      {"camera", "camera [pose=\"x y z r p y\"] [zoom=Z]",
       "The view the hand works through: motion on the device follows the screen (x right, y "
       "up, z out of it), scaled by 1/Z; clue forces scale by Z.",
       &Client::CameraCommand, Needs::kExecutor},
      {"fact", "fact [NAME true|false | NAME=true|false]",
       "Sets a world-model fact for every operator (fixtures' context conditions read it, e.g. "
       "context=hole1.has_bolt); without a NAME, lists the facts and who set them.",
       &Client::Fact, Needs::kSession},
      {"wait fact", "wait fact NAME true|false [timeout=S]",
       "Waits until fact NAME is set to that value (by any operator). Default timeout 10 s.",
       &Client::WaitFact, Needs::kSession},
      {"teleprogram start",
       "teleprogram start [conservativeness=0|1|2] [mode=teleprogram|move-and-wait] [timeout=S]",
       "Teleprogramming of the subsea bolting task: waits for the remote site (jig-executor "
       "--teleprog; default 60 s), then the simulated hand works the playbook in the station's "
       "model and the station sends symbolic commands on line, running ahead of the robot. "
       "mode=move-and-wait: after every step the hand waits until the robot's state says "
       "its commands ran (direct teleoperation over the delay, for comparison).",
       &Client::TeleprogramStart, Needs::kTeleprog},
      {"teleprogram connect", "teleprogram connect [timeout=S]",
       "Waits until the remote site of teleprogramming matches (default 60 s); says how long "
       "it took.",
       &Client::TeleprogramConnect, Needs::kTeleprog},
      {"teleprogram stop", "teleprogram stop",
       "Stops the hand and the station (the history stays).", &Client::TeleprogramStop,
       Needs::kTeleprog},
      {"teleprogram status", "teleprogram status",
       "Commands sent, their bytes, errors reported, whether recovering or done.",
       &Client::TeleprogramStatus, Needs::kTeleprog},
      {"teleprogram move", "teleprogram move FIXTURE DX DY DZ",
       "Moves a fixture feature (a hole) by (m, world) in the station's model and at the remote "
       "site: an edit of the world model.",
       &Client::TeleprogramMove, Needs::kTeleprog},
      {"teleprogram search", "teleprogram search FIXTURE [radius=M] [step=M] [timeout=S]",
       "While recovering: taps with the carried bolt on a grid around a hole (default 10 mm "
       "around, every 4 mm, nearest first); the tap that goes deeper than the box top fails at "
       "the remote site, and the hole's fixture is moved to where the site says it stopped. "
       "Default timeout 120 s.",
       &Client::TeleprogramSearch, Needs::kTeleprog},
      {"teleprogram wait", "teleprogram wait done|failure [timeout=S]",
       "Waits until the task is done (every command answered) or a failure is reported. Default "
       "timeout 120 s.",
       &Client::TeleprogramWait, Needs::kTeleprog},
      {"history", "history", "Every teleprogramming command: status, times, commanded and actual.",
       &Client::History, Needs::kTeleprog},
      {"rewind", "rewind [ID]",
       "Winds the station's model back to command ID (default: the failed one); later commands "
       "are withdrawn.",
       &Client::Rewind, Needs::kTeleprog},
      {"step back", "step back", "Moves the history's cursor to the previous command and shows it.",
       &Client::StepThrough, Needs::kTeleprog},
      {"step forward", "step forward",
       "Moves the history's cursor to the next command and shows it.", &Client::StepThrough,
       Needs::kTeleprog},
      {"show", "show ID",
       "One teleprogramming command: what, when, commanded and actual positions.",
       &Client::ShowCommand, Needs::kTeleprog},
      {"override", "override ID success|failure",
       "Overrides what the station recorded of a command (\"the bolt did not come out\"); the "
       "world facts follow.",
       &Client::Override, Needs::kTeleprog},
      {"conservativeness", "conservativeness 0|1|2",
       "1: a verification tap after every unscrew; 2: also after every bolt screwed in.",
       &Client::Conservativeness, Needs::kTeleprog},
      {"gripper", "gripper open|close", "Opens or closes the gripper.", &Client::Gripper,
       Needs::kExecutor},
      {"queue", "queue", "The running segment and the queue.", &Client::Queue, Needs::kExecutor},
      {"robot", "robot", "The robot's state: mode, base, gripper pose, wrist wrench.",
       &Client::Robot, Needs::kExecutor},
      {"status", "status", "The executor's mode, state, current segment and last stop reason.",
       &Client::Queue, Needs::kExecutor},
      {"wait executed", "wait executed PLAN [step=K] [timeout=S]",
       "Waits until the plan's last segment (or step K) ended (ok) or the executor stopped it "
       "(fails, with the reason). Default timeout 60 s.",
       &Client::WaitExecuted, Needs::kExecutor, C::kPlan},
      {"wait idle", "wait idle [timeout=S]",
       "Waits until the executor is idle with an empty queue. Default timeout 60 s.",
       &Client::WaitIdle, Needs::kExecutor},
      {"wait motion", "wait motion [timeout=S]",
       "Waits until the latest teleoperation or driving motion reached its goal (fails if it "
       "was cut short). Default timeout 60 s.",
       &Client::WaitMotion, Needs::kExecutor},
      {"say", "say TEXT",
       "Says TEXT to every operator on the voice loop (`wait said` waits for it).", &Client::Say,
       Needs::kChat},
      {"wait said", "wait said TEXT [timeout=S]",
       "Waits until an operator (this one included) said TEXT. Default timeout 60 s.",
       &Client::WaitSaid, Needs::kChat},
      {"link", "link",
       "The link to the robot as both ends measure it: round trip, bytes per second received "
       "and sent (Rx, Tx) per direction and per topic, when it last changed state.",
       &Client::LinkCommand, Needs::kSession},
      {"wait link", "wait link [timeout=S]",
       "Waits until the round trip to the robot is measured. Default timeout 10 s.",
       &Client::WaitLink, Needs::kSession},
      {"sleep", "sleep S", "Pauses for S seconds.", &Client::Sleep, Needs::kSession},
      {"help", "help [COMMAND]", "Lists the commands, or shows one.", &Client::HelpCommand,
       Needs::kSession, C::kCommand},
      {"quit", "quit", "Leaves the client.", &Client::Quit, Needs::kSession},
  };
  return commands;
}

namespace {

// The first word of a command's name.
std::string Verb(const std::string& name) { return name.substr(0, name.find(' ')); }

Json FixtureSummary(const core::Fixture& f) {
  return {{"name", f.name},
          {"kind", f.kind},
          {"parent", f.parent.ToString()},
          {"pose", f.pose.ToShortString()},
          {"revision", f.stamp.revision},
          {"author", f.stamp.author}};
}

Json NameAndRevision(const core::Fixture& f) {
  return {{"name", f.name}, {"revision", f.stamp.revision}};
}

std::map<std::string, std::string> Params(const CommandLine& cmd,
                                          const std::vector<std::string>& reserved) {
  std::map<std::string, std::string> params;
  for (const auto& [key, value] : cmd.options) {
    if (std::find(reserved.begin(), reserved.end(), key) == reserved.end()) params[key] = value;
  }
  return params;
}

std::optional<core::Pose> PoseOption(const CommandLine& cmd) {
  const auto it = cmd.options.find("pose");
  if (it == cmd.options.end()) return std::nullopt;
  return core::Pose::Parse(it->second);
}

std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void ExpectPositional(const CommandLine& cmd, std::size_t min, std::size_t max,
                      const std::string& usage) {
  if (cmd.positional.size() < min || cmd.positional.size() > max) {
    throw std::invalid_argument("usage: " + usage);
  }
}

void RejectOptions(const CommandLine& cmd, const std::vector<std::string>& allowed,
                   const std::string& usage) {
  for (const auto& key : cmd.option_order) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw std::invalid_argument("unexpected '" + key + "=' (usage: " + usage + ")");
    }
  }
}

// A whole number >= 0 from the command line, or the error `what` (with the text).
std::uint64_t WholeNumber(const std::string& text, const std::string& what) {
  long long value = -1;
  try {
    value = core::ParseInteger(text, what);
  } catch (const std::invalid_argument&) {
    value = -1;
  }
  if (value < 0) {
    throw std::invalid_argument(what + " must be a whole number (got '" + text + "')");
  }
  return static_cast<std::uint64_t>(value);
}

core::FixtureMap AllFixtures(const dds::FixtureSession& session) {
  core::FixtureMap all;
  session.Read([&all](const core::FixtureStore& s) { all = s.all(); });
  return all;
}

// The pose under `parent` that keeps fixture `name` where it is in the world now
// (an operator models the drill where it stands, then hands it to the gripper).
// Links resolve at the robot's last published state. nullopt when the attach
// itself is invalid: the store then refuses it with its own message.
std::optional<core::Pose> KeepWorldPose(const dds::FixtureSession& session,
                                        const dds::ExecutorClient* executor,
                                        const robot::RobotModel* model, const std::string& name,
                                        const core::FrameRef& parent) {
  const core::FixtureMap all = AllFixtures(session);
  auto it = all.find(name);
  if (it == all.end() || it->second.deleted) return std::nullopt;
  try {
    core::CheckParent(name, parent, all);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  const std::string keep = "fixture attach " + name + " keeps its world pose, ";
  std::optional<std::pair<Eigen::VectorXd, core::Pose>> robot;  // q, base: read once
  const core::LinkPoseProvider links = [&](const std::string& link) -> std::optional<core::Pose> {
    if (model == nullptr) {
      throw std::runtime_error(keep + "which needs the robot model for link:" + link +
                               " (jig --robot URDF); or give pose=\"...\" relative to the new "
                               "parent");
    }
    const int index = model->LinkIndex(link);
    if (index < 0) {
      throw std::invalid_argument("fixture attach " + name + ": no link '" + link + "' in robot '" +
                                  model->name() + "'");
    }
    if (!robot) {
      const dds::RobotStateView r = executor ? executor->state() : dds::RobotStateView{};
      if (!r.valid) {
        throw std::runtime_error(keep + "which needs the pose of link:" + link +
                                 ", but no robot state is known (is jig-executor running?); or "
                                 "give pose=\"...\" relative to the new parent");
      }
      if (r.joint_names.empty() && r.q.size() > 0) {
        throw std::runtime_error(keep + "which needs the pose of link:" + link +
                                 ", but the robot's joint names have not arrived yet (the "
                                 "robot description); try again in a moment, or give "
                                 "pose=\"...\" relative to the new parent");
      }
      robot.emplace(*ConfigurationOf(r, *model), r.base());
    }
    return core::Pose::FromIsometry(
        model->LinkPose(robot->first, index, robot->second.ToIsometry()));
  };
  const core::Pose world = core::ResolveInWorld(name, all, links);
  core::Pose parent_world;
  if (parent.kind == core::FrameRef::Kind::kLink) {
    parent_world = *links(parent.name);
  } else if (parent.kind == core::FrameRef::Kind::kFixture) {
    parent_world = core::ResolveInWorld(parent.name, all, links);
  }
  return parent_world.Inverse() * world;
}

}  // namespace

// ---- Printer

Printer::Printer(bool json, Sink sink) : json_(json), sink_(std::move(sink)) {}

void Printer::Emit(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sink_) {
    sink_(line);
  } else {
    std::cout << line << std::endl;
  }
}

void Printer::EmitJson(const Json& object) {
  // Text from other operators may not be UTF-8: replaced, not a reason to stop.
  Emit(object.dump(-1, ' ', false, Json::error_handler_t::replace));
}

void Printer::Text(const std::string& line) { Emit(line); }

void Printer::JsonEvent(const Json& fields, const std::string& human) {
  if (!json_) {
    Emit(human);
    return;
  }
  Json o = {{"type", "event"}};
  for (const auto& [key, value] : fields.items()) o[key] = value;
  EmitJson(o);
}

void Printer::Result(const std::string& command, bool ok, const std::string& human,
                     const Json& fields, const std::string& error) {
  if (json_) {
    Json o = {{"type", "result"}, {"command", command}, {"ok", ok}};
    if (!ok) o["error"] = error;
    if (ok && !human.empty()) o["message"] = human;
    if (fields.is_object()) {
      for (const auto& [key, value] : fields.items()) o[key] = value;
    }
    EmitJson(o);
  } else if (ok) {
    if (!human.empty()) Emit(human);
  } else {
    Emit("error: " + error);
  }
}

void Printer::PlanEvent(const plan::PlanResult& r) {
  double motion = 0;
  for (const auto& seg : r.segments) motion += seg.duration();
  if (json_) {
    Json o = {{"type", "event"},
              {"event", "plan"},
              {"id", r.id},
              {"operator", r.operator_name},
              {"status", plan::StatusName(r.status)},
              {"ok", r.ok()},
              {"segments", r.segments.size()},
              {"motion_s", motion},
              {"planning_ms", r.planning_time_s * 1000}};
    if (!r.ok()) {
      o["failed_step"] = r.failed_step;
      o["reason"] = r.reason;
    }
    EmitJson(o);
    return;
  }
  const std::string ms = core::FormatFixed(r.planning_time_s * 1000, 1);
  if (r.ok()) {
    Emit(fmt::format("* plan {} ({}): {} segments, {} s of motion, planned in {} ms", r.id,
                     r.operator_name, r.segments.size(), core::FormatFixed(motion, 1), ms));
  } else {
    Emit(fmt::format("! plan {} ({}) {}: {}", r.id, r.operator_name, plan::StatusName(r.status),
                     r.reason));
  }
}

void Printer::ExecutorEvent(const dds::ExecutorEventView& e) {
  if (json_) {
    EmitJson({{"type", "event"},
              {"event", "executor"},
              {"kind", e.type},
              {"segment", e.segment},
              {"detail", e.detail},
              {"sim_time_s", e.sim_time_s},
              {"index", e.index}});
    return;
  }
  if (e.type == "command") return;  // every operator's commands: too chatty for a terminal
  // A guided hand or keyboard jogging sends a teleop step many times a second, each
  // acknowledged by a motion start and end; the status line shows the mode instead.
  if ((e.type == "motion_started" || e.type == "motion_ended") && e.detail == "teleop") return;
  const bool bad = e.type == "segment_refused" || e.type == "stopped" || e.type == "estop" ||
                   e.type == "aborted";
  Emit(fmt::format("{} robot t={} {}{}{}", bad ? "!" : "*", core::FormatFixed(e.sim_time_s, 2),
                   e.type, e.segment.empty() ? "" : " " + e.segment,
                   e.detail.empty() ? "" : ": " + e.detail));
}

void Printer::ChatEvent(const dds::ChatLine& line) {
  if (json_) {
    EmitJson({{"type", "event"},
              {"event", "said"},
              {"operator", line.operator_name},
              {"text", line.text}});
    return;
  }
  Emit("> " + line.operator_name + ": " + line.text);
}

void Printer::FactEvent(const dds::FactSetting& fact) {
  if (json_) {
    EmitJson({{"type", "event"},
              {"event", "fact"},
              {"operator", fact.operator_name},
              {"fact", fact.name},
              {"holds", fact.holds}});
    return;
  }
  Emit("* " + fact.operator_name + ": " + fact.name + (fact.holds ? " holds" : " does not hold"));
}

void Printer::Fired(const std::string& fixture, const std::string& action, double time_s) {
  if (json_) {
    EmitJson({{"type", "event"},
              {"event", "fired"},
              {"fixture", fixture},
              {"action", action},
              {"time_s", time_s}});
    return;
  }
  Emit(fmt::format("* {} pressed: {} (at {} s)", fixture, action, core::FormatFixed(time_s, 2)));
}

void Printer::Event(const dds::SessionEvent& e) {
  using T = dds::SessionEvent::Type;
  if (json_) {
    Json o = {{"type", "event"},
              {"event", dds::EventTypeName(e.type)},
              {"fixture", e.fixture},
              {"author", e.author},
              {"revision", e.revision}};
    if (e.type == T::kConflictLost) o["lost_revision"] = e.lost_revision;
    if (!e.detail.empty()) o[e.type == T::kRenamed ? "new_name" : "detail"] = e.detail;
    o["applied_ns"] = e.applied_ns;
    if (e.written_ns) o["written_ns"] = e.written_ns;
    EmitJson(o);
    return;
  }
  switch (e.type) {
    case T::kCreated:
      Emit(fmt::format("* {} created {} (r{})", e.author, e.fixture, e.revision));
      break;
    case T::kUpdated:
      Emit(fmt::format("* {} updated {} (r{})", e.author, e.fixture, e.revision));
      break;
    case T::kDeleted:
      Emit(fmt::format("* {} deleted {}", e.author, e.fixture));
      break;
    case T::kConflictLost:
      Emit(fmt::format("! conflict: your edit of {} (r{}) lost to {}'s concurrent edit (r{})",
                       e.fixture, e.lost_revision, e.author, e.revision));
      break;
    case T::kRenamed:
      Emit(fmt::format("! {} was created by another operator at the same moment: yours is now {}",
                       e.fixture, e.detail));
      break;
    case T::kDropped:
      Emit(fmt::format("! dropped an invalid sample of {} from {}: {}", e.fixture, e.author,
                       e.detail));
      break;
    case T::kParentCycle:
      Emit(fmt::format("! parent cycle: {}", e.detail));
      break;
    case T::kActivity:
      if (e.fixture.empty()) {
        Emit(fmt::format("* {} is {}", e.author, e.detail.empty() ? "idle" : e.detail));
      } else {
        Emit(fmt::format("* {} is {} {}", e.author, e.detail, e.fixture));
      }
      break;
  }
}

// ---- Dispatch

CommandLine& Client::Call::options() {
  if (!parsed) parsed = CommandLine::FromWords(words);
  return *parsed;
}

std::string Client::Call::arg(std::size_t i) {
  const auto& positional = options().positional;
  return i < positional.size() ? positional[i] : "";
}

std::chrono::milliseconds Client::Call::Timeout(double fallback_s, double* seconds) {
  const auto& opts = options().options;
  const auto it = opts.find("timeout");
  const double s = it == opts.end() ? fallback_s : ParseSeconds("timeout", it->second);
  if (seconds) *seconds = s;
  return std::chrono::milliseconds(static_cast<long long>(s * 1000));
}

Client::Client(dds::FixtureSession& session, Printer& printer)
    : session_(session), printer_(printer) {}

const Client::Command* Client::Find(const std::vector<std::string>& words) {
  if (words.empty()) return nullptr;
  const std::string first = words[0] == "exit" ? "quit" : words[0];
  if (words.size() > 1) {
    const std::string two = first + " " + words[1];
    for (const Command& c : Commands()) {
      if (two == c.name) return &c;
    }
  }
  for (const Command& c : Commands()) {
    if (first == c.name) return &c;
  }
  return nullptr;
}

std::string Client::UsageOf(const std::string& name) {
  for (const Command& c : Commands()) {
    if (name == c.name) return c.usage;
  }
  return "";
}

std::string Client::Help(const std::string& command) {
  std::string out;
  if (command.empty()) {
    out = "Commands:\n";
    for (const Command& c : Commands()) out += fmt::format("  {}\n", c.usage);
    return out + "Type `help COMMAND` for details, `kinds` for the fixture kinds.";
  }
  for (const Command& c : Commands()) {
    if (command == c.name || command == Verb(c.name)) {
      out += fmt::format("{}\n    {}\n", c.usage, c.help);
    }
  }
  if (out.empty()) throw std::invalid_argument("no command '" + command + "' (try `help`)");
  out.pop_back();
  return out;
}

bool Client::Execute(const std::string& line) {
  Call call;
  call.line = line;
  try {
    call.words = SplitWords(line);
  } catch (const std::exception& e) {
    printer_.Result(line, false, "", {}, e.what());
    return false;
  }
  const std::vector<std::string>& words = call.words;
  if (words.empty() && !in_plan_block_) return true;
  try {
    if (in_plan_block_) return PlanBlockLine(call);
    // A request in the paper's syntax is a plan command by itself.
    const Command* command = words[0].rfind("Plan(", 0) == 0 ? Find({"plan"}) : Find(words);
    if (command == nullptr) {
      if (words[0] == "fixture") {
        throw std::invalid_argument(
            words.size() == 1
                ? "usage: fixture create|set|attach|delete|list|show|render|edit|done|digest ..."
                : "unknown command 'fixture " + words[1] + "' (try `help fixture`)");
      }
      if (words[0] == "wait") {
        throw std::invalid_argument(
            "usage: wait fixture NAME [revision>=N] [timeout=S] | wait fixtures N [timeout=S] | "
            "wait gone NAME | wait link [timeout=S]");
      }
      const auto& positional = call.options().positional;
      throw std::invalid_argument("unknown command '" +
                                  (positional.empty() ? line : positional[0]) + "' (try `help`)");
    }
    call.name = command->name;
    switch (command->needs) {
      case Needs::kSession:
        call.options();  // refuses a bad option (a key given twice) before anything runs
        break;
      case Needs::kPlanning:
        if (!plans_) throw std::runtime_error("planning is not available in this client");
        break;
      case Needs::kExecutor:
        if (!executor_) throw std::runtime_error("robot commands are not available in this client");
        WaitForExecutor();
        break;
      case Needs::kChat:
        if (!chat_) throw std::runtime_error("the voice loop is not available in this client");
        break;
      case Needs::kTeleprog:
        if (!participant_) {
          throw std::runtime_error("teleprogramming is not available in this client");
        }
        break;
    }
    WarnIfSlow(call.name);
    return (this->*command->run)(call);
  } catch (const std::exception& e) {
    std::string command = words[0];
    if (words.size() > 1 &&
        (words[0] == "fixture" || words[0] == "wait" || words[0] == "teleprogram"))
      command += " " + words[1];
    printer_.Result(command, false, "", {}, e.what());
    return false;
  }
}

std::vector<std::string> Client::Complete(const std::string& before,
                                          const std::string& word) const {
  std::vector<std::string> words;
  try {
    words = SplitWords(before);
  } catch (...) {
    return {};
  }
  std::vector<std::string> candidates;
  auto add = [&candidates](const std::string& c) {
    if (std::find(candidates.begin(), candidates.end(), c) == candidates.end()) {
      candidates.push_back(c);
    }
  };
  auto verbs = [&add] {
    for (const Command& c : Commands()) add(Verb(c.name));
  };
  const Command* command = Find(words);
  // The words after the command's name.
  const std::size_t name_words =
      command == nullptr ? 0 : (Verb(command->name) == command->name ? 1 : 2);
  if (words.empty()) {
    verbs();
  } else if (words.size() == 1) {
    // A two-word command's second word, or the first argument of a one-word one.
    for (const Command& c : Commands()) {
      const std::string name = c.name;
      if (Verb(name) == words[0] && name != words[0]) add(name.substr(words[0].size() + 1));
    }
  }
  if (command != nullptr && candidates.empty()) {
    const std::size_t arg = words.size() - name_words;  // which argument is being typed
    if (arg == 0) {
      switch (command->completes) {
        case Completes::kKind:
          candidates = core::KindRegistry::Builtin().Names();
          break;
        case Completes::kFixture:
          for (const auto& f : session_.Live()) add(f.name);
          break;
        case Completes::kPlan:
          if (plans_) {
            for (const auto& r : plans_->All()) add(r.id);
          }
          break;
        case Completes::kCommand:
          verbs();
          break;
        case Completes::kWizard:
          for (const char* w : {"valve", "hinge", "pick", "place", "cut"}) add(w);
          break;
        case Completes::kNothing:
          break;
      }
    } else if (command->completes == Completes::kWizard) {
      // Every word after the wizard's name is a fixture.
      for (const auto& f : session_.Live()) add(f.name);
    } else if (command->params) {
      // Parameter names of the fixture's kind, parent frames.
      std::string kind = command->completes == Completes::kKind ? words[name_words] : "";
      if (kind.empty()) {
        if (auto f = session_.Get(words[name_words])) kind = f->kind;
      }
      if (const core::FixtureKind* k = core::KindRegistry::Builtin().Find(kind)) {
        for (const auto& p : k->params()) add(p.name + "=");
      }
      add("pose=");
      add("parent=");
      if (word.rfind("parent=", 0) == 0) {
        candidates = {"parent=world"};
        for (const auto& f : session_.Live()) candidates.push_back("parent=fixture:" + f.name);
      }
    }
  }
  std::vector<std::string> out;
  for (const auto& c : candidates) {
    if (c.compare(0, word.size(), word) == 0) out.push_back(c);
  }
  return out;
}

// ---- The session's commands

bool Client::FixtureCreate(Call& call) {
  CommandLine& cmd = call.options();
  ExpectPositional(cmd, 3, 4, UsageOf(call.name));
  core::FrameRef parent = core::FrameRef::World();
  if (cmd.options.count("parent")) parent = core::FrameRef::Parse(cmd.options["parent"]);
  const core::Pose pose = PoseOption(cmd).value_or(core::Pose{});
  core::Fixture f =
      session_.Create(call.arg(2), call.arg(3), parent, pose, Params(cmd, {"parent", "pose"}));
  printer_.Result(call.name, true,
                  fmt::format("created {} ({}, r{})", f.name, f.kind, f.stamp.revision),
                  NameAndRevision(f), "");
  return true;
}

bool Client::FixtureSet(Call& call) {
  CommandLine& cmd = call.options();
  ExpectPositional(cmd, 3, 3, UsageOf(call.name));
  const std::optional<core::Pose> pose = PoseOption(cmd);
  const auto params = Params(cmd, {"pose"});
  if (!pose && params.empty()) throw std::invalid_argument("usage: " + UsageOf(call.name));
  const std::string name = call.arg(2);
  if (activity_fixture_ != name) {
    session_.PublishActivity(name, "editing");
    activity_fixture_ = name;
  }
  core::Fixture f = session_.Set(name, params, pose);
  printer_.Result(call.name, true, fmt::format("updated {} (r{})", f.name, f.stamp.revision),
                  NameAndRevision(f), "");
  return true;
}

bool Client::FixtureAttach(Call& call) {
  CommandLine& cmd = call.options();
  const std::string usage = UsageOf(call.name);
  ExpectPositional(cmd, 3, 3, usage);
  RejectOptions(cmd, {"parent", "pose"}, usage);
  if (!cmd.options.count("parent")) throw std::invalid_argument("usage: " + usage);
  const core::FrameRef parent = core::FrameRef::Parse(cmd.options["parent"]);
  std::optional<core::Pose> pose = PoseOption(cmd);
  if (!pose) pose = KeepWorldPose(session_, executor_, model_, call.arg(2), parent);
  core::Fixture f = session_.Attach(call.arg(2), parent, pose);
  Json fields = NameAndRevision(f);
  fields["parent"] = f.parent.ToString();
  printer_.Result(
      call.name, true,
      fmt::format("attached {} to {} (r{})", f.name, f.parent.ToString(), f.stamp.revision), fields,
      "");
  return true;
}

bool Client::FixtureDelete(Call& call) {
  CommandLine& cmd = call.options();
  ExpectPositional(cmd, 3, 3, UsageOf(call.name));
  RejectOptions(cmd, {}, UsageOf(call.name));
  core::Fixture f = session_.Delete(call.arg(2));
  printer_.Result(call.name, true, "deleted " + f.name, NameAndRevision(f), "");
  return true;
}

bool Client::FixtureList(Call& call) {
  ExpectPositional(call.options(), 2, 2, UsageOf(call.name));
  const std::vector<core::Fixture> live = session_.Live();
  Json items = Json::array();
  std::vector<std::string> lines;
  for (const auto& f : live) {
    items.push_back(FixtureSummary(f));
    lines.push_back(fmt::format("{:<20} {:<15} r{:<4} {:<10} {}", f.name, f.kind, f.stamp.revision,
                                f.stamp.author, f.parent.ToString()));
  }
  const std::string human = lines.empty() ? "no fixtures" : core::Join(lines, "\n");
  printer_.Result(call.name, true, human, {{"count", live.size()}, {"fixtures", items}}, "");
  return true;
}

bool Client::FixtureShow(Call& call) {
  ExpectPositional(call.options(), 3, 3, UsageOf(call.name));
  auto f = session_.Get(call.arg(2));
  if (!f) throw std::invalid_argument("no fixture named '" + call.arg(2) + "'");
  Json o = FixtureSummary(*f);
  std::string human =
      fmt::format("{} ({}) r{} by {}\n  parent {}  pose {}", f->name, f->kind, f->stamp.revision,
                  f->stamp.author, f->parent.ToString(), f->pose.ToShortString());
  Json params = Json::object();
  for (const auto& [name, value] : f->params) {
    params[name] = core::FormatParam(value);
    human += fmt::format("\n  {} = {}", name, core::FormatParam(value));
  }
  o["params"] = params;
  Json constraints = Json::array();
  const core::FixtureMap all = AllFixtures(session_);
  try {
    const core::Pose world = core::ResolveInWorld(f->name, all, {});
    o["world_pose"] = world.ToShortString();
    human += "\n  world pose " + world.ToShortString();
    core::ConstraintContext context;
    context.fixture_in_world = world;
    context.fixtures = &all;
    context.fixture_in_world_of = [&all](const std::string& n) {
      return core::ResolveInWorld(n, all, {});
    };
    for (const auto& c : core::KindRegistry::Builtin().Get(f->kind).Constraints(*f, context)) {
      constraints.push_back({{"name", c.name},
                             {"subject", c.subject},
                             {"along", c.usable_along},
                             {"closes_chain", c.closes_chain},
                             {"origin", c.tsr.origin.ToShortString()}});
      human += fmt::format("\n  constraint {}.{} ({}{}{}): {}", f->name, c.name, c.subject,
                           c.usable_along ? ", along" : "", c.closes_chain ? ", closed chain" : "",
                           c.description);
    }
  } catch (const std::exception& e) {
    o["unresolved"] = e.what();
    human += std::string("\n  not resolvable now: ") + e.what();
  }
  o["constraints"] = constraints;
  printer_.Result(call.name, true, human, {{"fixture", o}}, "");
  return true;
}

bool Client::FixtureEdit(Call& call) {
  ExpectPositional(call.options(), 3, 3, UsageOf(call.name));
  const std::string name = call.arg(2);
  if (!session_.Get(name)) throw std::invalid_argument("no fixture named '" + name + "'");
  session_.PublishActivity(name, "editing");
  activity_fixture_ = name;
  printer_.Result(call.name, true, "editing " + name, {{"name", name}}, "");
  return true;
}

bool Client::FixtureDone(Call& call) {
  session_.PublishActivity("", "idle");
  activity_fixture_.clear();
  printer_.Result(call.name, true, "", {}, "");
  return true;
}

void Client::EndActivity() {
  if (activity_fixture_.empty()) return;
  session_.PublishActivity("", "idle");
  activity_fixture_.clear();
}

bool Client::FixtureDigest(Call& call) {
  const std::string hex = fmt::format("{:016x}", Fnv1a(session_.Digest()));
  const std::size_t count = session_.Live().size();
  printer_.Result(call.name, true, fmt::format("{} ({} fixtures)", hex, count),
                  {{"digest", hex}, {"count", count}}, "");
  return true;
}

bool Client::Kinds(Call& call) {
  const auto& registry = core::KindRegistry::Builtin();
  const std::string which = call.arg(1);
  if (which.empty()) {
    std::vector<std::string> lines;
    const std::vector<std::string> names = registry.Names();
    for (const auto& n : names) lines.push_back(n + ": " + registry.Get(n).summary());
    printer_.Result("kinds", true, core::Join(lines, "\n"), {{"kinds", names}}, "");
    return true;
  }
  const core::FixtureKind& kind = registry.Get(which);
  std::string human = kind.name() + ": " + kind.summary();
  Json params = Json::array();
  for (const auto& p : kind.params()) {
    human += fmt::format(
        "\n  {} ({}){}: {}", p.name, core::ParamTypeName(p.type),
        p.default_value ? " = " + core::FormatParam(*p.default_value) : std::string(", required"),
        p.doc);
    Json jp = {{"name", p.name}, {"type", core::ParamTypeName(p.type)}, {"doc", p.doc}};
    if (p.default_value) jp["default"] = core::FormatParam(*p.default_value);
    params.push_back(jp);
  }
  printer_.Result("kinds", true, human, {{"kind", kind.name()}, {"params", params}}, "");
  return true;
}

bool Client::Activity(Call&) {
  std::vector<std::string> lines;
  Json items = Json::array();
  for (const auto& [op, a] : session_.Activities()) {
    if (a.fixture.empty()) continue;
    lines.push_back(op + " is " + a.action + " " + a.fixture);
    items.push_back({{"operator", op}, {"fixture", a.fixture}, {"action", a.action}});
  }
  const std::string human = lines.empty() ? "nobody is editing" : core::Join(lines, "\n");
  printer_.Result("activity", true, human, {{"activity", items}}, "");
  return true;
}

// The session's waits: `wait WHAT ARG` with only the `allowed` options; their
// timeout (default 10 s) in milliseconds, and in seconds in `*timeout`.
std::chrono::milliseconds Client::StartWait(Call& call, const std::vector<std::string>& allowed,
                                            double* timeout) {
  const auto ms = call.Timeout(10.0, timeout);
  ExpectPositional(call.options(), 3, 3, UsageOf(call.name));
  RejectOptions(call.options(), allowed, UsageOf(call.name));
  return ms;
}

bool Client::WaitFixture(Call& call) {
  CommandLine& cmd = call.options();
  double timeout = 0;
  const auto ms = StartWait(call, {"timeout", "revision>"}, &timeout);
  std::uint64_t revision = 1;
  if (cmd.options.count("revision>")) revision = WholeNumber(cmd.options["revision>"], "revision");
  const std::string name = call.arg(2);
  std::uint64_t got = 0;
  const bool ok = session_.WaitUntil(
      [&](const core::FixtureStore& s) {
        const core::Fixture* f = s.FindLive(name);
        got = f ? f->stamp.revision : 0;
        return f && f->stamp.revision >= revision;
      },
      ms);
  if (!ok) {
    throw std::runtime_error(fmt::format("timed out after {} s waiting for {} at revision >= {}{}",
                                         core::FormatNumber(timeout), name, revision,
                                         got ? fmt::format(" (have r{})", got) : " (not present)"));
  }
  printer_.Result(call.name, true, fmt::format("{} at r{}", name, got),
                  {{"name", name}, {"revision", got}}, "");
  return true;
}

bool Client::WaitFixtures(Call& call) {
  double timeout = 0;
  const auto ms = StartWait(call, {"timeout"}, &timeout);
  const std::string wanted = call.arg(2);
  const std::uint64_t n = WholeNumber(wanted, "count");
  std::size_t have = 0;
  const bool ok = session_.WaitUntil(
      [&](const core::FixtureStore& s) {
        have = s.LiveCount();
        return have >= n;
      },
      ms);
  if (!ok) {
    throw std::runtime_error(fmt::format("timed out after {} s waiting for {} fixtures (have {})",
                                         core::FormatNumber(timeout), wanted, have));
  }
  printer_.Result(call.name, true, fmt::format("{} fixtures", have), {{"count", have}}, "");
  return true;
}

bool Client::WaitReaders(Call& call) {
  double timeout = 0;
  const auto ms = StartWait(call, {"timeout"}, &timeout);
  const std::string wanted = call.arg(2);
  const std::uint64_t n = WholeNumber(wanted, "count");
  const auto until = std::chrono::steady_clock::now() + ms;
  int have = session_.MatchedReaders();
  // Discovery has no event to wait on here; a short poll is cheap next to a match.
  while (have < static_cast<int>(n) && std::chrono::steady_clock::now() < until &&
         !(interrupt_ && *interrupt_)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    have = session_.MatchedReaders();
  }
  if (have < static_cast<int>(n)) {
    throw std::runtime_error(
        fmt::format("timed out after {} s waiting for {} fixture readers (have {})",
                    core::FormatNumber(timeout), wanted, have));
  }
  printer_.Result(call.name, true, fmt::format("{} fixture readers", have), {{"count", have}}, "");
  return true;
}

bool Client::WaitGone(Call& call) {
  double timeout = 0;
  const auto ms = StartWait(call, {"timeout"}, &timeout);
  const std::string name = call.arg(2);
  const bool ok = session_.WaitUntil(
      [&](const core::FixtureStore& s) { return s.FindLive(name) == nullptr; }, ms);
  if (!ok) {
    throw std::runtime_error(fmt::format("timed out after {} s waiting for {} to be deleted",
                                         core::FormatNumber(timeout), name));
  }
  printer_.Result(call.name, true, name + " is gone", {{"name", name}}, "");
  return true;
}

bool Client::Sleep(Call& call) {
  ExpectPositional(call.options(), 2, 2, UsageOf(call.name));
  const double s = ParseSeconds("sleep", call.arg(1));
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<long long>(s * 1000));
  while (std::chrono::steady_clock::now() < until && !(interrupt_ && *interrupt_)) {
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        std::chrono::milliseconds(50), until - std::chrono::steady_clock::now()));
  }
  printer_.Result("sleep", true, "", {}, "");
  return true;
}

bool Client::HelpCommand(Call& call) {
  const auto& positional = call.options().positional;
  const std::string topic =
      core::Join(std::vector<std::string>(positional.begin() + 1, positional.end()), " ");
  const std::string text = Help(topic);
  printer_.Result("help", true, text, {{"help", text}}, "");
  return true;
}

bool Client::Quit(Call&) {
  quit_ = true;
  printer_.Result("quit", true, "", {}, "");
  return true;
}

bool Client::Say(Call& call) {
  const std::vector<std::string>& w = call.words;
  const std::string text = core::Join(std::vector<std::string>(w.begin() + 1, w.end()), " ");
  if (text.empty()) throw std::invalid_argument("usage: " + UsageOf("say"));
  chat_->Say(text);
  printer_.Result("say", true, "said \"" + text + "\"", {{"text", text}}, "");
  return true;
}

bool Client::WaitSaid(Call& call) {
  // wait said TEXT... [timeout=S]
  const std::vector<std::string>& w = call.words;
  std::size_t end = w.size();
  double timeout = 60;
  if (end > 2 && w[end - 1].rfind("timeout=", 0) == 0) {
    timeout = ParseSeconds("timeout", w[end - 1].substr(8));
    --end;
  }
  const std::string text =
      core::Join(std::vector<std::string>(w.begin() + 2, w.begin() + end), " ");
  if (text.empty()) throw std::invalid_argument("usage: " + UsageOf("wait said"));
  std::string who;
  const bool heard = chat_->WaitUntil(
      [&](const std::vector<dds::ChatLine>& lines) {
        for (const auto& l : lines) {
          if (l.text == text) {
            who = l.operator_name;
            return true;
          }
        }
        return false;
      },
      std::chrono::milliseconds(static_cast<long long>(timeout * 1000)));
  if (!heard) {
    throw std::runtime_error(
        fmt::format("timed out after {} s: nobody said \"{}\"", core::FormatNumber(timeout), text));
  }
  printer_.Result("wait said", true, who + " said \"" + text + "\"",
                  {{"text", text}, {"operator", who}}, "");
  return true;
}

}  // namespace jig::client
