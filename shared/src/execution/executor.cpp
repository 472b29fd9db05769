#include <fmt/format.h>
#include <jig/execution/executor.h>
#include <jig/robot/kinematics.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace jig::execution {
namespace {

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

using robot::RotationError;

// A one-waypoint segment: hold q.
plan::Segment HoldSegment(const Eigen::VectorXd& q) {
  plan::Segment s;
  s.controller = "joint";
  s.times = {0.0};
  s.waypoints = {q};
  return s;
}

std::string PlanOf(const std::string& id) { return id.substr(0, id.rfind('/')); }

std::string Newtons(const Wrench& w) {
  return fmt::format("peak {:.1f} N / {:.2f} N m", w.force.norm(), w.torque.norm());
}

}  // namespace

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kTrj:
      return "Trj";
    case Mode::kTel:
      return "Tel";
    case Mode::kDrv:
      return "Drv";
  }
  return "?";
}

const char* EventKindName(ExecutorEvent::Kind kind) {
  using K = ExecutorEvent::Kind;
  switch (kind) {
    case K::kModeChanged:
      return "mode_changed";
    case K::kQueued:
      return "queued";
    case K::kDuplicate:
      return "duplicate";
    case K::kSegmentStarted:
      return "segment_started";
    case K::kSegmentAdjusted:
      return "segment_adjusted";
    case K::kSegmentEnded:
      return "segment_ended";
    case K::kSegmentRefused:
      return "segment_refused";
    case K::kStopped:
      return "stopped";
    case K::kPaused:
      return "paused";
    case K::kResumed:
      return "resumed";
    case K::kAborted:
      return "aborted";
    case K::kCleared:
      return "cleared";
    case K::kEStop:
      return "estop";
    case K::kEStopReleased:
      return "estop_released";
    case K::kGripper:
      return "gripper";
    case K::kPreview:
      return "preview";
    case K::kMotionStarted:
      return "motion_started";
    case K::kMotionEnded:
      return "motion_ended";
    case K::kCommand:
      return "command";
  }
  return "?";
}

Executor::Executor(const robot::RobotModel& model, std::unique_ptr<RobotInterface> robot,
                   ExecutorOptions options)
    : model_(model), robot_(std::move(robot)), options_(std::move(options)), validator_(model, [&] {
        ValidationOptions v = options_.validation;
        v.tip_link = options_.tip_link;
        return v;
      }()) {
  if (!robot_) throw std::invalid_argument("Executor needs a robot");
  tip_ = model.RequireLink(options_.tip_link);
  arm_ = model.ChainVariables(tip_);
  checker_ = std::make_unique<collision::CollisionChecker>(model_);
  state_ = robot_->ReadState();
  pd_ = std::make_unique<JointTrackingController>(model_, arm_, HoldSegment(state_.q),
                                                  options_.joint_gains);
  HoldHere();
}

void Executor::SetWorld(std::shared_ptr<const octomap::OcTree> world) {
  has_world_ = world != nullptr;
  world_ = world;
  checker_->SetWorld(std::move(world));
}

void Executor::Record(ExecutorEvent::Kind kind, const std::string& id, const std::string& text,
                      const Wrench& wrench) {
  ExecutorEvent e;
  e.kind = kind;
  e.segment_id = id;
  e.text = text;
  e.wrench = wrench;
  Record(std::move(e));
}

void Executor::Record(ExecutorEvent e) {
  e.time = state_.time;
  e.wall_ns = WallNs();
  events_.push_back(std::move(e));
  if (callback_) callback_(events_.back());
}

void Executor::NoteCommand(const std::string& command, const std::string& operator_name,
                           const std::string& plan_id, int step, double delay_ms) {
  ExecutorEvent e;
  e.kind = ExecutorEvent::Kind::kCommand;
  e.text = fmt::format("{}{} from {}, {:.2f} ms after it was sent", command,
                       plan_id.empty() ? "" : " " + plan_id, operator_name, delay_ms);
  e.command = command;
  e.operator_name = operator_name;
  e.plan_id = plan_id;
  e.step = step;
  e.delay_ms = delay_ms;
  Record(std::move(e));
}

