#include <fmt/format.h>
#include <jig/teleprog/cause_table.h>
#include <jig/teleprog/remote_site.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jig::teleprog {

namespace {

// Serial-number order of sequence numbers (they wrap at 65536).
bool SeqBefore(std::uint16_t a, std::uint16_t b) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(a - b)) < 0;
}

double Smooth(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

constexpr double kMaxSpeed = 0.15;  // m/s of any reference motion
constexpr double kTapHold = 0.1;    // s a tap rests on the surface before going back
// m from its start a tap's tool must be before it goes down: where a tap is, is what it
// finds out (a search's grid point within a hole's capture of a bolt).
constexpr double kTapArrive = 0.0003;

double ArriveFor(CommandType type, const ComplianceOptions& k) {
  return type == CommandType::kTap ? kTapArrive : k.arrive_m;
}

}  // namespace

BoltsSite::BoltsSite(std::vector<BoltHole> holes, BoltsSiteOptions options,
                     ComplianceOptions compliance)
    : holes_(std::move(holes)), options_(options), compliance_(compliance) {
  width_ = options_.open_width;
}

BoltHole& BoltsSite::hole(const std::string& name) {
  for (auto& h : holes_) {
    if (h.name == name) return h;
  }
  throw std::invalid_argument(fmt::format("no hole named '{}'", name));
}

void BoltsSite::Place(const Eigen::Vector3d& tool, bool carrying) {
  p_ = tool;
  v_.setZero();
  carrying_ = carrying;
  force_.setZero();
}

Eigen::Vector3d BoltsSite::ContactForce(int* engaged) const {
  const BoltsSiteOptions& o = options_;
  const double top = o.box_center.z();
  const bool over_box = std::abs(p_.x() - o.box_center.x()) <= o.box_half.x() &&
                        std::abs(p_.y() - o.box_center.y()) <= o.box_half.y();
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  *engaged = -1;
  double floor = -1e9;  // the height the tool point cannot go below here
  Eigen::Vector2d centre_pull = Eigen::Vector2d::Zero();
  bool handled = false;
  for (std::size_t i = 0; i < holes_.size() && !handled; ++i) {
    const BoltHole& h = holes_[i];
    const Eigen::Vector2d dxy = p_.head<2>() - h.position.head<2>();
    const double r = dxy.norm();
    if (carrying_ && !h.has_bolt && r < o.hole_capture) {
      floor = h.position.z() + o.thread;
      if (p_.z() - o.bolt_length < top) centre_pull = -o.lateral_stiffness * dxy;
      *engaged = static_cast<int>(i);
      handled = true;
    } else if (!carrying_ && h.has_bolt && r < o.socket_capture) {
      floor = h.position.z() + h.bolt_out;
      if (p_.z() < floor + o.head_height) centre_pull = -o.lateral_stiffness * dxy;
      *engaged = static_cast<int>(i);
      handled = true;
    } else if (!carrying_ && h.has_bolt && r < o.head_radius + 0.015) {
      floor = h.position.z() + h.bolt_out + o.head_height;  // the socket's rim on the head
      handled = true;
    }
  }
  if (!handled && over_box) floor = top + (carrying_ ? o.bolt_length : 0.0);
  if (p_.z() < floor) {
    f.z() = o.env_stiffness * (floor - p_.z()) - 60.0 * std::min(0.0, v_.z());
    f.head<2>() = centre_pull;
  } else {
    *engaged = -1;
  }
  return f;
}

void BoltsSite::Step(const Eigen::Vector3d& p_ref, const Eigen::Vector3d& v_ref) {
  const double dt = compliance_.dt;
  int engaged = -1;
  force_ = ContactForce(&engaged);
  engaged_ = engaged;
  const Eigen::Vector3d a =
      (compliance_.stiffness * (p_ref - p_) + compliance_.damping * (v_ref - v_) + force_) /
      compliance_.mass;
  v_ += a * dt;
  p_ += v_ * dt;
  // The fingers: open, or closed onto a carried bolt's head (else fully).
  const double goal =
      gripper_closed_ ? (carrying_ ? options_.head_width : 0.0) : options_.open_width;
  const double step = options_.finger_speed * dt;
  settled_ = std::abs(width_ - goal) <= step;
  width_ = settled_ ? goal : width_ + (goal > width_ ? step : -step);
  t_ += dt;
}

