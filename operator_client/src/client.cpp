#include "jig/client/client.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <set>
#include <thread>

#include "jig/client/command_line.h"
#include "jig/core/fixture_kind.h"
#include "jig/core/frames.h"

namespace jig::client {
namespace {

using core::JsonObject;

struct CommandHelp {
  const char* name;
  const char* usage;
  const char* text;
};

const std::vector<CommandHelp>& Commands() {
  static const std::vector<CommandHelp> commands = {
      {"fixture create", "fixture create KIND [NAME] [parent=FRAME] [pose=\"x y z r p y\"] [PARAM=VALUE ...]",
       "Creates a fixture (NAME defaults to KIND1, KIND2, ...). FRAME is world, link:LINK or "
       "fixture:NAME. Poses are metres and radians, or x y z qw qx qy qz."},
      {"fixture set", "fixture set NAME [pose=\"x y z r p y\"] PARAM=VALUE ...",
       "Changes parameters and/or the pose of a fixture."},
      {"fixture attach", "fixture attach NAME parent=FRAME [pose=\"...\"]",
       "Gives a fixture a new parent frame. Without pose= it keeps its world pose (links at the "
       "robot's current state); with pose= that pose is relative to the new parent."},
      {"fixture delete", "fixture delete NAME", "Deletes a fixture (leaves a tombstone)."},
      {"fixture list", "fixture list", "Lists the live fixtures."},
      {"fixture show", "fixture show NAME",
       "Shows a fixture: parameters, world pose and constraints."},
      {"fixture edit", "fixture edit NAME",
       "Tells the other operators you are editing NAME (until `fixture done`)."},
      {"fixture done", "fixture done", "Ends the activity started by `fixture edit`."},
      {"fixture digest", "fixture digest",
       "Prints a digest of the live fixtures: equal digests mean identical state."},
      {"kinds", "kinds [KIND]", "Lists the fixture kinds, or one kind's parameters."},
      {"activity", "activity", "Shows who is editing which fixture."},
      {"wait fixture", "wait fixture NAME [revision>=N] [timeout=S]",
       "Waits until fixture NAME exists (at revision N or later). Default timeout 10 s."},
      {"wait fixtures", "wait fixtures N [timeout=S]",
       "Waits until at least N live fixtures are known. Default timeout 10 s."},
      {"wait gone", "wait gone NAME [timeout=S]", "Waits until fixture NAME is deleted or absent."},
      {"plan", "plan Plan(...)[; Plan(...)...] [budget=S]  |  plan {  Plan(...) lines  }",
       "Sends a composite plan request in the paper's syntax: Plan(to=F.c) or "
       "Plan(along=F.c, to=G.d). A block starts with `plan {` (or `plan budget=S {`) and ends "
       "with `}`."},
      {"plan send", "plan send [budget=S]", "Sends the request the last wizard expanded."},
      {"plan show", "plan show ID [joints]",
       "Shows a plan: steps, status, segments, durations, tags, where it failed and why, the "
       "end-effector path and final poses per step, and with `joints` the joint trajectory."},
      {"plans", "plans", "Lists every plan result seen (from every operator)."},
      {"wait plan", "wait plan [ID] [timeout=S]", "Waits for the result of plan ID (default: the last sent)."},
      {"wizard", "wizard valve|hinge GRASP AXIS | pick GRASP LIFT [DROP] | cut PATH APPROACH",
       "Expands a short command into a composite request and prints it; `plan send` sends it."},
      {"execute", "execute PLAN [step=K]", "Queues a plan's segments (or step K of it) on the robot and runs them."},
      {"preview", "preview PLAN [step=K]",
       "Runs step K (default 1) on a copy of the simulation and reports the outcome; the robot does not move."},
      {"step", "step", "Runs the next queued segment, then waits."},
      {"pause", "pause", "Pauses the running segment."},
      {"resume", "resume", "Resumes after pause or step."},
      {"abort", "abort", "Stops the running segment where it is and stops the queue."},
      {"clear", "clear", "Empties the queue."},
      {"estop", "estop [release]", "Emergency stop (brakes at once); `estop release` lifts it."},
      {"teleop", "teleop DX DY DZ [DROLL DPITCH DYAW]",
       "Moves the gripper by a small Cartesian step (m, rad, world frame); interrupts a trajectory."},
      {"drive", "drive DX DY DYAW", "Drives the base by (m, m, rad) in its own frame."},
      {"gripper", "gripper open|close", "Opens or closes the gripper."},
      {"queue", "queue", "The running segment and the queue."},
      {"robot", "robot", "The robot's state: mode, base, gripper pose, wrist wrench."},
      {"status", "status", "The executor's mode, state, current segment and last stop reason."},
      {"wait executed", "wait executed PLAN [step=K] [timeout=S]",
       "Waits until the plan's last segment (or step K) ended (ok) or the executor stopped it (fails, with "
       "the reason). Default timeout 60 s."},
      {"wait motion", "wait motion [timeout=S]",
       "Waits until the latest teleoperation or driving motion reached its goal (fails if it was cut "
       "short). Default timeout 60 s."},
      {"say", "say TEXT", "Says TEXT to every operator on the voice loop (`wait said` waits for it)."},
      {"wait said", "wait said TEXT [timeout=S]",
       "Waits until an operator (this one included) said TEXT. Default timeout 60 s."},
      {"sleep", "sleep S", "Pauses for S seconds."},
      {"help", "help [COMMAND]", "Lists the commands, or shows one."},
      {"quit", "quit", "Leaves the client."},
  };
  return commands;
}

std::string Join(const std::vector<std::string>& words, std::size_t from, std::size_t to) {
  std::string out;
  for (std::size_t i = from; i < to && i < words.size(); ++i) out += (i > from ? " " : "") + words[i];
  return out;
}

JsonObject FixtureSummary(const core::Fixture& f) {
  JsonObject o;
  o.Add("name", f.name)
      .Add("kind", f.kind)
      .Add("parent", f.parent.ToString())
      .Add("pose", f.pose.ToShortString())
      .Add("revision", f.stamp.revision)
      .Add("author", f.stamp.author);
  return o;
}

std::map<std::string, std::string> Params(const CommandLine& cmd,
                                          const std::vector<std::string>& reserved) {
  std::map<std::string, std::string> params;
  for (const auto& [key, value] : cmd.options) {
    bool skip = false;
    for (const auto& r : reserved) skip = skip || key == r;
    if (!skip) params[key] = value;
  }
  return params;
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
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (!ok) throw std::invalid_argument("unexpected '" + key + "=' (usage: " + usage + ")");
  }
}

const char* UsageOf(const std::string& name) {
  for (const auto& c : Commands()) {
    if (name == c.name) return c.usage;
  }
  return "";
}

// The pose under `parent` that keeps fixture `name` where it is in the world now
// (an operator models the drill where it stands, then hands it to the gripper).
// Links resolve at the robot's last published state. nullopt when the attach
// itself is invalid: the store then refuses it with its own message.
std::optional<core::Pose> KeepWorldPose(const dds::FixtureSession& session, const dds::ExecutorClient* executor,
                                        const robot::RobotModel* model, const std::string& name,
                                        const core::FrameRef& parent) {
  core::FixtureMap all;
  session.Read([&all](const core::FixtureStore& s) { all = s.all(); });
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
                               " (jig --robot URDF); or give pose=\"...\" relative to the new parent");
    }
    const int index = model->LinkIndex(link);
    if (index < 0) {
      throw std::invalid_argument("fixture attach " + name + ": no link '" + link + "' in robot '" + model->name() + "'");
    }
    if (!robot) {
      const dds::RobotStateView r = executor ? executor->state() : dds::RobotStateView{};
      if (!r.valid) {
        throw std::runtime_error(keep + "which needs the pose of link:" + link +
                                 ", but no robot state is known (is jig-executor running?); or give "
                                 "pose=\"...\" relative to the new parent");
      }
      Eigen::VectorXd q = model->Clamp(Eigen::VectorXd::Zero(model->num_variables()));
      for (std::size_t i = 0; i < r.joint_names.size() && static_cast<Eigen::Index>(i) < r.q.size(); ++i) {
        const int v = model->VariableIndex(r.joint_names[i]);
        if (v >= 0) q[v] = r.q[static_cast<Eigen::Index>(i)];
      }
      robot.emplace(q, r.base());
    }
    return model->LinkPose(robot->first, index, robot->second);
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

