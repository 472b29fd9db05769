#include <fmt/format.h>
#include <jig/core/fixture_kind.h>
#include <jig/core/text.h>
#include <jig/execution/segment_validation.h>
#include <jig/robot/kinematics.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jig::execution {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

std::string Cm(double metres) { return fmt::format("{:.1f} cm", metres * 100); }

std::string Deg(double radians) { return fmt::format("{:.1f}\u00b0", radians * kRadToDeg); }

// Damped least squares of the arm's joints in `q` towards the tip pose `target`, within
// the joint limits. Returns the pose error left.
double SolveTip(const robot::KinematicChain& chain, const Eigen::Isometry3d& target,
                const Eigen::Isometry3d& base_frame, const std::vector<int>& arm,
                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int iterations,
                double tolerance, Eigen::VectorXd& q) {
  double residual = 0;
  for (int iter = 0; iter <= iterations; ++iter) {
    robot::Matrix6Xd j(6, arm.size());
    const robot::Vector6d e = robot::PoseError(target, chain.Evaluate(q, base_frame, j));
    residual = e.norm();
    if (residual < tolerance || iter == iterations) break;
    const Eigen::VectorXd dq = robot::DampedLeastSquaresStep(j, e, 1e-6);
    for (std::size_t i = 0; i < arm.size(); ++i) {
      const int v = arm[i];
      q[v] = std::clamp(q[v] + dq[i], lower[v], upper[v]);
    }
  }
  return residual;
}

struct Move {
  const plan::FixtureTag* tag;
  core::Pose now;
  core::Pose delta;  // world: now * old^-1
};

}  // namespace

SegmentValidator::SegmentValidator(const robot::RobotModel& model, ValidationOptions options)
    : model_(model), options_(std::move(options)) {
  tip_ = model.RequireLink(options_.tip_link);
  arm_ = model.ChainVariables(tip_);
}