std::vector<ExecutorEvent> Executor::TakeEvents() {
  std::vector<ExecutorEvent> out;
  out.swap(events_);
  return out;
}

Executor::State Executor::state() const {
  if (estop_) return State::kEStopped;
  if (active_ && paused_) return State::kPaused;
  if (active_) return State::kExecuting;
  return State::kIdle;
}

bool Executor::Enqueue(const std::string& plan_id, const plan::Segment& segment) {
  const std::string id = SegmentId(plan_id, segment.step);
  if (!seen_.insert(id).second) {
    Record(ExecutorEvent::Kind::kDuplicate, id,
           restored_.count(id) ? "segment ran before the executor restarted: ignored"
                               : "segment already received: ignored");
    return false;
  }
  queue_.push_back(Queued{id, segment});
  Record(ExecutorEvent::Kind::kQueued, id, segment.controller);
  return true;
}

void Executor::RestoreStarted(const std::vector<std::string>& ids, const std::string& interrupted) {
  for (const std::string& id : ids) {
    if (!restored_.insert(id).second) continue;
    seen_.insert(id);
    started_.push_back(id);
  }
  if (!interrupted.empty()) {
    Record(ExecutorEvent::Kind::kStopped, interrupted,
           "cut short: the executor restarted while it ran (the robot stopped where it was, "
           "the segment does not run again; plan from here)");
  }
}

void Executor::HoldHere() {
  holder_ = std::make_unique<JointTrackingController>(model_, arm_, HoldSegment(state_.q),
                                                      options_.joint_gains);
  hold_t_ = 0;
}

std::unique_ptr<Controller> Executor::MakeController(const plan::Segment& segment) const {
  if (segment.controller == "workspace_force") {
    return std::make_unique<WorkspaceForceController>(model_, arm_, segment, options_.tip_link,
                                                      options_.impedance_gains);
  }
  return std::make_unique<JointTrackingController>(model_, arm_, segment, options_.joint_gains);
}

void Executor::Run() {
  if (estop_) return;
  auto_run_ = true;
  step_mode_ = false;
  wrench_tripped_ = false;
  if (mode_ != Mode::kTrj) SetMode(Mode::kTrj);
}

void Executor::Step() {
  if (estop_) return;
  auto_run_ = true;
  step_mode_ = true;
  wrench_tripped_ = false;
  if (mode_ != Mode::kTrj) SetMode(Mode::kTrj);
}

void Executor::Pause() {
  if (active_ && !paused_) {
    paused_ = true;
    Record(ExecutorEvent::Kind::kPaused, active_id_, "paused");
  }
  auto_run_ = auto_run_ && active_ != nullptr;
}

void Executor::Resume() {
  if (active_ && paused_ && !estop_) {
    paused_ = false;
    Record(ExecutorEvent::Kind::kResumed, active_id_, "resumed");
  }
}

void Executor::EndActive(ExecutorEvent::Kind kind, const std::string& text, const Wrench& wrench) {
  if (!active_) return;
  Record(kind, active_id_, text, wrench);
  // Hold where the reference is now (the end, or where it stopped).
  holder_ = std::move(active_);
  hold_t_ = t_;
  active_id_.clear();
  paused_ = false;
}

void Executor::Abort(const std::string& why) {
  auto_run_ = false;
  EndActive(ExecutorEvent::Kind::kAborted, why, state_.wrist);
}

void Executor::Clear() {
  const std::size_t n = queue_.size();
  queue_.clear();
  Record(ExecutorEvent::Kind::kCleared, "", std::to_string(n) + " queued segments removed");
}

void Executor::EStop() {
  if (estop_) return;
  estop_ = true;
  robot_->SetBrakes(true);
  robot_->SendTorques(Eigen::VectorXd::Zero(model_.num_variables()));
  auto_run_ = false;
  tel_active_ = drive_active_ = false;
  robot_->SetBaseVelocity(Eigen::Vector3d::Zero());
  const std::string id = active_id_;
  active_.reset();
  active_id_.clear();
  paused_ = false;
  Record(ExecutorEvent::Kind::kEStop, id,
         id.empty() ? "emergency stop" : "emergency stop: segment " + id + " aborted",
         state_.wrist);
}