std::string FormatSeconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

}  // namespace

Printer::Printer(bool json, Sink sink) : json_(json), sink_(std::move(sink)) {}

void Printer::Emit(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sink_) {
    sink_(line);
  } else {
    std::cout << line << std::endl;
  }
}

void Printer::Text(const std::string& line) { Emit(line); }

void Printer::Result(const std::string& command, bool ok, const std::string& human,
                     const JsonObject& fields, const std::string& error) {
  if (json_) {
    JsonObject o;
    o.Add("type", "result").Add("command", command).Add("ok", ok);
    if (!ok) o.Add("error", error);
    if (ok && !human.empty()) o.Add("message", human);
    std::string body = o.str();
    if (!fields.empty()) {
      body.pop_back();
      body += "," + fields.str().substr(1);
    }
    Emit(body);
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
    JsonObject o;
    o.Add("type", "event").Add("event", "plan").Add("id", r.id).Add("operator", r.operator_name);
    o.Add("status", plan::StatusName(r.status)).Add("ok", r.ok());
    o.Add("segments", static_cast<std::uint64_t>(r.segments.size())).Add("motion_s", motion);
    o.Add("planning_ms", r.planning_time_s * 1000);
    if (!r.ok()) o.Add("failed_step", r.failed_step).Add("reason", r.reason);
    Emit(o.str());
    return;
  }
  std::ostringstream s;
  char ms[32];
  std::snprintf(ms, sizeof ms, "%.1f", r.planning_time_s * 1000);
  if (r.ok()) {
    char m[32];
    std::snprintf(m, sizeof m, "%.1f", motion);
    s << "* plan " << r.id << " (" << r.operator_name << "): " << r.segments.size()
      << " segments, " << m << " s of motion, planned in " << ms << " ms";
  } else {
    s << "! plan " << r.id << " (" << r.operator_name << ") " << plan::StatusName(r.status)
      << ": " << r.reason;
  }
  Emit(s.str());
}