ValidationResult SegmentValidator::Validate(const plan::Segment& segment,
                                            const core::FixtureMap& fixtures,
                                            const Eigen::VectorXd& current, const core::Pose& base,
                                            const core::LinkPoseProvider& links) const {
  ValidationResult r;
  const std::string seg_name = "segment " + std::to_string(segment.step + 1);
  if (segment.waypoints.empty()) {
    r.reason = seg_name + " has no waypoints";
    return r;
  }
  if (current.size() != model_.num_variables() ||
      segment.waypoints.front().size() != model_.num_variables()) {
    r.reason = seg_name + ": configuration sizes do not match the robot (" +
               std::to_string(model_.num_variables()) + " variables)";
    return r;
  }
  std::vector<Move> moves;     // the tags that moved
  std::vector<Move> resolved;  // every tag with a world pose
  for (const plan::FixtureTag& tag : segment.tags) {
    auto it = fixtures.find(tag.name);
    if (it == fixtures.end() || it->second.deleted) {
      r.reason = "fixture '" + tag.name + "' was deleted after the plan (revision " +
                 std::to_string(tag.revision) + ")";
      return r;
    }
    const core::Fixture& f = it->second;
    if (f.stamp.generation != tag.generation) {
      r.reason =
          "fixture '" + tag.name + "' was deleted and created again after the plan (generation " +
          std::to_string(tag.generation) + ", now " + std::to_string(f.stamp.generation) + ")";
      return r;
    }
    // One walk of the parent chain per tag: it says whether the fixture rides on
    // the robot and, if not, where it is now.
    const core::ParentChain chain = core::WalkParents(tag.name, fixtures);
    if (chain.end == core::ParentChain::End::kLink) continue;
    core::Pose now;
    try {
      now = core::ResolveInWorld(chain, links);
    } catch (const std::invalid_argument& e) {
      r.reason = "fixture '" + tag.name + "' cannot be resolved: " + e.what();
      return r;
    }
    const double dp = (now.position - tag.world_pose.position).norm();
    const double da = AngleBetween(now.orientation, tag.world_pose.orientation);
    const bool changed = dp > 1e-9 || da > 1e-9;
    resolved.push_back(Move{&tag, now, now * tag.world_pose.Inverse()});
    if (!changed) continue;
    if (dp > options_.position_tolerance || da > options_.angle_tolerance) {
      const std::string since =
          f.stamp.revision == tag.revision
              ? "at revision " + std::to_string(tag.revision) + " (a parent moved)"
              : "since revision " + std::to_string(tag.revision) + " (now revision " +
                    std::to_string(f.stamp.revision) + ")";
      r.reason =
          "fixture '" + tag.name + "' moved " + Cm(dp) + " / " + Deg(da) + " " + since +
          fmt::format(": beyond the {:g} cm / {:g}\u00b0 tolerance",
                      options_.position_tolerance * 100, options_.angle_tolerance * kRadToDeg);
      return r;
    }
    moves.push_back(Move{&tag, now, now * tag.world_pose.Inverse()});
  }
  // Every fixture of the segment must have moved the same way (or all stayed).
  for (std::size_t i = 0; i < resolved.size() && !moves.empty(); ++i) {
    if (resolved[i].tag == moves[0].tag) continue;
    const core::Pose predicted = moves[0].delta * resolved[i].tag->world_pose;
    const double dp = (predicted.position - resolved[i].now.position).norm();
    const double da = AngleBetween(predicted.orientation, resolved[i].now.orientation);
    if (dp > options_.position_tolerance * 0.25 || da > options_.angle_tolerance * 0.25) {
      r.reason = "fixtures '" + moves[0].tag->name + "' and '" + resolved[i].tag->name +
                 "' moved differently (" + Cm(dp) + " / " + Deg(da) + " apart): cannot adjust";
      return r;
    }
  }

  r.segment = segment;
  if (!moves.empty()) {
    const core::Pose& delta = moves[0].delta;
    const bool along = segment.constraint.find("along=") != std::string::npos;
    const std::size_t n = segment.waypoints.size();
    const double t0 = segment.times.empty() ? 0 : segment.times.front();
    const double span = segment.times.empty() ? 0 : segment.times.back() - t0;
    Eigen::VectorXd correction = Eigen::VectorXd::Zero(current.size());
    const Eigen::VectorXd lower = model_.LowerLimits(), upper = model_.UpperLimits();
    const robot::KinematicChain chain(model_, tip_, arm_);
    const Eigen::Isometry3d base_frame = base.ToIsometry();
    for (std::size_t w = 0; w < n; ++w) {
      double s = 1;
      if (!along) {
        s = span > 0 ? (segment.times[w] - t0) / span : (w + 1 == n ? 1.0 : 0.0);
        if (s <= 0) continue;
      }
      core::Pose d = delta;
      if (s < 1) {
        d.position = s * delta.position;
        d.orientation = Eigen::Quaterniond::Identity().slerp(s, delta.orientation);
      }
      const Eigen::VectorXd& old_q = segment.waypoints[w];
      const Eigen::Isometry3d target = d.ToIsometry() * chain.TipPose(old_q, base_frame);
      // Damped least squares from the old waypoint plus the last correction.
      Eigen::VectorXd q = old_q + correction;
      const double residual = SolveTip(chain, target, base_frame, arm_, lower, upper,
                                       options_.ik_iterations, options_.ik_tolerance, q);
      r.max_ik_residual = std::max(r.max_ik_residual, residual);
      if (residual > 10 * options_.ik_tolerance) {
        r.reason = fmt::format(
            "cannot adjust {} for fixture '{}': waypoint {} is unreachable (residual {:.4f})",
            seg_name, moves[0].tag->name, w, residual);
        r.segment = {};
        return r;
      }
      correction = q - old_q;
      r.segment.waypoints[w] = q;
    }
    for (const Move& m : moves) r.moved.push_back(m.tag->name);
  }

  // The robot must be where the segment starts.
  double distance = 0;
  for (int v : arm_) {
    const double d = current[v] - r.segment.waypoints.front()[v];
    distance += d * d;
  }
  distance = std::sqrt(distance);
  if (distance > options_.start_tolerance && distance <= options_.join_tolerance &&
      r.segment.controller == "joint" && !r.segment.times.empty()) {
    // A compliant segment before this one (a valve turn under the force
    // controller) ends where the object let the arm go, not where it was
    // planned to end: join from there with a straight joint move, timed at half
    // the velocity limits, then run the segment as planned.
    const Eigen::VectorXd vmax = model_.VelocityLimits();
    double duration = 0.1;
    for (int v : arm_) {
      const double d = std::abs(current[v] - r.segment.waypoints.front()[v]);
      if (vmax[v] > 0) duration = std::max(duration, 0.1 + d / (0.5 * vmax[v]));
    }
    Eigen::VectorXd join = r.segment.waypoints.front();
    for (int v : arm_) join[v] = current[v];
    r.segment.waypoints.insert(r.segment.waypoints.begin(), join);
    for (double& t : r.segment.times) t += duration;
    r.segment.times.insert(r.segment.times.begin(), 0.0);
    r.joined = "joined from " + core::FormatFixed(distance, 2) + " rad off its start";
    r.status = ValidationResult::Status::kAdjusted;
    return r;
  }
  const bool compliant =
      distance > options_.start_tolerance && r.segment.controller == "workspace_force";
  const robot::KinematicChain chain(model_, tip_, arm_);
  const Eigen::Isometry3d base_frame = base.ToIsometry();
  double dp = 0, da = 0;
  if (compliant) {
    const Eigen::Isometry3d here = chain.TipPose(current, base_frame);
    const Eigen::Isometry3d start = chain.TipPose(r.segment.waypoints.front(), base_frame);
    dp = (here.translation() - start.translation()).norm();
    da = AngleBetween(Eigen::Quaterniond(here.linear()), Eigen::Quaterniond(start.linear()));
  }
  if (compliant && dp <= options_.compliant_position_tolerance &&
      da <= options_.compliant_angle_tolerance) {
    // A compliant segment after a compliant one (a door swung after its handle's
    // turn) starts where the object let the arm go, the handle sprung back a few
    // degrees. The force controller follows the tcp: every waypoint's planned tcp
    // pose is solved again from the robot's joints, and the segment runs from there.
    const Eigen::VectorXd lower = model_.LowerLimits(), upper = model_.UpperLimits();
    Eigen::VectorXd q = r.segment.waypoints.front();
    for (int v : arm_) q[v] = current[v];
    r.segment.waypoints.front() = q;
    for (std::size_t w = 1; w < r.segment.waypoints.size(); ++w) {
      const Eigen::Isometry3d target = chain.TipPose(r.segment.waypoints[w], base_frame);
      // From the waypoint before, solved: the path stays on the robot's branch.
      const Eigen::VectorXd planned = r.segment.waypoints[w];
      for (int v = 0; v < q.size(); ++v) {
        if (std::find(arm_.begin(), arm_.end(), v) == arm_.end()) q[v] = planned[v];
      }
      const double residual = SolveTip(chain, target, base_frame, arm_, lower, upper,
                                       options_.ik_iterations, options_.ik_tolerance, q);
      r.max_ik_residual = std::max(r.max_ik_residual, residual);
      if (residual > 10 * options_.ik_tolerance) {
        r.reason = fmt::format(
            "cannot start {} from the robot's joints: waypoint {} is unreachable from them "
            "(residual {:.4f})",
            seg_name, w, residual);
        r.segment = {};
        r.moved.clear();
        return r;
      }
      r.segment.waypoints[w] = q;
    }
    r.joined = "solved again from the robot's joints, " + core::FormatFixed(distance, 2) +
               " rad off its start (its tcp " + Cm(dp) + " / " + Deg(da) + ")";
    r.status = ValidationResult::Status::kAdjusted;
    return r;
  }
  if (distance > options_.start_tolerance) {
    r.reason =
        "the robot is " + core::FormatFixed(distance, 2) + " rad from the start of " + seg_name;
    r.segment = {};
    r.moved.clear();
    return r;
  }
  for (int v : arm_) r.segment.waypoints.front()[v] = current[v];
  r.status = moves.empty() ? ValidationResult::Status::kOk : ValidationResult::Status::kAdjusted;
  return r;
}