void Executor::ReleaseEStop() {
  if (!estop_) return;
  estop_ = false;
  robot_->SetBrakes(false);
  state_ = robot_->ReadState();
  HoldHere();
  Record(ExecutorEvent::Kind::kEStopReleased, "", "emergency stop released");
}

void Executor::SetMode(Mode mode) {
  if (mode == mode_) return;
  if (active_) {
    auto_run_ = false;
    EndActive(ExecutorEvent::Kind::kStopped,
              std::string("interrupted by a change to ") + ModeName(mode), state_.wrist);
  }
  Record(ExecutorEvent::Kind::kModeChanged, "",
         std::string(ModeName(mode_)) + " -> " + ModeName(mode));
  mode_ = mode;
  tel_active_ = drive_active_ = false;
  robot_->SetBaseVelocity(Eigen::Vector3d::Zero());
  if (mode == Mode::kTel) {
    // Teleoperation starts from where the robot is.
    tel_q_ = state_.q;
    tel_ref_ = model_.LinkPose(tel_q_, tip_, state_.base.ToIsometry());
    tel_goal_ = tel_ref_;
  }
  HoldHere();
}

void Executor::Teleop(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation) {
  if (estop_) return;
  if (mode_ != Mode::kTel) SetMode(Mode::kTel);
  tel_goal_.translation() += translation;
  tel_goal_ = robot::RotatedBy(rotation, tel_goal_);
  // Every command is acknowledged (the operator's `wait motion` waits for it),
  // also one that extends a motion under way.
  Record(ExecutorEvent::Kind::kMotionStarted, "", "teleop");
  tel_active_ = true;
}

void Executor::Drive(const Eigen::Vector3d& delta) {
  if (estop_) return;
  if (mode_ != Mode::kDrv) SetMode(Mode::kDrv);
  if (!drive_active_) drive_goal_ = state_.base.ToIsometry();
  drive_goal_ = drive_goal_ * Eigen::Translation3d(delta.x(), delta.y(), 0) *
                Eigen::AngleAxisd(delta.z(), Eigen::Vector3d::UnitZ());
  Record(ExecutorEvent::Kind::kMotionStarted, "", "drive");
  drive_active_ = true;
}

void Executor::SetGripper(bool closed) {
  if (estop_) return;
  robot_->SetGripper(closed);
  Record(ExecutorEvent::Kind::kGripper, active_id_, closed ? "close" : "open");
}

void Executor::StartNext() {
  Queued item = std::move(queue_.front());
  queue_.pop_front();
  const auto refuse = [&](const std::string& reason) {
    // Later segments of the same plan start where this one would have ended.
    const std::string plan = PlanOf(item.id);
    std::size_t dropped = 0;
    for (auto it = queue_.begin(); it != queue_.end();) {
      if (PlanOf(it->id) == plan) {
        it = queue_.erase(it);
        ++dropped;
      } else {
        ++it;
      }
    }
    auto_run_ = false;
    Record(ExecutorEvent::Kind::kSegmentRefused, item.id,
           dropped == 0 ? reason
                        : reason + " (" + std::to_string(dropped) + " later segments of plan '" +
                              plan + "' dropped)");
  };
  std::string limits = CheckSegmentLimits(model_, item.segment, arm_, options_.limits);
  if (!limits.empty()) return refuse(limits);
  const core::Pose base = state_.base;
  const Eigen::VectorXd q = state_.q;
  const robot::RobotModel& model = model_;
  const core::LinkPoseProvider links = [&](const std::string& link) -> std::optional<core::Pose> {
    const int index = model.LinkIndex(link);
    if (index < 0) return std::nullopt;
    return core::Pose::FromIsometry(model.LinkPose(q, index, base.ToIsometry()));
  };
  ValidationResult v = validator_.Validate(item.segment, fixtures_, state_.q, base, links);
  if (!v.ok()) return refuse(v.reason);
  // A closed-chain segment moves the grasped object: with nothing in the hand the
  // grasp missed (the object is not where its fixture says), and turning the
  // empty gripper through the arc would report a success that did not happen.
  if (item.segment.controller == "workspace_force" && !state_.holding) {
    std::string fixture;
    for (const auto& tag : item.segment.tags) {
      if (!tag.name.empty()) {
        fixture = tag.name;
        break;
      }
    }
    return refuse("the gripper holds nothing for this closed-chain segment" +
                  (fixture.empty() ? std::string() : " (fixture '" + fixture + "')") +
                  ": the grasp missed, the object is not where its fixture says");
  }
  if (!v.moved.empty()) {
    // Moved waypoints were never checked where they now go: joint and velocity
    // limits, and collisions against the world map, again.
    const std::string again = CheckSegmentLimits(model_, v.segment, arm_, options_.limits);
    if (!again.empty()) return refuse("adjusted " + again);
    if (!has_world_) {
      return refuse("segment " + std::to_string(item.segment.step + 1) +
                    " was adjusted for moved fixtures and the executor has no world map to "
                    "check it against");
    }
    const std::string hit = CheckSegmentCollisions(*checker_, model_, v.segment, fixtures_, base,
                                                   links, options_.max_sweep);
    if (!hit.empty()) return refuse("adjusted " + hit);
  }
  if (v.status == ValidationResult::Status::kAdjusted) {
    std::string names;
    for (const auto& m : v.moved) names += (names.empty() ? "'" : ", '") + m + "'";
    std::string text = names.empty() ? "" : "adjusted for " + names;
    if (!v.joined.empty()) text += (text.empty() ? "" : "; ") + v.joined;
    Record(ExecutorEvent::Kind::kSegmentAdjusted, item.id, text);
  }
  active_ = MakeController(v.segment);
  active_id_ = item.id;
  active_plan_ = PlanOf(item.id);
  t_ = 0;
  paused_ = false;
  peak_ = Wrench{};
  started_.push_back(item.id);
  Record(ExecutorEvent::Kind::kSegmentStarted, item.id, active_->name());
}