void BoltsSite::StartWrench() {
  screwing_in_ = carrying_;
  slipping_ = false;
  if (engaged_ >= 0 && holes_[static_cast<std::size_t>(engaged_)].stuck) {
    // The seized bolt does not turn this time; the blow frees it for the next run.
    slipping_ = true;
    holes_[static_cast<std::size_t>(engaged_)].stuck = false;
  }
}

void BoltsSite::RunWrench(double dt) {
  if (engaged_ < 0) return;
  BoltHole& h = holes_[static_cast<std::size_t>(engaged_)];
  const double rate = options_.thread / options_.unscrew_s;
  if (screwing_in_) {
    if (carrying_) {
      // The threads take the carried bolt over: from now on it is the hole's.
      carrying_ = false;
      h.has_bolt = true;
      h.bolt_out = options_.thread;
    }
    h.bolt_out = std::max(0.0, h.bolt_out - rate * dt);
    return;
  }
  if (!h.has_bolt || slipping_) return;
  h.bolt_out += rate * dt;
  if (h.bolt_out >= options_.thread) {
    h.has_bolt = false;
    h.bolt_out = 0;
    carrying_ = true;
  }
}

RemoteExecutor::RemoteExecutor(BoltsSite* site) : site_(site) { ref_ = site_->tool(); }

void RemoteExecutor::SetFeature(const std::string& name, const Eigen::Isometry3d& frame) {
  labels_.SetFixture(name, frame);
}

Ack RemoteExecutor::Submit(const Command& c) {
  Ack ack;
  ack.id = c.id;
  ack.actual = site_->tool();
  ack.remote_time_s = site_->time_s();
  if (seen_.count(c.id)) {
    ack.status = Ack::Status::kReceived;
    // A command that ended is answered with its end as it was (the position, the
    // contact, the failure report): the first answer may have been lost.
    for (const auto& done : done_) {
      if (done.id == c.id) return done;
    }
    return ack;
  }
  seen_.insert(c.id);
  if (resumed_once_ && SeqBefore(c.seq, accept_from_)) {
    ack.status = Ack::Status::kWithdrawn;
    done_.push_back(ack);
    return ack;
  }
  auto at = std::find_if(queue_.begin(), queue_.end(),
                         [&](const Command& q) { return SeqBefore(c.seq, q.seq); });
  queue_.insert(at, c);
  ack.status = Ack::Status::kReceived;
  return ack;
}

void RemoteExecutor::Resume(std::uint16_t seq) {
  accept_from_ = seq;
  expected_seq_ = seq;
  resumed_once_ = true;
  paused_ = false;
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (SeqBefore(it->seq, seq)) {
      Ack ack;
      ack.id = it->id;
      ack.status = Ack::Status::kWithdrawn;
      ack.actual = site_->tool();
      ack.remote_time_s = site_->time_s();
      done_.push_back(ack);
      acks_.push_back(ack);
      it = queue_.erase(it);
    } else {
      ++it;
    }
  }
}

std::vector<Ack> RemoteExecutor::TakeAcks() {
  std::vector<Ack> out;
  out.swap(acks_);
  return out;
}

ActualSample RemoteExecutor::Sample() const {
  ActualSample s;
  s.command = running_ ? current_.id : 0;
  s.time_s = site_->time_s();
  s.position = site_->tool();
  s.force = site_->force();
  s.paused = paused_;
  return s;
}