void Printer::ExecutorEvent(const dds::ExecutorEventView& e) {
  if (json_) {
    JsonObject o;
    o.Add("type", "event").Add("event", "executor").Add("kind", e.type).Add("segment", e.segment)
        .Add("detail", e.detail).Add("sim_time_s", e.sim_time_s).Add("index", e.index);
    Emit(o.str());
    return;
  }
  if (e.type == "command") return;  // every operator's commands: too chatty for a terminal
  const bool bad = e.type == "segment_refused" || e.type == "stopped" || e.type == "estop" || e.type == "aborted";
  char t[32];
  std::snprintf(t, sizeof t, "%.2f", e.sim_time_s);
  Emit(std::string(bad ? "! " : "* ") + "robot t=" + t + " " + e.type +
       (e.segment.empty() ? "" : " " + e.segment) + (e.detail.empty() ? "" : ": " + e.detail));
}

void Printer::ChatEvent(const dds::ChatLine& line) {
  if (json_) {
    Emit(JsonObject().Add("type", "event").Add("event", "said").Add("operator", line.operator_name)
             .Add("text", line.text).str());
    return;
  }
  Emit("> " + line.operator_name + ": " + line.text);
}

void Printer::Event(const dds::SessionEvent& e) {
  using T = dds::SessionEvent::Type;
  if (json_) {
    JsonObject o;
    o.Add("type", "event").Add("event", dds::EventTypeName(e.type)).Add("fixture", e.fixture);
    o.Add("author", e.author).Add("revision", e.revision);
    if (e.type == T::kConflictLost) o.Add("lost_revision", e.lost_revision);
    if (!e.detail.empty()) o.Add(e.type == T::kRenamed ? "new_name" : "detail", e.detail);
    o.Add("applied_ns", e.applied_ns);
    if (e.written_ns) o.Add("written_ns", e.written_ns);
    Emit(o.str());
    return;
  }
  std::ostringstream s;
  switch (e.type) {
    case T::kCreated: s << "* " << e.author << " created " << e.fixture << " (r" << e.revision << ")"; break;
    case T::kUpdated: s << "* " << e.author << " updated " << e.fixture << " (r" << e.revision << ")"; break;
    case T::kDeleted: s << "* " << e.author << " deleted " << e.fixture; break;
    case T::kConflictLost:
      s << "! conflict: your edit of " << e.fixture << " (r" << e.lost_revision << ") lost to "
        << e.author << "'s concurrent edit (r" << e.revision << ")";
      break;
    case T::kRenamed:
      s << "! " << e.fixture << " was created by another operator at the same moment: yours is now "
        << e.detail;
      break;
    case T::kDropped:
      s << "! dropped an invalid sample of " << e.fixture << " from " << e.author << ": " << e.detail;
      break;
    case T::kActivity:
      if (e.fixture.empty()) {
        s << "* " << e.author << " is " << (e.detail.empty() ? "idle" : e.detail);
      } else {
        s << "* " << e.author << " is " << e.detail << " " << e.fixture;
      }
      break;
  }
  Emit(s.str());
}