Eigen::VectorXd Executor::TeleopTorque() {
  const double dt = options_.dt;
  if (tel_active_) {
    // Move the reference towards the goal at a bounded speed, then one
    // resolved-rate step of the joint reference.
    Eigen::Vector3d dp = tel_goal_.translation() - tel_ref_.translation();
    Eigen::Vector3d dr = RotationError(tel_goal_.linear(), tel_ref_.linear());
    const double max_p = options_.teleop_speed * dt, max_r = options_.teleop_turn * dt;
    if (dp.norm() > max_p) dp *= max_p / dp.norm();
    if (dr.norm() > max_r) dr *= max_r / dr.norm();
    tel_ref_.translation() += dp;
    tel_ref_ = robot::RotatedBy(dr, tel_ref_);
    robot::Matrix6Xd j(6, arm_.size());
    const Eigen::Isometry3d x =
        robot::KinematicChain(model_, tip_, arm_).Evaluate(tel_q_, state_.base.ToIsometry(), j);
    const Eigen::VectorXd dq =
        robot::DampedLeastSquaresStep(j, robot::PoseError(tel_ref_, x), 1e-4);
    Eigen::VectorXd qd = Eigen::VectorXd::Zero(tel_q_.size());
    const Eigen::VectorXd lower = model_.LowerLimits(), upper = model_.UpperLimits();
    for (std::size_t i = 0; i < arm_.size(); ++i) {
      const int v = arm_[i];
      const double next = std::clamp(tel_q_[v] + dq[i], lower[v], upper[v]);
      qd[v] = (next - tel_q_[v]) / dt;
      tel_q_[v] = next;
    }
    const robot::Vector6d left = robot::PoseError(tel_goal_, tel_ref_);
    if (left.head<3>().norm() < 1e-9 && left.tail<3>().norm() < 1e-9) {
      tel_active_ = false;
      Record(ExecutorEvent::Kind::kMotionEnded, "", "teleop");
      holder_ = std::make_unique<JointTrackingController>(model_, arm_, HoldSegment(tel_q_),
                                                          options_.joint_gains);
      hold_t_ = 0;
    }
    return pd_->Torque(state_, tel_q_, qd);
  }
  return holder_->Compute(state_, hold_t_, true);
}