BehaviourState RemoteExecutor::StateFor(const Command& c) const {
  const bool carrying = site_->carrying();
  switch (c.type) {
    case CommandType::kMoveTo:
    case CommandType::kMoveBy:
    case CommandType::kOpenGripper:
    case CommandType::kToolOff:
      return carrying ? BehaviourState::kCarrying : BehaviourState::kFreeMotion;
    case CommandType::kGuardedMove:
      return carrying ? BehaviourState::kInserting : BehaviourState::kApproach;
    case CommandType::kSlide:
      return BehaviourState::kSliding;
    case CommandType::kCloseGripper:
      return BehaviourState::kGrasping;
    case CommandType::kToolOn:
      return carrying ? BehaviourState::kScrewing : BehaviourState::kUnscrewing;
    case CommandType::kTap:
      return BehaviourState::kTapping;
  }
  return BehaviourState::kFreeMotion;
}

void RemoteExecutor::StartNext() {
  current_ = queue_.front();
  queue_.pop_front();
  expected_seq_ = static_cast<std::uint16_t>(current_.seq + 1);
  ++started_count_;
  running_ = true;
  before_ = site_->tool();
  start_ = before_;
  t_ = 0;
  phase_ = 0;
  phase_t_ = 0;
  contacted_ = false;
  left_contact_ = !site_->contact();
  state_ = StateFor(current_);
  if (!labels_.Has(current_.frame)) {
    Detection d;
    d.kind = ErrorKind::kUnknownLabel;
    Finish(false, d);
    return;
  }
  frame_ = labels_.Frame(current_.frame);
  const Eigen::Vector3d down = frame_.linear() * -Eigen::Vector3d::UnitZ();
  switch (current_.type) {
    case CommandType::kMoveTo:
    case CommandType::kSlide:
      goal_ = frame_ * current_.target;
      break;
    case CommandType::kMoveBy:
      goal_ = before_ + frame_.linear() * current_.target;
      break;
    case CommandType::kGuardedMove:
    case CommandType::kTap:
      goal_ = frame_ * current_.target;
      dir_ = (frame_.linear() * current_.direction).normalized();
      // Already at the start of the guarded part: go straight to it.
      if ((goal_ - before_).norm() < ArriveFor(current_.type, site_->compliance())) {
        phase_ = 1;
        start_ = before_;
      }
      break;
    case CommandType::kToolOn:
      site_->StartWrench();
      dir_ = down;
      break;
    case CommandType::kCloseGripper:
      site_->SetGripper(true);
      break;
    case CommandType::kOpenGripper:
      site_->SetGripper(false);
      break;
    case CommandType::kToolOff:
      break;
  }
  move_s_ = std::max(current_.expect.duration_s, (goal_ - before_).norm() / kMaxSpeed);
}

void RemoteExecutor::Finish(bool ok, const Detection& detection) {
  running_ = false;
  Ack ack;
  ack.id = current_.id;
  ack.status = ok ? Ack::Status::kExecuted : Ack::Status::kFailed;
  ack.actual = site_->tool();
  ack.remote_time_s = site_->time_s();
  if (contacted_) {
    ack.has_contact = true;
    ack.contact = contact_;
  }
  if (!ok) {
    ack.detection = detection;
    ack.state = state_;
    ack.cause = GuessCause(detection.kind, state_);
    ack.before = before_;
    ack.after = site_->tool();
    paused_ = true;
    // Stop at once: hold where the tool is now.
    ref_ = site_->tool();
  } else if (contacted_) {
    labels_.SetContact(current_.id, contact_);
  }
  done_.push_back(ack);
  acks_.push_back(ack);
}