Client::Client(dds::FixtureSession& session, Printer& printer)
    : session_(session), printer_(printer) {}

std::string Client::Help(const std::string& command) {
  std::ostringstream out;
  if (command.empty()) {
    out << "Commands:\n";
    for (const auto& c : Commands()) out << "  " << c.usage << "\n";
    out << "Type `help COMMAND` for details, `kinds` for the fixture kinds.";
    return out.str();
  }
  for (const auto& c : Commands()) {
    std::string name = c.name;
    if (name == command || name.substr(0, name.find(' ')) == command) {
      out << c.usage << "\n    " << c.text << "\n";
    }
  }
  std::string text = out.str();
  if (text.empty()) throw std::invalid_argument("no command '" + command + "' (try `help`)");
  text.pop_back();
  return text;
}

bool Client::Execute(const std::string& line) {
  std::vector<std::string> words;
  try {
    words = SplitWords(line);
  } catch (const std::exception& e) {
    printer_.Result(line, false, "", {}, e.what());
    return false;
  }
  if (words.empty() && !in_plan_block_) return true;
  try {
    if (in_plan_block_ || (!words.empty() && (words[0] == "plan" || words[0] == "plans" ||
                                              words[0] == "wizard" || words[0] == "Plan(" ||
                                              words[0].rfind("Plan(", 0) == 0 ||
                                              (words[0] == "wait" && words.size() > 1 && words[1] == "plan")))) {
      return RunPlan(words, line);
    }
    static const std::set<std::string> kRobotVerbs = {"execute", "step", "pause", "resume", "abort",
                                                      "clear", "estop", "teleop", "drive", "gripper", "preview",
                                                      "queue", "robot", "status"};
    if (kRobotVerbs.count(words[0]) || (words[0] == "wait" && words.size() > 1 &&
                                        (words[1] == "executed" || words[1] == "idle" || words[1] == "motion"))) {
      return RunRobot(words, line);
    }
    if (words[0] == "say" || (words[0] == "wait" && words.size() > 1 && words[1] == "said")) {
      return RunChat(words);
    }
    return Run(words, line);
  } catch (const std::exception& e) {
    std::string command = words[0];
    if (words.size() > 1 && (words[0] == "fixture" || words[0] == "wait")) command += " " + words[1];
    printer_.Result(command, false, "", {}, e.what());
    return false;
  }
}

bool Client::RunChat(const std::vector<std::string>& words) {
  if (!chat_) throw std::runtime_error("the voice loop is not available in this client");
  if (words[0] == "say") {
    const std::string text = Join(words, 1, words.size());
    if (text.empty()) throw std::invalid_argument(std::string("usage: ") + UsageOf("say"));
    chat_->Say(text);
    printer_.Result("say", true, "said \"" + text + "\"", JsonObject().Add("text", text), "");
    return true;
  }
  // wait said TEXT... [timeout=S]
  std::size_t end = words.size();
  double timeout = 60;
  if (end > 2 && words[end - 1].rfind("timeout=", 0) == 0) {
    timeout = ParseSeconds("timeout", words[end - 1].substr(8));
    --end;
  }
  const std::string text = Join(words, 2, end);
  if (text.empty()) throw std::invalid_argument(std::string("usage: ") + UsageOf("wait said"));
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
    char secs[32];
    std::snprintf(secs, sizeof secs, "%g", timeout);
    throw std::runtime_error(std::string("timed out after ") + secs + " s: nobody said \"" + text + "\"");
  }
  printer_.Result("wait said", true, who + " said \"" + text + "\"",
                  JsonObject().Add("text", text).Add("operator", who), "");
  return true;
}