Eigen::VectorXd Executor::DriveTorque() {
  if (drive_active_) {
    const Eigen::Isometry3d goal = state_.base.ToIsometry().inverse() * drive_goal_;
    const Eigen::Vector3d to_goal = goal.translation();
    const double yaw = core::Pose::RpyOf(goal.linear()).z();
    const double gain = 4.0;  // 1/s: slows down over the last ~8 cm
    Eigen::Vector3d v(gain * to_goal.x(), gain * to_goal.y(), gain * yaw);
    const double speed = v.head<2>().norm();
    if (speed > options_.drive_speed) v.head<2>() *= options_.drive_speed / speed;
    v.z() = std::clamp(v.z(), -options_.drive_turn, options_.drive_turn);
    if (to_goal.head<2>().norm() < 5e-4 && std::abs(yaw) < 1e-3) {
      v.setZero();
      drive_active_ = false;
      Record(ExecutorEvent::Kind::kMotionEnded, "", "drive");
    }
    robot_->SetBaseVelocity(v);
  }
  return holder_->Compute(state_, hold_t_, true);
}

void Executor::Tick() {
  state_ = robot_->ReadState();
  if (estop_) {
    robot_->SendTorques(Eigen::VectorXd::Zero(model_.num_variables()));
    robot_->Step();
    return;
  }
  if (active_ && state_.wrist.force.norm() > peak_.force.norm()) peak_ = state_.wrist;
  const std::string over = CheckWrench(state_.wrist, options_.limits);
  if (!over.empty() && !wrench_tripped_) {
    wrench_tripped_ = true;
    auto_run_ = false;
    tel_active_ = drive_active_ = false;
    robot_->SetBaseVelocity(Eigen::Vector3d::Zero());
    if (active_) {
      EndActive(ExecutorEvent::Kind::kStopped, over, state_.wrist);
    } else {
      Record(ExecutorEvent::Kind::kStopped, "", over, state_.wrist);
      HoldHere();
    }
  }

  Eigen::VectorXd tau;
  switch (mode_) {
    case Mode::kTrj:
      if (!active_ && auto_run_ && !queue_.empty()) StartNext();
      if (active_) {
        tau = active_->Compute(state_, t_, paused_);
        if (!paused_) {
          t_ += options_.dt;
          if (active_->Done(state_, t_)) {
            EndActive(ExecutorEvent::Kind::kSegmentEnded, Newtons(peak_), peak_);
            if (step_mode_) auto_run_ = false;
          }
        }
      } else {
        tau = holder_->Compute(state_, hold_t_, true);
      }
      break;
    case Mode::kTel:
      tau = TeleopTorque();
      break;
    case Mode::kDrv:
      tau = DriveTorque();
      break;
  }
  robot_->SendTorques(tau);
  robot_->Step();
}

PreviewResult Executor::Preview(const plan::Segment& segment, double timeout_s) const {
  PreviewResult r;
  // The operators' model, not the simulator's truth: the robot alone, the fixtures and
  // the world map.
  std::unique_ptr<RobotInterface> copy = robot_->CloneRobotOnly();
  if (!copy) {
    r.reason = "this robot cannot be previewed (no model of it)";
    return r;
  }
  Executor sim(model_, std::move(copy), options_);
  sim.fixtures_ = fixtures_;
  sim.SetWorld(world_);
  sim.Enqueue("preview", segment);
  sim.Step();
  const double start = sim.state_.time;
  bool started = false;
  while (sim.state_.time - start < timeout_s) {
    sim.Tick();
    started = started || sim.active_ != nullptr;
    if (!sim.busy() && (started || sim.queue_.empty())) break;
  }
  r.q = sim.robot_->ReadState().q;
  r.tcp = sim.robot_->ReadState().tcp;
  r.peak = sim.peak_;
  r.duration = sim.state_.time - start;
  for (const ExecutorEvent& e : sim.events_) {
    if (e.kind == ExecutorEvent::Kind::kSegmentEnded) r.ok = true;
    if (e.kind == ExecutorEvent::Kind::kSegmentRefused || e.kind == ExecutorEvent::Kind::kStopped) {
      r.reason = e.text;
    }
  }
  if (!r.ok && r.reason.empty())
    r.reason = "did not end within " + std::to_string(timeout_s) + " s";
  return r;
}

}  // namespace jig::execution