void StampTagPoses(plan::Segment& segment, const core::FixtureMap& fixtures,
                   const core::LinkPoseProvider& links) {
  for (plan::FixtureTag& tag : segment.tags) {
    try {
      tag.world_pose = core::ResolveInWorld(tag.name, fixtures, links);
    } catch (const std::invalid_argument&) {
    }
  }
}

std::string CheckSegmentCollisions(collision::CollisionChecker& checker,
                                   const robot::RobotModel& model, const plan::Segment& segment,
                                   const core::FixtureMap& fixtures, const core::Pose& base,
                                   const core::LinkPoseProvider& links, double max_sweep) {
  const core::KindRegistry& kinds = core::KindRegistry::Builtin();
  std::vector<collision::OrientedBox> exclusions;
  for (const plan::FixtureTag& tag : segment.tags) {
    auto it = fixtures.find(tag.name);
    if (it == fixtures.end() || it->second.deleted) continue;
    const core::Fixture& f = it->second;
    const core::FixtureKind& kind = kinds.Get(f.kind);
    std::optional<core::Pose> now;
    try {
      now = core::ResolveInWorld(tag.name, fixtures, links);
    } catch (const std::invalid_argument&) {
    }
    std::vector<core::Pose> where{tag.world_pose};
    if (now && !now->IsApprox(tag.world_pose, 1e-9)) where.push_back(*now);
    if (kind.graspable()) {
      const Eigen::Vector3d size = kind.Extent(f) + Eigen::Vector3d::Constant(0.08);
      for (const core::Pose& p : where) exclusions.push_back({p, size});
    }
    if (kind.turns_subject()) {
      // The other tags are what it turns (a valve handle): the volume they sweep.
      double reach = 0;
      for (const plan::FixtureTag& other : segment.tags) {
        if (other.name == tag.name) continue;
        reach = std::max(reach, (other.world_pose.position - tag.world_pose.position).norm());
      }
      const Eigen::Vector3d size = Eigen::Vector3d::Constant(2 * reach + 0.15);
      for (const core::Pose& p : where) exclusions.push_back({p, size});
    }
  }
  checker.SetWorldExclusions(std::move(exclusions));
  checker.ClearAttached();
  for (const auto& [name, f] : fixtures) {
    if (f.deleted || !kinds.Get(f.kind).solid()) continue;
    const core::ParentChain chain = core::WalkParents(name, fixtures);
    if (chain.end != core::ParentChain::End::kLink) continue;
    const int link = model.LinkIndex(chain.end_name);
    if (link < 0) continue;  // refused by the planner already
    checker.AttachBox(name, link, chain.InEndFrame(), kinds.Get(f.kind).Extent(f));
  }
  const std::string seg_name = "segment " + std::to_string(segment.step + 1);
  for (std::size_t i = 1; i < segment.waypoints.size(); ++i) {
    collision::Contact contact;
    double fraction = 0;
    if (checker.MotionInCollision(segment.waypoints[i - 1], segment.waypoints[i], base, max_sweep,
                                  &contact, &fraction)) {
      return fmt::format(
          "{} collides between waypoints {} and {} ({} with {} at {:.0f}% of the way, checked "
          "every {:.1f} cm)",
          seg_name, i - 1, i, contact.first, contact.second, 100 * fraction, 100 * max_sweep);
    }
  }
  return "";
}

}  // namespace jig::execution