bool Client::Run(const std::vector<std::string>& words, const std::string& line) {
  CommandLine cmd = CommandLine::Parse(line);
  const std::string verb = cmd.positional.empty() ? std::string() : cmd.positional[0];
  const std::string sub = cmd.positional.size() > 1 ? cmd.positional[1] : std::string();
  auto arg = [&cmd](std::size_t i) { return i < cmd.positional.size() ? cmd.positional[i] : ""; };
  const core::Author& me = session_.author();

  if (verb == "fixture") {
    const std::string command = "fixture " + sub;
    if (sub == "create") {
      ExpectPositional(cmd, 3, 4, UsageOf("fixture create"));
      core::FrameRef parent = core::FrameRef::World();
      if (cmd.options.count("parent")) parent = core::FrameRef::Parse(cmd.options["parent"]);
      core::Pose pose;
      if (cmd.options.count("pose")) pose = core::Pose::Parse(cmd.options["pose"]);
      core::Fixture f = session_.Create(arg(2), arg(3), parent, pose, Params(cmd, {"parent", "pose"}));
      printer_.Result(command, true, "created " + f.name + " (" + f.kind + ", r" + std::to_string(f.stamp.revision) + ")",
                      JsonObject().Add("name", f.name).Add("revision", f.stamp.revision), "");
      return true;
    }
    if (sub == "set") {
      ExpectPositional(cmd, 3, 3, UsageOf("fixture set"));
      std::optional<core::Pose> pose;
      if (cmd.options.count("pose")) pose = core::Pose::Parse(cmd.options["pose"]);
      auto params = Params(cmd, {"pose"});
      if (!pose && params.empty()) throw std::invalid_argument("usage: " + std::string(UsageOf("fixture set")));
      if (activity_fixture_ != arg(2)) {
        session_.PublishActivity(arg(2), "editing");
        activity_fixture_ = arg(2);
      }
      core::Fixture f = session_.Set(arg(2), params, pose);
      printer_.Result(command, true, "updated " + f.name + " (r" + std::to_string(f.stamp.revision) + ")",
                      JsonObject().Add("name", f.name).Add("revision", f.stamp.revision), "");
      return true;
    }
    if (sub == "attach") {
      ExpectPositional(cmd, 3, 3, UsageOf("fixture attach"));
      RejectOptions(cmd, {"parent", "pose"}, UsageOf("fixture attach"));
      if (!cmd.options.count("parent")) throw std::invalid_argument("usage: " + std::string(UsageOf("fixture attach")));
      const core::FrameRef parent = core::FrameRef::Parse(cmd.options["parent"]);
      std::optional<core::Pose> pose;
      if (cmd.options.count("pose")) {
        pose = core::Pose::Parse(cmd.options["pose"]);
      } else {
        pose = KeepWorldPose(session_, executor_, model_, arg(2), parent);
      }
      core::Fixture f = session_.Attach(arg(2), parent, pose);
      printer_.Result(command, true, "attached " + f.name + " to " + f.parent.ToString() + " (r" + std::to_string(f.stamp.revision) + ")",
                      JsonObject().Add("name", f.name).Add("revision", f.stamp.revision).Add("parent", f.parent.ToString()), "");
      return true;
    }
    if (sub == "delete") {
      ExpectPositional(cmd, 3, 3, UsageOf("fixture delete"));
      RejectOptions(cmd, {}, UsageOf("fixture delete"));
      core::Fixture f = session_.Delete(arg(2));
      printer_.Result(command, true, "deleted " + f.name,
                      JsonObject().Add("name", f.name).Add("revision", f.stamp.revision), "");
      return true;
    }
    if (sub == "list") {
      ExpectPositional(cmd, 2, 2, UsageOf("fixture list"));
      std::vector<core::Fixture> live = session_.Live();
      std::vector<JsonObject> items;
      std::ostringstream human;
      if (live.empty()) human << "no fixtures";
      for (const auto& f : live) {
        items.push_back(FixtureSummary(f));
        char buf[256];
        std::snprintf(buf, sizeof buf, "%-20s %-15s r%-4llu %-10s %s", f.name.c_str(), f.kind.c_str(),
                      static_cast<unsigned long long>(f.stamp.revision), f.stamp.author.c_str(),
                      f.parent.ToString().c_str());
        human << (human.tellp() > 0 ? "\n" : "") << buf;
      }
      printer_.Result(command, true, human.str(), JsonObject().Add("count", static_cast<std::uint64_t>(live.size())).Add("fixtures", items), "");
      return true;
    }
    if (sub == "show") {
      ExpectPositional(cmd, 3, 3, UsageOf("fixture show"));
      auto f = session_.Get(arg(2));
      if (!f) throw std::invalid_argument("no fixture named '" + arg(2) + "'");
      JsonObject o = FixtureSummary(*f);
      std::ostringstream human;
      human << f->name << " (" << f->kind << ") r" << f->stamp.revision << " by " << f->stamp.author
            << "\n  parent " << f->parent.ToString() << "  pose " << f->pose.ToShortString();
      JsonObject params;
      for (const auto& [name, value] : f->params) {
        params.Add(name, core::FormatParam(value));
        human << "\n  " << name << " = " << core::FormatParam(value);
      }
      o.Add("params", params);
      std::vector<JsonObject> constraints;
      core::FixtureMap all;
      session_.Read([&all](const core::FixtureStore& s) { all = s.all(); });
      try {
        core::Pose world = core::ResolveInWorld(f->name, all, {});
        o.Add("world_pose", world.ToShortString());
        human << "\n  world pose " << world.ToShortString();
        core::ConstraintContext context;
        context.fixture_in_world = world;
        context.fixtures = &all;
        context.fixture_in_world_of = [&all](const std::string& n) { return core::ResolveInWorld(n, all, {}); };
        for (const auto& c : core::KindRegistry::Builtin().Get(f->kind).Constraints(*f, context)) {
          JsonObject jc;
          jc.Add("name", c.name).Add("subject", c.subject).Add("along", c.usable_along)
              .Add("closes_chain", c.closes_chain).Add("origin", c.tsr.origin.ToShortString());
          constraints.push_back(jc);
          human << "\n  constraint " << f->name << "." << c.name << " (" << c.subject
                << (c.usable_along ? ", along" : "") << (c.closes_chain ? ", closed chain" : "")
                << "): " << c.description;
        }
      } catch (const std::exception& e) {
        o.Add("unresolved", e.what());
        human << "\n  not resolvable now: " << e.what();
      }
      o.Add("constraints", constraints);
      printer_.Result(command, true, human.str(), JsonObject().Add("fixture", o), "");
      return true;
    }
    if (sub == "edit") {
      ExpectPositional(cmd, 3, 3, UsageOf("fixture edit"));
      if (!session_.Get(arg(2))) throw std::invalid_argument("no fixture named '" + arg(2) + "'");
      session_.PublishActivity(arg(2), "editing");
      activity_fixture_ = arg(2);
      printer_.Result(command, true, "editing " + arg(2), JsonObject().Add("name", arg(2)), "");
      return true;
    }
    if (sub == "done") {
      session_.PublishActivity("", "idle");
      activity_fixture_.clear();
      printer_.Result(command, true, "", {}, "");
      return true;
    }
    if (sub == "digest") {
      const std::string digest = session_.Digest();
      char hex[17];
      std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(Fnv1a(digest)));
      std::size_t count = session_.Live().size();
      printer_.Result(command, true, std::string(hex) + " (" + std::to_string(count) + " fixtures)",
                      JsonObject().Add("digest", std::string(hex)).Add("count", static_cast<std::uint64_t>(count)), "");
      return true;
    }
    throw std::invalid_argument(sub.empty() ? "usage: fixture create|set|attach|delete|list|show|edit|done|digest ..."
                                            : "unknown command 'fixture " + sub + "' (try `help fixture`)");
  }
  if (verb == "wait") {
    double timeout = cmd.options.count("timeout") ? ParseSeconds("timeout", cmd.options["timeout"]) : 10.0;
    auto ms = std::chrono::milliseconds(static_cast<long long>(timeout * 1000));
    if (sub == "fixture") {
      ExpectPositional(cmd, 3, 3, UsageOf("wait fixture"));
      RejectOptions(cmd, {"timeout", "revision>"}, UsageOf("wait fixture"));
      std::uint64_t revision = 1;
      if (cmd.options.count("revision>")) {
        const std::string& text = cmd.options["revision>"];
        std::size_t used = 0;
        try { revision = std::stoull(text, &used); } catch (...) { used = 0; }
        if (used == 0 || used != text.size()) throw std::invalid_argument("revision must be a whole number (got '" + text + "')");
      }
      const std::string name = arg(2);
      std::uint64_t got = 0;
      bool ok = session_.WaitUntil([&](const core::FixtureStore& s) {
        const core::Fixture* f = s.FindLive(name);
        got = f ? f->stamp.revision : 0;
        return f && f->stamp.revision >= revision;
      }, ms);
      if (!ok) throw std::runtime_error("timed out after " + FormatSeconds(timeout) + " s waiting for " + name + " at revision >= " + std::to_string(revision) +
                                        (got ? " (have r" + std::to_string(got) + ")" : " (not present)"));
      printer_.Result("wait fixture", true, name + " at r" + std::to_string(got),
                      JsonObject().Add("name", name).Add("revision", got), "");
      return true;
    }
    if (sub == "fixtures") {
      ExpectPositional(cmd, 3, 3, UsageOf("wait fixtures"));
      RejectOptions(cmd, {"timeout"}, UsageOf("wait fixtures"));
      std::size_t used = 0;
      long n = -1;
      try { n = std::stol(arg(2), &used); } catch (...) { used = 0; }
      if (used == 0 || used != arg(2).size() || n < 0) throw std::invalid_argument("count must be a whole number (got '" + arg(2) + "')");
      std::size_t have = 0;
      bool ok = session_.WaitUntil([&](const core::FixtureStore& s) {
        have = s.LiveCount();
        return have >= static_cast<std::size_t>(n);
      }, ms);
      if (!ok) throw std::runtime_error("timed out after " + FormatSeconds(timeout) + " s waiting for " + arg(2) + " fixtures (have " + std::to_string(have) + ")");
      printer_.Result("wait fixtures", true, std::to_string(have) + " fixtures",
                      JsonObject().Add("count", static_cast<std::uint64_t>(have)), "");
      return true;
    }
    if (sub == "gone") {
      ExpectPositional(cmd, 3, 3, UsageOf("wait gone"));
      RejectOptions(cmd, {"timeout"}, UsageOf("wait gone"));
      const std::string name = arg(2);
      bool ok = session_.WaitUntil([&](const core::FixtureStore& s) { return s.FindLive(name) == nullptr; }, ms);
      if (!ok) throw std::runtime_error("timed out after " + FormatSeconds(timeout) + " s waiting for " + name + " to be deleted");
      printer_.Result("wait gone", true, name + " is gone", JsonObject().Add("name", name), "");
      return true;
    }
    throw std::invalid_argument("usage: wait fixture NAME [revision>=N] [timeout=S] | wait fixtures N [timeout=S] | wait gone NAME");
  }
  if (verb == "sleep") {
    ExpectPositional(cmd, 2, 2, UsageOf("sleep"));
    double s = ParseSeconds("sleep", arg(1));
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long long>(s * 1000));
    while (std::chrono::steady_clock::now() < until && !(interrupt_ && *interrupt_)) {
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
          std::chrono::milliseconds(50), until - std::chrono::steady_clock::now()));
    }
    printer_.Result("sleep", true, "", {}, "");
    return true;
  }
  if (verb == "kinds") {
    const auto& registry = core::KindRegistry::Builtin();
    if (sub.empty()) {
      std::ostringstream human;
      std::vector<std::string> names = registry.Names();
      for (const auto& n : names) human << (human.tellp() > 0 ? "\n" : "") << n << ": " << registry.Get(n).summary();
      printer_.Result("kinds", true, human.str(), JsonObject().Add("kinds", names), "");
      return true;
    }
    const core::FixtureKind& kind = registry.Get(sub);
    std::ostringstream human;
    human << kind.name() << ": " << kind.summary();
    std::vector<JsonObject> params;
    for (const auto& p : kind.params()) {
      human << "\n  " << p.name << " (" << core::ParamTypeName(p.type) << ")"
            << (p.default_value ? " = " + core::FormatParam(*p.default_value) : std::string(", required"))
            << ": " << p.doc;
      JsonObject jp;
      jp.Add("name", p.name).Add("type", core::ParamTypeName(p.type)).Add("doc", p.doc);
      if (p.default_value) jp.Add("default", core::FormatParam(*p.default_value));
      params.push_back(jp);
    }
    printer_.Result("kinds", true, human.str(), JsonObject().Add("kind", kind.name()).Add("params", params), "");
    return true;
  }
  if (verb == "activity") {
    std::ostringstream human;
    std::vector<JsonObject> items;
    for (const auto& [op, a] : session_.Activities()) {
      if (a.fixture.empty()) continue;
      human << (human.tellp() > 0 ? "\n" : "") << op << " is " << a.action << " " << a.fixture;
      items.push_back(JsonObject().Add("operator", op).Add("fixture", a.fixture).Add("action", a.action));
    }
    if (items.empty()) human << "nobody is editing";
    printer_.Result("activity", true, human.str(), JsonObject().Add("activity", items), "");
    return true;
  }
  if (verb == "help") {
    std::string topic = Join(cmd.positional, 1, cmd.positional.size());
    printer_.Result("help", true, Help(topic), JsonObject().Add("help", Help(topic)), "");
    return true;
  }
  if (verb == "quit" || verb == "exit") {
    quit_ = true;
    printer_.Result("quit", true, "", {}, "");
    return true;
  }
  (void)me;
  (void)words;
  throw std::invalid_argument("unknown command '" + (verb.empty() ? line : verb) + "' (try `help`)");
}