void RemoteExecutor::Step() {
  const ComplianceOptions& k = site_->compliance();
  // In sequence order with no gap: over a lossy link a later command can arrive before an
  // earlier one's resend, and must wait for it.
  if (!running_ && !paused_ && !queue_.empty() && queue_.front().seq == expected_seq_) StartNext();
  if (!running_) {
    site_->Step(ref_, Eigen::Vector3d::Zero());
    return;
  }
  t_ += k.dt;
  phase_t_ += k.dt;
  Eigen::Vector3d v_ref = Eigen::Vector3d::Zero();
  bool done = false;
  double travelled = 0;
  double main_elapsed = t_;
  const CommandType type = current_.type;
  if (type == CommandType::kMoveTo || type == CommandType::kMoveBy || type == CommandType::kSlide) {
    const double s = Smooth(t_ / move_s_);
    ref_ = before_ + s * (goal_ - before_);
    if (type == CommandType::kSlide) {
      ref_ += frame_.linear() * -Eigen::Vector3d::UnitZ() * k.preload_m;
    }
    done = t_ >= move_s_ && ((site_->tool() - goal_).norm() < k.arrive_m ||
                             t_ >= move_s_ + k.settle_s || type == CommandType::kSlide);
  } else if (type == CommandType::kGuardedMove || type == CommandType::kTap) {
    if (phase_ == 0) {
      // Free motion to where the guarded part starts (part of the same command).
      const double s = Smooth(phase_t_ / move_s_);
      ref_ = before_ + s * (goal_ - before_);
      const bool arrived = (site_->tool() - goal_).norm() < ArriveFor(type, k);
      if (phase_t_ >= move_s_ && (arrived || phase_t_ >= move_s_ + k.settle_s)) {
        phase_ = 1;
        phase_t_ = 0;
        start_ = site_->tool();
      }
      main_elapsed = 0;
    } else if (phase_ == 1) {
      // As fast as the station's hand went, up to the guarded speed.
      const double speed =
          std::clamp(current_.contact.max / current_.expect.duration_s, 0.01, k.speed);
      const double reach = std::min(speed * phase_t_, current_.contact.max + 0.01);
      ref_ = start_ + dir_ * reach;
      v_ref = reach < current_.contact.max + 0.01 ? Eigen::Vector3d(dir_ * speed)
                                                  : Eigen::Vector3d::Zero();
      travelled = (site_->tool() - start_).dot(dir_);
      if (site_->contact()) {
        contacted_ = true;
        contact_ = site_->tool();
        ref_ = contact_ + dir_ * k.preload_m;
        phase_ = 2;
        phase_t_ = 0;
      }
      main_elapsed = phase_t_;
    } else if (phase_ == 2) {
      main_elapsed = 0;
      travelled = (contact_ - start_).dot(dir_);
      if (phase_t_ >= kTapHold) {
        if (type == CommandType::kGuardedMove) {
          done = true;
        } else {
          phase_ = 3;
          phase_t_ = 0;
          back_from_ = site_->tool();
        }
      }
    } else {
      main_elapsed = 0;
      const double back_s = std::max(0.2, (start_ - back_from_).norm() / k.speed);
      ref_ = back_from_ + Smooth(phase_t_ / back_s) * (start_ - back_from_);
      travelled = (contact_ - start_).dot(dir_);
      done = phase_t_ >= back_s;
    }
  } else if (type == CommandType::kToolOn) {
    site_->RunWrench(k.dt);
    ref_ = site_->tool() + dir_ * k.preload_m;
    done = t_ >= current_.expect.duration_s;
  } else if (type == CommandType::kCloseGripper || type == CommandType::kOpenGripper) {
    done = site_->gripper_settled() && t_ > 0.01;
  } else {
    done = true;
  }
  site_->Step(ref_, v_ref);
  if (site_->contact() == false) left_contact_ = true;
  Sensed s;
  s.force = frame_.linear().transpose() * site_->force();
  s.contact = site_->contact();
  s.travelled = travelled;
  s.gripper_width = site_->gripper_width();
  s.gripper_settled = site_->gripper_settled() && t_ > 0.01;
  s.elapsed_s = main_elapsed;
  Command checked = current_;
  checked.direction = frame_.linear().transpose() * dir_;
  // A free move that starts in contact (lifting off) is free once it has left it;
  // a tap's way back is free too.
  if (current_.expect.contact == Expectations::Contact::kNone && !left_contact_) {
    s.contact = false;
  }
  if (type == CommandType::kTap && phase_ == 3) {
    checked.expect.contact = Expectations::Contact::kAny;
  }
  if ((type == CommandType::kGuardedMove || type == CommandType::kTap) && phase_ == 0) {
    checked.expect.contact = Expectations::Contact::kAny;
    s.elapsed_s = 0;
  }
  const Detection d = CheckSensed(checked, s);
  if (d.detected()) {
    Finish(false, d);
    return;
  }
  if (done) Finish(true, {});
}

}  // namespace jig::teleprog