std::vector<std::string> Client::Complete(const std::string& before, const std::string& word) const {
  std::vector<std::string> words;
  try {
    words = SplitWords(before);
  } catch (...) {
    return {};
  }
  std::vector<std::string> candidates;
  auto fixtures = [this, &candidates] {
    for (const auto& f : session_.Live()) candidates.push_back(f.name);
  };
  if (words.empty()) {
    candidates = {"fixture", "kinds", "activity", "wait", "say", "sleep", "help", "quit"};
  } else if (words[0] == "fixture" && words.size() == 1) {
    candidates = {"create", "set", "attach", "delete", "list", "show", "edit", "done", "digest"};
  } else if (words[0] == "wait" && words.size() == 1) {
    candidates = {"fixture", "fixtures", "gone", "said", "plan", "executed", "idle", "motion"};
  } else if ((words[0] == "fixture" && words.size() == 2 && words[1] == "create") ||
             (words[0] == "kinds" && words.size() == 1)) {
    candidates = core::KindRegistry::Builtin().Names();
  } else if (words[0] == "help" && words.size() == 1) {
    candidates = {"fixture", "kinds", "activity", "wait", "say", "sleep", "help", "quit"};
  } else if ((words[0] == "fixture" && words.size() == 2) || (words[0] == "wait" && words.size() == 2 && words[1] != "fixtures")) {
    fixtures();
  } else if (words[0] == "fixture" && words.size() >= 3) {
    // Parameter names of the fixture's kind, parent frames.
    std::string kind = words[1] == "create" ? words[2] : "";
    if (kind.empty()) {
      if (auto f = session_.Get(words[2])) kind = f->kind;
    }
    if (const core::FixtureKind* k = core::KindRegistry::Builtin().Find(kind)) {
      for (const auto& p : k->params()) candidates.push_back(p.name + "=");
    }
    candidates.push_back("pose=");
    candidates.push_back("parent=");
    if (word.rfind("parent=", 0) == 0) {
      candidates = {"parent=world"};
      for (const auto& f : session_.Live()) candidates.push_back("parent=fixture:" + f.name);
    }
  }
  std::vector<std::string> out;
  for (const auto& c : candidates) {
    if (c.compare(0, word.size(), word) == 0) out.push_back(c);
  }
  return out;
}

}  // namespace jig::client
