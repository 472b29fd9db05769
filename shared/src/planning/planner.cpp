#include <jig/core/fixture_kind.h>
#include <jig/core/frames.h>
#include <jig/planning/planner.h>
#include <jig/robot/kinematics.h>
#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/Constraint.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/base/spaces/constraint/ProjectedStateSpace.h>
#include <ompl/base/spaces/constraint/TangentBundleStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace jig::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;
using Status = plan::PlanResult::Status;
using Vec6 = Eigen::Matrix<double, 6, 1>;

std::string Fmt(double v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A failed branch of the search: the deepest failure is what the operator is told.
struct Failure {
  Status status = Status::kUnreachable;
  int step = -1;
  std::string reason;
};

// A step with every reference resolved against the fixtures, as TSRs of the tip.
struct ResolvedStep {
  core::Tsr to;
  bool has_along = false;
  core::Tsr along;
  bool closes_chain = false;
  std::vector<plan::FixtureTag> tags;
  std::string moved_fixture;  // a fixture the gripper carries along (Axis target)
  core::Pose grip;            // the gripper in that fixture's frame
  std::vector<collision::OrientedBox> exclusions;
  // The regions this step turns held fixtures' objects through, by fixture.
  std::vector<std::pair<std::string, collision::OrientedBox>> turned;
};

// What the search carries from step to step and restores when it backtracks.
struct SearchState {
  core::FixtureMap fixtures;  // with fixtures the gripper carried moved as planned
  std::map<std::string, core::Pose>
      anchors;                 // Vector fixtures: the subject's pose where first used
  std::set<std::string> held;  // GraspCylinders grasped and not yet released
  // Regions earlier steps turned a held fixture's object through (a door swung
  // about its hinge): the voxel world still has the object where it was before
  // the turn, where the hand now is, until the hand leaves it at its pregrasp.
  std::map<std::string, std::vector<collision::OrientedBox>> turned;
};

bool SameFrame(const core::Tsr& a, const core::Tsr& b) {
  return a.origin.IsApprox(b.origin, 1e-9) && a.offset.IsApprox(b.offset, 1e-9);
}

bool IsAngular(int coordinate) { return coordinate >= 3; }

// How far past a PlanarPath's surface (along its normal) a tool may be and still
// follow its segments at that depth (a cut after the approach pushed the bit in).
constexpr double kMaxPathDepth = 0.1;  // m
// How far past its depth a cutting tool may be (IK stops within a millimetre).
constexpr double kCutDepthTolerance = 1e-3;  // m
// The baselines plan a turn of more than this in pieces: a wrapped angle cannot
// tell a full turn from none.
constexpr double kMaxBaselinePiece = M_PI / 2;  // rad
// How far (rad) beyond the span of its start and goal each joint of a baseline's
// ambient space reaches.
constexpr double kBaselineMargin = 0.5;
// The same for a detour around an obstacle, which may take the elbow or the
// wrist further from the continuation's way.
constexpr double kDetourMargin = 1.6;

// w[i] within the bounds of coordinate i of `tsr`; angles the short way round
// from the middle of their interval.
bool WithinFree(const core::Tsr& tsr, int i, double w, double tolerance) {
  const double lo = tsr.bounds(i, 0), hi = tsr.bounds(i, 1);
  if (!IsAngular(i)) return w >= lo - tolerance && w <= hi + tolerance;
  if (hi - lo >= 2 * M_PI) return true;
  const double from_middle = std::remainder(w - 0.5 * (lo + hi), 2 * M_PI);
  return std::abs(from_middle) <= 0.5 * (hi - lo) + tolerance;
}

bool SameBoxes(const std::vector<collision::OrientedBox>& a,
               const std::vector<collision::OrientedBox>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].pose.IsApprox(b[i].pose, 1e-12) || !a[i].size.isApprox(b[i].size, 1e-12))
      return false;
  }
  return true;
}

// The robot link a fixture rides on through its parent chain, and its pose in
// that link; nullopt when the chain ends in the world (or is broken: refused by
// validation anyway).
std::optional<std::pair<std::string, core::Pose>> AttachedLink(const std::string& name,
                                                               const core::FixtureMap& fixtures) {
  const core::ParentChain chain = core::WalkParents(name, fixtures);
  if (chain.end != core::ParentChain::End::kLink) return std::nullopt;
  return std::make_pair(chain.end_name, chain.InEndFrame());
}

// What a live fixture's kind can do (a tombstone's kind may be unknown).
const core::FixtureKind& KindOf(const core::Fixture& f) {
  return core::KindRegistry::Builtin().Get(f.kind);
}

bool Graspable(const core::Fixture& f) { return !f.deleted && KindOf(f).graspable(); }

// OMPL constraint: the fixed coordinates of a TSR, for the baselines.
class TsrConstraint : public ob::Constraint {
 public:
  TsrConstraint(const robot::RobotModel& model, const std::vector<int>& arm, int tip,
                const core::Tsr& tsr, const Eigen::VectorXd& full, const core::Pose& base,
                std::vector<int> fixed)
      : ob::Constraint(static_cast<unsigned>(arm.size()), static_cast<unsigned>(fixed.size())),
        model_(model),
        arm_(arm),
        tip_(tip),
        tsr_(tsr),
        full_(full),
        base_(base),
        fixed_(std::move(fixed)) {}

  void function(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::VectorXd> out) const override {
    Eigen::VectorXd q = full_;
    for (std::size_t i = 0; i < arm_.size(); ++i) q[arm_[i]] = x[static_cast<Eigen::Index>(i)];
    const Vec6 w =
        tsr_.Coordinates(core::Pose::FromIsometry(model_.LinkPose(q, tip_, base_.ToIsometry())));
    for (std::size_t i = 0; i < fixed_.size(); ++i) {
      double d = w[fixed_[i]] - tsr_.bounds(fixed_[i], 0);
      if (IsAngular(fixed_[i])) d = std::remainder(d, 2 * M_PI);
      out[static_cast<Eigen::Index>(i)] = d;
    }
  }

  // OMPL's own Newton projection (Constraint::project, OMPL 1.5) step for step:
  // Debian's libompl asserts in it (an Eigen SVD solved without its unitaries).
  bool project(Eigen::Ref<Eigen::VectorXd> x) const override {
    Eigen::VectorXd f(getCoDimension());
    Eigen::MatrixXd j(getCoDimension(), n_);
    const double squared_tolerance = tolerance_ * tolerance_;
    unsigned int iteration = 0;
    double norm = 0;
    function(x, f);
    while ((norm = f.squaredNorm()) > squared_tolerance && iteration++ < maxIterations_) {
      jacobian(x, j);
      x -= j.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(f);
      function(x, f);
    }
    return norm < squared_tolerance;
  }

 private:
  const robot::RobotModel& model_;
  std::vector<int> arm_;
  int tip_;
  core::Tsr tsr_;
  Eigen::VectorXd full_;
  core::Pose base_;
  std::vector<int> fixed_;
};

// OMPL's motion check for free-space trees on the arm's joints: the planner's
// own sweep-bounded check (no point of the robot moves more than max_sweep
// between checked states).
class SweepMotionValidator : public ob::MotionValidator {
 public:
  SweepMotionValidator(const ob::SpaceInformationPtr& si, const Planner& planner,
                       Eigen::VectorXd full)
      : ob::MotionValidator(si), planner_(planner), full_(std::move(full)) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (!si_->isValid(s2)) {
      ++invalid_;
      return false;
    }
    if (!planner_.ValidMotion(Full(s1), Full(s2))) {
      ++invalid_;
      return false;
    }
    ++valid_;
    return true;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    // Only RRTConnect's plain form is used; the bisection OMPL offers is not needed.
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
      last_valid.second = 0;
    }
    return ok;
  }

 private:
  Eigen::VectorXd Full(const ob::State* s) const {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    Eigen::VectorXd q = full_;
    const auto& arm = planner_.arm_variables();
    for (std::size_t i = 0; i < arm.size(); ++i) q[arm[i]] = v[i];
    return q;
  }

  const Planner& planner_;
  Eigen::VectorXd full_;
};

// Times `path` into `seg` at `velocity_scale` of the velocity limits of the arm joints.
void TimeWaypoints(const robot::RobotModel& model, const std::vector<int>& arm,
                   double velocity_scale, const std::vector<Eigen::VectorXd>& path,
                   plan::Segment* seg) {
  const Eigen::VectorXd vmax = model.VelocityLimits() * velocity_scale;
  double t = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      double dt = 0;
      for (int j : arm) {
        if (vmax[j] > 0) dt = std::max(dt, std::abs(path[i][j] - path[i - 1][j]) / vmax[j]);
      }
      t += std::max(dt, 1e-3);
    }
    seg->times.push_back(t);
    seg->waypoints.push_back(path[i]);
  }
}

}  // namespace

struct Planner::Search {
  Planner& p;
  const plan::PlanRequest& request;
  SearchState state;
  Clock::time_point deadline;
  std::vector<plan::Segment> segments;
  Failure deepest;
  const core::FixtureMap* request_fixtures = nullptr;
  // Whether a colliding continuation may go around on the manifold, and whether
  // one collided in this search.
  bool detours = false;
  bool continuation_collided = false;

  core::FixtureMap& fixtures() { return state.fixtures; }

  bool TimedOut() const { return Clock::now() > deadline; }

  static std::string StepName(int step) { return "step " + std::to_string(step + 1); }

  void Fail(Status status, int step, std::string reason) {
    if (step >= deepest.step) deepest = Failure{status, step, std::move(reason)};
  }

  Eigen::VectorXd Full(const Eigen::VectorXd& base_q, const Eigen::VectorXd& arm_values) const {
    Eigen::VectorXd q = base_q;
    for (std::size_t i = 0; i < p.arm_.size(); ++i)
      q[p.arm_[i]] = arm_values[static_cast<Eigen::Index>(i)];
    return q;
  }

  core::Pose Tip(const Eigen::VectorXd& q) const {
    return core::Pose::FromIsometry(p.model_.LinkPose(q, p.tip_, p.base_.ToIsometry()));
  }

  core::LinkPoseProvider Links(const Eigen::VectorXd& q) const {
    return [this, q](const std::string& link) -> std::optional<core::Pose> {
      const int index = p.model_.LinkIndex(link);
      if (index < 0) return std::nullopt;
      return core::Pose::FromIsometry(p.model_.LinkPose(q, index, p.base_.ToIsometry()));
    };
  }

  // Resolves one reference to a constraint; nullopt after recording a failure.
  std::optional<core::Constraint> Lookup(const plan::ConstraintRef& ref, int step,
                                         const Eigen::VectorXd& q, bool along) {
    auto it = fixtures().find(ref.fixture);
    if (it == fixtures().end() || it->second.deleted) {
      Fail(Status::kUnknownFixture, step,
           StepName(step) + ": no fixture named '" + ref.fixture + "'");
      return std::nullopt;
    }
    const core::Fixture& f = it->second;
    try {
      const auto links = Links(q);
      const core::FixtureMap& all = fixtures();
      core::ConstraintContext context;
      context.fixture_in_world = core::ResolveInWorld(f.name, all, links);
      context.fixtures = &all;
      context.fixture_in_world_of = [&all, links](const std::string& name) {
        return core::ResolveInWorld(name, all, links);
      };
      // A grasp's approach is the line at the roll the gripper reached its pregrasp at.
      context.gripper_in_world = Tip(q);
      const auto constraints = KindOf(f).Constraints(f, context);
      std::string names;
      for (const auto& c : constraints) {
        if (c.name == ref.constraint) {
          if (along && !c.usable_along) {
            Fail(Status::kNotAlong, step,
                 StepName(step) + ": " + ref.ToString() +
                     " cannot be used with along= (it is a goal region)");
            return std::nullopt;
          }
          return c;
        }
        names += (names.empty() ? "" : ", ") + c.name;
      }
      Fail(Status::kUnknownConstraint, step,
           StepName(step) + ": " + f.kind + " '" + f.name + "' has no constraint '" +
               ref.constraint + "' (it has: " + names + ")");
    } catch (const std::exception& e) {
      Fail(Status::kUnknownFixture, step,
           StepName(step) + ": cannot resolve " + ref.ToString() + ": " + e.what());
    }
    return std::nullopt;
  }

  // Graspable fixtures the gripper is at the grasp of at q (a request that starts
  // with the handle already in the hand, e.g. the turn planned after the grasp):
  // they are held from the start, and their voxels are not obstacles.
  std::set<std::string> HeldAt(const Eigen::VectorXd& q) {
    const Failure before = deepest;
    std::set<std::string> held;
    const core::Pose tip = Tip(q);
    for (const auto& [name, f] : fixtures()) {
      if (!Graspable(f)) continue;
      const auto c = Lookup(plan::ConstraintRef{name, "grasp"}, -1, q, false);
      if (c && c->subject == "gripper:" + p.options_.gripper && c->tsr.Contains(tip, 2e-3)) {
        held.insert(name);
      }
    }
    deepest = before;
    return held;
  }

  void Tag(const std::string& name, std::vector<plan::FixtureTag>& tags) const {
    for (const auto& t : tags) {
      if (t.name == name) return;
    }
    const auto& f = request_fixtures->at(name);
    tags.push_back(plan::FixtureTag{name, f.stamp.generation, f.stamp.revision});
  }

  // The voxels of a grasped or turned graspable fixture: where it is now and where
  // the world model saw it (the voxel world does not move with it).
  void Exclude(const std::string& name, const Eigen::VectorXd& q,
               std::vector<collision::OrientedBox>& boxes) {
    const core::Fixture& f = fixtures().at(name);
    if (!Graspable(f)) return;
    const Eigen::Vector3d size = KindOf(f).Extent(f) + Eigen::Vector3d::Constant(0.08);
    const auto links = Links(q);
    const core::Pose now = core::ResolveInWorld(name, fixtures(), links);
    boxes.push_back({now, size});
    try {
      const core::Pose seen = core::ResolveInWorld(name, *request_fixtures, links);
      if (!seen.IsApprox(now, 1e-6)) boxes.push_back({seen, size});
    } catch (const std::exception&) {
    }
  }

  // The region of the tip for constraint `c` of fixture `owner` at the step
  // starting at q: the subject is the gripper itself or a fixture it holds (a
  // GraspCylinder an Axis turns, or a tool attached to the gripper, whose
  // RotaryCutTool tip is the subject frame). Vector constraints are anchored at
  // the subject's pose where the request first uses them.
  std::optional<core::Tsr> TipRegion(const core::Constraint& c, const plan::ConstraintRef& ref,
                                     int step, const Eigen::VectorXd& q, ResolvedStep& out) {
    core::Tsr tsr = c.tsr;
    const core::Pose tip = Tip(q);
    core::Pose subject = tip;  // the subject frame in the world now
    if (c.subject.rfind("gripper:", 0) == 0) {
      const std::string gripper = c.subject.substr(8);
      if (gripper != p.options_.gripper) {
        Fail(Status::kUnreachable, step,
             StepName(step) + ": " + ref.ToString() + " is for gripper '" + gripper +
                 "'; this robot has '" + p.options_.gripper + "'");
        return std::nullopt;
      }
    } else if (c.subject.rfind("fixture:", 0) == 0) {
      const std::string target = c.subject.substr(8);
      auto it = fixtures().find(target);
      if (it == fixtures().end() || it->second.deleted) {
        Fail(Status::kUnknownFixture, step,
             StepName(step) + ": " + ref.ToString() + " turns fixture '" + target +
                 "', which does not exist");
        return std::nullopt;
      }
      const core::Pose target_world = core::ResolveInWorld(target, fixtures(), Links(q));
      subject = target_world * KindOf(it->second).SubjectFrame(it->second);
      Tag(target, out.tags);
      if (!AttachedLink(target, fixtures())) {
        // A fixture in the world that the gripper holds and moves (a valve handle):
        // later steps see it where the gripper left it.
        out.grip = target_world.Inverse() * tip;
        out.moved_fixture = target;
        Exclude(target, q, out.exclusions);
      }
      if (KindOf(fixtures().at(ref.fixture)).turns_subject()) {
        // The whole disc the target sweeps about the axis is the object being turned.
        const double reach = (tsr.origin.Inverse() * target_world).position.head<2>().norm();
        const collision::OrientedBox disc{tsr.origin,
                                          Eigen::Vector3d(2 * reach + 0.15, 2 * reach + 0.15, 0.3)};
        out.exclusions.push_back(disc);
        out.turned.emplace_back(target, disc);
      }
    } else {
      Fail(Status::kInvalidRequest, step,
           StepName(step) + ": " + ref.ToString() + " has an unknown subject '" + c.subject + "'");
      return std::nullopt;
    }
    const core::Fixture& owner = fixtures().at(ref.fixture);
    if (KindOf(owner).anchored_at_subject()) {
      // "From where it is": the line starts at the subject, whose orientation it keeps.
      auto [anchor, fresh] = state.anchors.emplace(ref.fixture, subject);
      (void)fresh;
      tsr.origin.position = anchor->second.position;
      tsr.offset =
          core::Pose{Eigen::Vector3d::Zero(),
                     (tsr.origin.orientation.inverse() * anchor->second.orientation).normalized()};
    }
    tsr.offset = tsr.offset * (subject.Inverse() * tip);
    return tsr;
  }

  std::optional<ResolvedStep> Resolve(int step, const Eigen::VectorXd& q) {
    const plan::PlanStep& s = request.steps[step];
    ResolvedStep out;
    auto to = Lookup(s.to, step, q, false);
    if (!to) return std::nullopt;
    std::optional<core::Constraint> along;
    if (!s.along.empty()) {
      along = Lookup(s.along, step, q, true);
      if (!along) return std::nullopt;
    }
    Tag(s.to.fixture, out.tags);
    if (along) Tag(s.along.fixture, out.tags);
    auto to_tsr = TipRegion(*to, s.to, step, q, out);
    if (!to_tsr) return std::nullopt;
    out.to = *to_tsr;
    if (along) {
      auto along_tsr = TipRegion(*along, s.along, step, q, out);
      if (!along_tsr) return std::nullopt;
      out.along = *along_tsr;
      out.has_along = true;
      out.closes_chain = along->closes_chain;
      if (KindOf(fixtures().at(s.along.fixture)).follows_at_tool_depth()) {
        // A path is followed at the depth the tool is at (past the surface, where
        // the approach pushed it): both regions move along the surface normal.
        const double depth = out.along.Coordinates(Tip(q))[2];
        // A cutting tool follows a path no deeper past the surface than it cuts.
        const std::string tool =
            along->subject.rfind("fixture:", 0) == 0 ? along->subject.substr(8) : "";
        const auto tool_it = fixtures().find(tool);
        if (tool_it != fixtures().end() && !tool_it->second.deleted) {
          const std::optional<double> cut = KindOf(tool_it->second).CutDepth(tool_it->second);
          if (cut && -depth > *cut + kCutDepthTolerance) {
            Fail(Status::kUnreachable, step,
                 StepName(step) + ": " + tool + " is " + Fmt(1e3 * -depth, 1) + " mm past " +
                     s.along.fixture + "'s surface; it cuts at most " + Fmt(1e3 * *cut, 1) +
                     " mm (its depth)");
            return std::nullopt;
          }
        }
        if (std::abs(depth) <= kMaxPathDepth) {
          const core::Pose shift = core::Pose::FromXyzRpy(0, 0, depth, 0, 0, 0);
          out.along.origin = out.along.origin * shift;
          if (s.to.fixture == s.along.fixture) out.to.origin = out.to.origin * shift;
        }
      }
    }
    for (const auto& name : {s.to.fixture, s.along.fixture}) {
      if (!name.empty()) Exclude(name, q, out.exclusions);
    }
    for (const auto& name : state.held) Exclude(name, q, out.exclusions);
    for (const auto& [name, boxes] : state.turned) {
      out.exclusions.insert(out.exclusions.end(), boxes.begin(), boxes.end());
    }
    return out;
  }

  // After a step: a graspable fixture reached at `grasp` is in the hand until the
  // gripper is back at its `pregrasp`; what a step turned it through stays out
  // of the voxel world until then.
  void NoteGrasp(int step, const ResolvedStep& rs) {
    for (const auto& [name, box] : rs.turned) state.turned[name].push_back(box);
    const plan::ConstraintRef& to = request.steps[step].to;
    const auto it = fixtures().find(to.fixture);
    if (it == fixtures().end() || !Graspable(it->second)) return;
    if (to.constraint == "grasp") state.held.insert(to.fixture);
    if (to.constraint == "pregrasp") {
      state.held.erase(to.fixture);
      state.turned.erase(to.fixture);
    }
  }

  void SetExclusions(const std::vector<collision::OrientedBox>& boxes) {
    if (SameBoxes(boxes, p.exclusions_)) return;
    p.exclusions_ = boxes;
    p.checker_->SetWorldExclusions(boxes);
  }

  // ---- Paths.

  bool ValidLine(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return p.ValidMotion(a, b);
  }

  // Every joint line of `path` checked at the sweep bound; false after recording
  // where it collides.
  bool ValidPath(const std::vector<Eigen::VectorXd>& path, int step, const std::string& what) {
    for (std::size_t i = 1; i < path.size(); ++i) {
      std::string why;
      if (!p.ValidMotion(path[i - 1], path[i], &why)) {
        Fail(Status::kUnreachable, step,
             StepName(step) + ": " + what + " collides between waypoints " + std::to_string(i) +
                 " and " + std::to_string(i + 1) + " (" + why + ")");
        return false;
      }
    }
    return true;
  }

  std::shared_ptr<ob::RealVectorStateSpace> ArmSpace() const {
    const int n = static_cast<int>(p.arm_.size());
    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds bounds(n);
    const Eigen::VectorXd lo = p.model_.LowerLimits(), hi = p.model_.UpperLimits();
    for (int i = 0; i < n; ++i) {
      bounds.setLow(i, std::max(lo[p.arm_[i]], -2 * M_PI));
      bounds.setHigh(i, std::min(hi[p.arm_[i]], 2 * M_PI));
    }
    space->setBounds(bounds);
    return space;
  }

  // A collision-free joint path from a to b: straight if possible, else RRTConnect.
  std::optional<std::vector<Eigen::VectorXd>> Connect(const Eigen::VectorXd& a,
                                                      const Eigen::VectorXd& b) {
    if (ValidLine(a, b)) return std::vector<Eigen::VectorXd>{a, b};
    const int n = static_cast<int>(p.arm_.size());
    auto space = ArmSpace();
    og::SimpleSetup setup(space);
    setup.setStateValidityChecker([this, &a](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
      return p.Valid(
          Full(a, Eigen::Map<const Eigen::VectorXd>(v, static_cast<Eigen::Index>(p.arm_.size()))));
    });
    // Motions between tree states are checked at the sweep bound, not at a
    // fraction of the space's extent.
    setup.getSpaceInformation()->setMotionValidator(
        std::make_shared<SweepMotionValidator>(setup.getSpaceInformation(), p, a));
    ob::ScopedState<> start(space), goal(space);
    for (int i = 0; i < n; ++i) {
      start[i] = a[p.arm_[i]];
      goal[i] = b[p.arm_[i]];
    }
    setup.setStartAndGoalStates(start, goal);
    setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
    const double budget = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (budget <= 0) return std::nullopt;
    if (setup.solve(std::min(budget, 2.0)) != ob::PlannerStatus::EXACT_SOLUTION)
      return std::nullopt;
    setup.simplifySolution(0.05);
    std::vector<Eigen::VectorXd> path;
    for (const ob::State* s : setup.getSolutionPath().getStates()) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
      path.push_back(Full(a, Eigen::Map<const Eigen::VectorXd>(v, n)));
    }
    return path;
  }

  // Where on the along manifold (its coordinates) the step starts and ends;
  // nullopt after recording a failure.
  std::optional<std::pair<Vec6, Vec6>> AlongEnds(const Eigen::VectorXd& q0, const ResolvedStep& rs,
                                                 int step) {
    const core::Tsr& A = rs.along;
    const core::Pose start_pose = Tip(q0);
    const Vec6 off = A.Displacement(start_pose);
    if (off.norm() > 0.02) {
      Fail(Status::kUnreachable, step,
           StepName(step) + ": the gripper is not on " + request.steps[step].along.ToString() +
               " at the start of the step (off by " + Fmt(off.head<3>().norm()) + " m, " +
               Fmt(off.tail<3>().norm()) + " rad)");
      return std::nullopt;
    }
    Vec6 w0 = A.Coordinates(start_pose);
    for (int i = 0; i < 6; ++i) w0[i] = std::clamp(w0[i], A.bounds(i, 0), A.bounds(i, 1));
    Vec6 wg = w0;
    if (SameFrame(A, rs.to)) {
      for (int i = 0; i < 6; ++i) wg[i] = std::clamp(w0[i], rs.to.bounds(i, 0), rs.to.bounds(i, 1));
    } else {
      const core::Pose on = A.PoseAt(w0);
      Vec6 wt = rs.to.Coordinates(on);
      for (int i = 0; i < 6; ++i) wt[i] = std::clamp(wt[i], rs.to.bounds(i, 0), rs.to.bounds(i, 1));
      wg = A.Coordinates(rs.to.PoseAt(wt));
      for (int i = 0; i < 6; ++i) wg[i] = std::clamp(wg[i], A.bounds(i, 0), A.bounds(i, 1));
    }
    if (!rs.to.Contains(A.PoseAt(wg), 2e-3)) {
      Fail(Status::kUnreachable, step,
           StepName(step) + ": " + request.steps[step].to.ToString() + " does not meet " +
               request.steps[step].along.ToString());
      return std::nullopt;
    }
    return std::make_pair(w0, wg);
  }

  // q moved in the null space of the tip's Jacobian towards the middle of the
  // joint ranges (a first-order self-motion that keeps the tip where it is): the
  // continuation keeps range in hand for what is still to come (a full turn needs
  // more than the last joint's range).
  Eigen::VectorXd CentredSeed(const Eigen::VectorXd& q) const {
    const double gain = p.options_.limit_avoidance;
    if (!(gain > 0)) return q;
    const int n = static_cast<int>(p.arm_.size());
    robot::Matrix6Xd j(6, n);
    robot::KinematicChain(p.model_, p.tip_, p.arm_).Evaluate(q, p.base_.ToIsometry(), j);
    Eigen::VectorXd pull(n);
    for (int c = 0; c < n; ++c) {
      const int v = p.arm_[c];
      const robot::Joint& joint = p.model_.joints()[p.model_.VariableJoint(v)];
      const double lo = std::isfinite(joint.lower) ? joint.lower : -M_PI;
      const double hi = std::isfinite(joint.upper) ? joint.upper : M_PI;
      const double half = std::max(0.5 * (hi - lo), 1e-6);
      pull[c] = -gain * (q[v] - 0.5 * (lo + hi)) / half;
    }
    const Eigen::VectorXd dq = robot::NullSpaceStep(j, pull, 1e-4);
    Eigen::VectorXd out = q;
    for (int c = 0; c < n; ++c) out[p.arm_[c]] += dq[c];
    return p.model_.Clamp(out);
  }

  // Moves along a constraint manifold by continuation of its free coordinates;
  // without `check_collisions`, where the continuation would go if nothing were
  // in the way. `collision` (optional) is the reason when it stopped at a
  // collision, empty otherwise.
  std::optional<std::vector<Eigen::VectorXd>> Continue(const Eigen::VectorXd& q0,
                                                       const ResolvedStep& rs, int step,
                                                       bool check_collisions = true,
                                                       std::string* collision = nullptr) {
    if (collision != nullptr) collision->clear();
    const core::Tsr& A = rs.along;
    const auto ends = AlongEnds(q0, rs, step);
    if (!ends) return std::nullopt;
    const auto& [w0, wg] = *ends;
    double linear = 0, angular = 0;
    for (int i = 0; i < 6; ++i) {
      (IsAngular(i) ? angular : linear) =
          std::max(IsAngular(i) ? angular : linear, std::abs(wg[i] - w0[i]));
    }
    const int n = std::max(
        1, static_cast<int>(std::ceil(std::max(linear / p.options_.continuation_step,
                                               angular / p.options_.continuation_angle_step))));
    std::vector<Eigen::VectorXd> path{q0};
    Eigen::VectorXd q = q0;
    robot::IkOptions ik;
    ik.restarts = 0;
    ik.max_iterations = 60;
    ik.variables = p.arm_;
    const std::string along = request.steps[step].along.ToString();
    for (int k = 1; k <= n; ++k) {
      if (TimedOut()) {
        Fail(Status::kTimeout, step, StepName(step) + ": time budget exhausted");
        return std::nullopt;
      }
      const Vec6 w = w0 + (wg - w0) * (static_cast<double>(k) / n);
      core::Tsr point;
      point.origin = A.PoseAt(w);
      const robot::IkResult r =
          robot::SolveIk(p.model_, point, p.tip_, CentredSeed(q), p.base_.ToIsometry(), p.rng_, ik);
      const double fraction = static_cast<double>(k - 1) / n;
      if (r.status != robot::IkResult::Status::kSolved) {
        Fail(Status::kUnreachable, step,
             StepName(step) + ": the arm cannot follow " + along + " beyond " +
                 Fmt(100 * fraction, 0) + "% of the way (joint limits)");
        return std::nullopt;
      }
      if ((r.q - q).cwiseAbs().maxCoeff() > p.options_.max_joint_jump) {
        Fail(Status::kUnreachable, step,
             StepName(step) + ": the arm cannot follow " + along + " smoothly beyond " +
                 Fmt(100 * fraction, 0) + "% of the way");
        return std::nullopt;
      }
      collision::Contact contact;
      if (check_collisions &&
          p.checker_->MotionInCollision(q, r.q, p.base_, p.options_.max_sweep, &contact)) {
        const std::string why = StepName(step) + ": moving along " + along + " collides at " +
                                Fmt(100 * fraction, 0) + "% of the way (" + contact.first +
                                " with " + contact.second + ")";
        if (collision != nullptr) *collision = why;
        Fail(Status::kUnreachable, step, why);
        return std::nullopt;
      }
      q = r.q;
      path.push_back(q);
    }
    return path;
  }

  // How many pieces an along= step from w0 to wg is planned in on a constrained
  // space: a wrapped angle cannot tell a full turn from none.
  static int Pieces(const Vec6& w0, const Vec6& wg) {
    double widest = 0;
    for (int i = 3; i < 6; ++i) widest = std::max(widest, std::abs(wg[i] - w0[i]));
    return std::max(1, static_cast<int>(std::ceil(widest / kMaxBaselinePiece - 1e-9)));
  }

  // The part of an along= step from fraction `from` to `to` of the way from w0 to
  // wg: its along region narrowed to that span of the coordinates the step moves
  // (the others keep their freedom, such as a bit's spin) and, but for the last
  // part, a goal at its end.
  static ResolvedStep Piece(const ResolvedStep& rs, const Vec6& w0, const Vec6& wg, double from,
                            double to, bool last) {
    ResolvedStep piece = rs;
    if (from <= 0 && to >= 1) return piece;
    const Vec6 a = w0 + (wg - w0) * from;
    const Vec6 b = w0 + (wg - w0) * to;
    std::vector<int> moving;
    for (int i = 0; i < 6; ++i) {
      if (std::abs(wg[i] - w0[i]) < 1e-9) continue;
      moving.push_back(i);
      piece.along.bounds(i, 0) = std::min(a[i], b[i]);
      piece.along.bounds(i, 1) = std::max(a[i], b[i]);
    }
    if (!last) {
      piece.to = piece.along;
      for (int i : moving) piece.to.bounds.row(i) << b[i], b[i];
    }
    return piece;
  }

  bool CollisionFree(const std::vector<Eigen::VectorXd>& path) const {
    for (std::size_t i = 1; i < path.size(); ++i) {
      if (!p.ValidMotion(path[i - 1], path[i])) return false;
    }
    return true;
  }

  // An along= step whose continuation collided (`collision` says where), planned
  // on its constraint manifold as CBiRRT does: RRTConnect on an AtlasStateSpace
  // whose states satisfy the step's fixed coordinates, free to use the arm's
  // redundancy to go around the obstacle. The continuation with nothing in the
  // way guides it: the step is cut into pieces (turns in quarters) at the
  // guide's waypoints, a piece whose guide is free is kept, and a piece that
  // collides is planned on the manifold to where the guide ends it (its IK
  // branch, with the joint range it keeps in hand), or to an IK solution near
  // there when that end collides.
  std::optional<std::vector<Eigen::VectorXd>> Detour(const Eigen::VectorXd& q0,
                                                     const ResolvedStep& rs, int step,
                                                     const std::string& collision) {
    const Failure before = deepest;
    const auto started = Clock::now();
    const Clock::time_point until = std::min(
        deadline, started + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(p.options_.detour_budget_s)));
    const std::string along = request.steps[step].along.ToString();
    auto fail = [&](const std::string& why) {
      deepest = before;
      Fail(TimedOut() ? Status::kTimeout : Status::kUnreachable, step,
           collision + ", and no way around on the manifold was found (" + why + ")");
      return std::nullopt;
    };
    const auto ends = AlongEnds(q0, rs, step);
    if (!ends) return fail("the step's ends are off the manifold");
    const auto& [w0, wg] = *ends;
    const int pieces = Pieces(w0, wg);
    const auto guide = Continue(q0, rs, step, /*check_collisions=*/false);
    // Where the continuation cannot reach the end even with nothing in the way
    // (joint limits), going around an obstacle will not help.
    if (!guide) return fail("the arm could not follow it to its end even without the obstacle");
    const std::size_t n = guide->size() - 1;
    std::vector<Eigen::VectorXd> out{q0};
    Eigen::VectorXd q = q0;
    std::size_t from = 0;
    for (int k = 1; k <= pieces; ++k) {
      // The piece's ends at guide waypoints, so that the guide's end is on the piece's goal.
      const std::size_t to = guide ? n * k / pieces : 0;
      const double f0 = guide ? static_cast<double>(from) / n : static_cast<double>(k - 1) / pieces;
      const double f1 = guide ? static_cast<double>(to) / n : static_cast<double>(k) / pieces;
      if (guide && to == from) continue;
      const ResolvedStep piece = Piece(rs, w0, wg, f0, f1, k == pieces);
      std::optional<Eigen::VectorXd> goal;
      if (guide) {
        const std::vector<Eigen::VectorXd> part(guide->begin() + from, guide->begin() + to + 1);
        from = to;
        if ((part.front() - q).norm() < 1e-12 && CollisionFree(part)) {
          out.insert(out.end(), part.begin() + 1, part.end());
          q = out.back();
          continue;
        }
        if (p.Valid(part.back())) {
          goal = part.back();
        } else {
          robot::IkOptions ik;
          ik.variables = p.arm_;
          ik.restarts = 10;
          const robot::IkResult r =
              robot::SolveIk(p.model_, piece.to, p.tip_, part.back(), p.base_.ToIsometry(), p.rng_,
                             ik, [this](const Eigen::VectorXd& c) { return p.Valid(c); });
          if (r.status != robot::IkResult::Status::kSolved) {
            return fail("the end of piece " + std::to_string(k) + " of " + std::to_string(pieces) +
                        " collides and " + r.reason);
          }
          goal = r.q;
        }
      }
      auto path = OmplPiece(q, piece, step, AlongMethod::kAtlas, goal ? &*goal : nullptr, until,
                            kDetourMargin);
      if (!path) {
        const double spent = std::chrono::duration<double>(Clock::now() - started).count();
        return fail("OMPL RRTConnect on an AtlasStateSpace found no path for piece " +
                    std::to_string(k) + " of " + std::to_string(pieces) + " in " + Fmt(spent, 2) +
                    " s");
      }
      out.insert(out.end(), path->begin() + 1, path->end());
      q = out.back();
    }
    // What the step promises at every waypoint, whichever way it was found.
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!rs.along.Contains(Tip(out[i]), kManifoldTolerance)) {
        return fail("waypoint " + std::to_string(i + 1) + " is off " + along + " by more than " +
                    Fmt(kManifoldTolerance, 4));
      }
    }
    deepest = before;
    return out;
  }

  // An along= step: by continuation, around obstacles on the manifold, or by a
  // baseline.
  std::optional<std::vector<Eigen::VectorXd>> Along(const Eigen::VectorXd& q,
                                                    const ResolvedStep& rs, int step) {
    if (p.options_.along_method != AlongMethod::kContinuation) return ConstrainedOmpl(q, rs, step);
    std::string collision;
    auto path = Continue(q, rs, step, /*check_collisions=*/true, &collision);
    if (path || collision.empty()) return path;
    continuation_collided = true;
    if (!detours) return path;
    return Detour(q, rs, step, collision);
  }

  // The baselines: OMPL RRTConnect on OMPL's constrained state spaces with default
  // settings, given the first IK solution of the goal (commit early). A turn of
  // more than kMaxBaselinePiece is planned in equal pieces, each to the first IK
  // solution of its end: on a wrapped angle a full turn's goal is its start.
  std::optional<std::vector<Eigen::VectorXd>> ConstrainedOmpl(const Eigen::VectorXd& q0,
                                                              const ResolvedStep& rs, int step) {
    const auto ends = AlongEnds(q0, rs, step);
    if (!ends) return std::nullopt;
    const auto& [w0, wg] = *ends;
    const int pieces = Pieces(w0, wg);
    std::vector<Eigen::VectorXd> out{q0};
    Eigen::VectorXd q = q0;
    for (int k = 1; k <= pieces; ++k) {
      const ResolvedStep piece = Piece(rs, w0, wg, static_cast<double>(k - 1) / pieces,
                                       static_cast<double>(k) / pieces, k == pieces);
      auto path =
          OmplPiece(q, piece, step, p.options_.along_method, nullptr, deadline, kBaselineMargin);
      if (!path) return std::nullopt;
      out.insert(out.end(), path->begin() + 1, path->end());
      q = out.back();
    }
    return out;
  }

  // One piece of an along= step by RRTConnect on one of OMPL's constrained
  // spaces, to `given_goal` or else to the first IK solution of the piece's goal
  // region seeded at its start (commit early), until `until`.
  std::optional<std::vector<Eigen::VectorXd>> OmplPiece(const Eigen::VectorXd& q0,
                                                        const ResolvedStep& rs, int step,
                                                        AlongMethod method,
                                                        const Eigen::VectorXd* given_goal,
                                                        Clock::time_point until, double margin) {
    const core::Tsr& A = rs.along;
    std::vector<int> fixed, free;
    for (int i = 0; i < 6; ++i) {
      (A.bounds(i, 1) - A.bounds(i, 0) < 1e-9 ? fixed : free).push_back(i);
    }
    robot::IkResult goal_ik;
    if (given_goal != nullptr) {
      goal_ik.status = robot::IkResult::Status::kSolved;
      goal_ik.q = *given_goal;
    } else {
      robot::IkOptions ik;
      ik.variables = p.arm_;
      ik.restarts = 10;
      goal_ik = robot::SolveIk(p.model_, rs.to, p.tip_, q0, p.base_.ToIsometry(), p.rng_, ik,
                               [this](const Eigen::VectorXd& q) { return p.Valid(q); });
      if (goal_ik.status != robot::IkResult::Status::kSolved) {
        Fail(Status::kUnreachable, step, StepName(step) + ": " + goal_ik.reason);
        return std::nullopt;
      }
    }
    const int n = static_cast<int>(p.arm_.size());
    auto rvss = ArmSpace();
    {
      // The ambient space bounded around the piece of the manifold the step
      // crosses, as the demos bound theirs around their manifolds (a unit sphere
      // in [-2, 2]^3): RRTConnect's extensions follow discrete geodesics that must
      // reach their sample, and samples projected from the whole joint range land
      // on far parts of the manifold that no geodesic reaches.
      ob::RealVectorBounds bounds = rvss->getBounds();
      for (int i = 0; i < n; ++i) {
        const double a = q0[p.arm_[i]], b = goal_ik.q[p.arm_[i]];
        bounds.setLow(i, std::max(bounds.low[i], std::min(a, b) - margin));
        bounds.setHigh(i, std::min(bounds.high[i], std::max(a, b) + margin));
      }
      rvss->setBounds(bounds);
    }
    auto constraint =
        std::make_shared<TsrConstraint>(p.model_, p.arm_, p.tip_, A, q0, p.base_, fixed);
    std::shared_ptr<ob::ConstrainedStateSpace> css;
    ob::SpaceInformationPtr si;
    switch (method) {
      case AlongMethod::kAtlas:
        css = std::make_shared<ob::AtlasStateSpace>(rvss, constraint);
        si = std::make_shared<ob::ConstrainedSpaceInformation>(css);
        break;
      case AlongMethod::kTangentBundle:
        css = std::make_shared<ob::TangentBundleStateSpace>(rvss, constraint);
        si = std::make_shared<ob::TangentBundleSpaceInformation>(css);
        break;
      default:
        css = std::make_shared<ob::ProjectedStateSpace>(rvss, constraint);
        si = std::make_shared<ob::ConstrainedSpaceInformation>(css);
        break;
    }
    // Configured as OMPL's constrained-planning demos configure them
    // (demos/constraint/ConstrainedPlanningCommon.h, OMPL's defaults named):
    // projection tolerance and iterations, the manifold step and wandering
    // factor, the space set up before use, and for the atlas-based spaces the
    // chart options and RRTConnect's range at the chart radius.
    constraint->setTolerance(ompl::magic::CONSTRAINT_PROJECTION_TOLERANCE);
    constraint->setMaxIterations(ompl::magic::CONSTRAINT_PROJECTION_MAX_ITERATIONS);
    css->setDelta(ompl::magic::CONSTRAINED_STATE_SPACE_DELTA);
    css->setLambda(ompl::magic::CONSTRAINED_STATE_SPACE_LAMBDA);
    css->setup();
    og::SimpleSetup setup(si);
    auto to_full = [this, &q0](const ob::State* s) {
      const auto& x = *s->as<ob::ConstrainedStateSpace::StateType>();
      Eigen::VectorXd q = q0;
      for (std::size_t i = 0; i < p.arm_.size(); ++i)
        q[p.arm_[i]] = x[static_cast<Eigen::Index>(i)];
      return q;
    };
    setup.setStateValidityChecker([this, &A, free, to_full](const ob::State* s) {
      const Eigen::VectorXd q = to_full(s);
      const Vec6 w = A.Coordinates(Tip(q));
      for (int i : free) {
        if (!WithinFree(A, i, w[i], 1e-3)) return false;
      }
      return p.Valid(q);
    });
    ob::ScopedState<> start(css), goal(css);
    Eigen::VectorXd xs(n), xg(n);
    for (int i = 0; i < n; ++i) {
      xs[i] = q0[p.arm_[i]];
      xg[i] = goal_ik.q[p.arm_[i]];
    }
    // On the manifold to OMPL's tolerance, as the demos' start and goal are (IK
    // and the step before stop at their own tolerances).
    constraint->project(xs);
    constraint->project(xg);
    start->as<ob::ConstrainedStateSpace::StateType>()->copy(xs);
    goal->as<ob::ConstrainedStateSpace::StateType>()->copy(xg);
    auto rrt = std::make_shared<og::RRTConnect>(si);
    if (auto* atlas = dynamic_cast<ob::AtlasStateSpace*>(css.get())) {
      atlas->setExploration(ompl::magic::ATLAS_STATE_SPACE_EXPLORATION);
      atlas->setEpsilon(ompl::magic::ATLAS_STATE_SPACE_EPSILON);
      atlas->setRho(ompl::magic::CONSTRAINED_STATE_SPACE_DELTA *
                    ompl::magic::ATLAS_STATE_SPACE_RHO_MULTIPLIER);
      atlas->setAlpha(ompl::magic::ATLAS_STATE_SPACE_ALPHA);
      atlas->setMaxChartsPerExtension(ompl::magic::ATLAS_STATE_SPACE_MAX_CHARTS_PER_EXTENSION);
      if (method == AlongMethod::kAtlas) atlas->setSeparated(true);
      atlas->setup();
      rrt->setRange(atlas->getRho_s());
    }
    if (auto* atlas = dynamic_cast<ob::AtlasStateSpace*>(css.get())) {
      atlas->anchorChart(start.get());
      atlas->anchorChart(goal.get());
    }
    setup.setStartAndGoalStates(start, goal);
    setup.setPlanner(rrt);
    const double budget =
        std::chrono::duration<double>(std::min(until, deadline) - Clock::now()).count();
    if (budget <= 0 || setup.solve(budget) != ob::PlannerStatus::EXACT_SOLUTION) {
      Fail(TimedOut() ? Status::kTimeout : Status::kUnreachable, step,
           StepName(step) + ": OMPL found no path along " + request.steps[step].along.ToString());
      return std::nullopt;
    }
    auto& path = setup.getSolutionPath();
    path.interpolate();
    std::vector<Eigen::VectorXd> out;
    for (const ob::State* s : path.getStates()) out.push_back(to_full(s));
    if (!ValidPath(out, step, "OMPL's path along " + request.steps[step].along.ToString())) {
      return std::nullopt;
    }
    return out;
  }

  plan::Segment Timed(int step, const ResolvedStep& rs,
                      const std::vector<Eigen::VectorXd>& path) const {
    plan::Segment seg;
    seg.step = step;
    const plan::PlanStep& s = request.steps[step];
    seg.constraint =
        (s.along.empty() ? "" : "along=" + s.along.ToString() + " ") + "to=" + s.to.ToString();
    seg.controller = rs.closes_chain ? "workspace_force" : "joint";
    seg.tags = rs.tags;
    TimeWaypoints(p.model_, p.arm_, p.options_.velocity_scale, path, &seg);
    return seg;
  }

  // Depth-first over the steps. A free-space step tries several goal samples and
  // plans the rest of the request from each before the free motion to it (the
  // constrained steps that follow are what rules a sample out, e.g. a grasp that
  // leaves no joint range for the turn); a later failure sends the search back
  // to the next sample. On failure the state is as it was.
  bool Run(int step, const Eigen::VectorXd& q) {
    if (step == static_cast<int>(request.steps.size())) return true;
    if (TimedOut()) {
      Fail(Status::kTimeout, step, StepName(step) + ": time budget exhausted");
      return false;
    }
    const SearchState saved = state;
    auto restore = [&] { state = saved; };
    auto rs = Resolve(step, q);
    if (!rs) {
      restore();
      return false;
    }
    SetExclusions(rs->exclusions);
    if (rs->has_along) {
      auto path = Along(q, *rs, step);
      if (!path) {
        restore();
        return false;
      }
      const Eigen::VectorXd end = path->back();
      if (!rs->moved_fixture.empty()) {
        // The fixture in the hand moved with the gripper: later steps see it there.
        core::Fixture& moved = fixtures().at(rs->moved_fixture);
        moved.parent = core::FrameRef::World();
        moved.pose = Tip(end) * rs->grip.Inverse();
      }
      NoteGrasp(step, *rs);
      segments.push_back(Timed(step, *rs, *path));
      if (Run(step + 1, end)) return true;
      segments.pop_back();
      restore();
      return false;
    }
    robot::IkOptions ik;
    ik.variables = p.arm_;
    const int samples = p.options_.commit_early ? 1 : p.options_.goal_samples;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const Eigen::VectorXd lo = p.model_.LowerLimits(), hi = p.model_.UpperLimits();
    const SearchState resolved = state;  // with this step's anchors
    for (int k = 0; k < samples; ++k) {
      state = resolved;
      Eigen::VectorXd seed = q;
      if (k > 0) {
        for (int j : p.arm_) seed[j] = lo[j] + (hi[j] - lo[j]) * unit(p.rng_);
        // Wind-up seeds: the wrist roll (the last joint) near one end of its range or
        // the other, so a later turn about the tool axis finds range in its direction.
        const int roll = p.arm_.back();
        if (std::isfinite(lo[roll]) && std::isfinite(hi[roll])) {
          const double from_end = (hi[roll] - lo[roll]) * 0.1 * unit(p.rng_);
          seed[roll] = k % 2 == 1 ? lo[roll] + from_end : hi[roll] - from_end;
        }
      }
      ik.restarts = k == 0 ? 5 : 2;
      SetExclusions(rs->exclusions);
      const robot::IkResult goal =
          robot::SolveIk(p.model_, rs->to, p.tip_, seed, p.base_.ToIsometry(), p.rng_, ik,
                         [this](const Eigen::VectorXd& c) { return p.Valid(c); });
      if (goal.status != robot::IkResult::Status::kSolved) {
        Fail(Status::kUnreachable, step,
             StepName(step) + ": " + request.steps[step].to.ToString() + " " + goal.reason);
        if (TimedOut()) break;
        continue;
      }
      NoteGrasp(step, *rs);
      const std::size_t at = segments.size();
      const bool rest = p.options_.lookahead ? Run(step + 1, goal.q) : true;
      if (!rest) {
        if (TimedOut()) break;
        continue;
      }
      SetExclusions(rs->exclusions);
      auto path = Connect(q, goal.q);
      if (!path) {
        Fail(TimedOut() ? Status::kTimeout : Status::kUnreachable, step,
             StepName(step) + ": no collision-free path to " + request.steps[step].to.ToString());
        segments.resize(at);
        if (TimedOut()) break;
        continue;
      }
      segments.insert(segments.begin() + static_cast<std::ptrdiff_t>(at), Timed(step, *rs, *path));
      if (p.options_.lookahead) return true;
      if (Run(step + 1, goal.q)) return true;
      segments.resize(at);
      if (TimedOut()) break;
    }
    restore();
    return false;
  }
};

Planner::Planner(const robot::RobotModel& model, PlannerOptions options)
    : model_(model), options_(std::move(options)), rng_(options_.seed) {
  tip_ = model_.RequireLink(options_.tip_link);
  // The tip's chain is the arm: the fingers hang off it on their own branches.
  arm_ = model_.ChainVariables(tip_);
  checker_ = std::make_unique<collision::CollisionChecker>(model_);
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
}

Planner::~Planner() = default;

void Planner::SetWorld(std::shared_ptr<const octomap::OcTree> world) {
  checker_->SetWorld(std::move(world));
}

bool Planner::has_world() const { return checker_->has_world(); }

bool Planner::Valid(const Eigen::VectorXd& q) const { return !checker_->InCollision(q, base_); }

bool Planner::ValidMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                          std::string* why) const {
  collision::Contact contact;
  double fraction = 0;
  if (!checker_->MotionInCollision(a, b, base_, options_.max_sweep, &contact, &fraction)) {
    return true;
  }
  if (why != nullptr) {
    *why = contact.first + " with " + contact.second + " at " + Fmt(100 * fraction, 0) +
           "% of the way, checked every " + Fmt(100 * options_.max_sweep, 1) + " cm";
  }
  return false;
}

plan::PlanResult Planner::PlanMotion(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                     double time_budget_s) {
  const auto started = Clock::now();
  plan::PlanResult result;
  result.variable_names = model_.VariableNames();
  auto finish = [&](Status status, std::string reason) {
    result.status = status;
    result.failed_step = status == Status::kSuccess ? -1 : 0;
    result.reason = std::move(reason);
    result.planning_time_s = std::chrono::duration<double>(Clock::now() - started).count();
    return result;
  };
  if (!(time_budget_s > 0)) {
    return finish(Status::kInvalidRequest,
                  "the time budget must be > 0 s (got " + Fmt(time_budget_s) + ")");
  }
  for (const Eigen::VectorXd* q : {&start, &goal}) {
    const char* which = q == &start ? "start" : "goal";
    if (q->size() != model_.num_variables()) {
      return finish(Status::kInvalidRequest, std::string("the ") + which + " has " +
                                                 std::to_string(q->size()) +
                                                 " values; the robot has " +
                                                 std::to_string(model_.num_variables()) + " joints");
    }
    if (!model_.WithinLimits(*q, 1e-6)) {
      return finish(Status::kInvalidRequest,
                    std::string("the ") + which + " is outside the joint limits");
    }
  }
  if (!checker_->has_world()) {
    return finish(Status::kNoWorld, "the planner has no world map: nothing to check collisions against");
  }
  // Nothing is held and nothing is excluded: the motion is checked against the
  // whole world map.
  checker_->ClearAttached();
  if (!exclusions_.empty()) {
    exclusions_.clear();
    checker_->SetWorldExclusions({});
  }
  collision::Contact contact;
  if (checker_->InCollision(start, base_, &contact)) {
    return finish(Status::kStartInCollision, "the start configuration is in collision (" +
                                                 contact.first + " with " + contact.second + ")");
  }
  if (checker_->InCollision(goal, base_, &contact)) {
    return finish(Status::kUnreachable, "the goal configuration is in collision (" +
                                            contact.first + " with " + contact.second + ")");
  }
  plan::PlanRequest request;
  request.time_budget_s = time_budget_s;
  const core::FixtureMap none;
  Search search{*this,
                request,
                SearchState{none, {}, {}, {}},
                started + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(time_budget_s)),
                {},
                {},
                &none};
  const auto path = search.Connect(start, goal);
  if (!path) {
    return finish(search.TimedOut() ? Status::kTimeout : Status::kUnreachable,
                  "no collision-free path to the goal configuration");
  }
  plan::Segment seg;
  seg.constraint = "to=joints";
  seg.controller = "joint";
  TimeWaypoints(model_, arm_, options_.velocity_scale, *path, &seg);
  result.segments.push_back(std::move(seg));
  return finish(Status::kSuccess, "");
}

plan::PlanResult Planner::Plan(const plan::PlanRequest& request, const core::FixtureMap& fixtures,
                               const Eigen::VectorXd& current) {
  const auto started = Clock::now();
  plan::PlanResult result;
  result.id = request.id;
  result.operator_name = request.operator_name;
  result.variable_names = model_.VariableNames();
  auto finish = [&](Status status, int step, std::string reason) {
    result.status = status;
    result.failed_step = step;
    result.reason = std::move(reason);
    result.planning_time_s = std::chrono::duration<double>(Clock::now() - started).count();
    checker_->ClearAttached();
    return result;
  };
  if (request.steps.empty()) return finish(Status::kInvalidRequest, -1, "the request has no steps");
  if (!(request.time_budget_s > 0)) {
    return finish(Status::kInvalidRequest, -1,
                  "the time budget must be > 0 s (got " + Fmt(request.time_budget_s) + ")");
  }
  const Eigen::VectorXd start = request.start ? *request.start : current;
  if (start.size() != model_.num_variables()) {
    return finish(Status::kInvalidRequest, -1,
                  "the start has " + std::to_string(start.size()) + " values; the robot has " +
                      std::to_string(model_.num_variables()) + " joints");
  }
  if (!model_.WithinLimits(start, 1e-6)) {
    return finish(Status::kInvalidRequest, -1, "the start is outside the joint limits");
  }
  if (!checker_->has_world()) {
    return finish(Status::kNoWorld, -1,
                  "the planner has no world map: nothing to check collisions against");
  }
  if (!(options_.max_sweep > 0)) {
    return finish(Status::kInvalidRequest, -1,
                  "the collision step bound must be > 0 m (got " + Fmt(options_.max_sweep) + ")");
  }
  if (!exclusions_.empty()) {
    exclusions_.clear();
    checker_->SetWorldExclusions({});
  }
  // Boxes that ride on a robot link through their parents (a drill in the hand)
  // are part of the robot.
  checker_->ClearAttached();
  for (const auto& [name, f] : fixtures) {
    if (f.deleted || !KindOf(f).solid()) continue;
    const auto attached = AttachedLink(name, fixtures);
    if (!attached) continue;
    const int link = model_.LinkIndex(attached->first);
    if (link < 0) {
      return finish(Status::kInvalidRequest, -1,
                    "Box '" + name + "' is attached to link '" + attached->first +
                        "', which robot '" + model_.name() + "' does not have");
    }
    checker_->AttachBox(name, link, attached->second, KindOf(f).Extent(f));
  }
  // What the hand holds at the start is part of neither the obstacles nor the
  // start's collisions.
  std::set<std::string> held;
  {
    Search probe{*this, request, SearchState{fixtures, {}, {}, {}}, started, {}, {}, &fixtures};
    held = probe.HeldAt(start);
    std::vector<collision::OrientedBox> boxes;
    for (const auto& name : held) probe.Exclude(name, start, boxes);
    probe.SetExclusions(boxes);
  }
  collision::Contact contact;
  if (checker_->InCollision(start, base_, &contact)) {
    return finish(Status::kStartInCollision, -1,
                  "the start configuration is in collision (" + contact.first + " with " +
                      contact.second + ")");
  }
  Search search{*this,
                request,
                SearchState{fixtures, {}, held, {}},
                started + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(request.time_budget_s)),
                {},
                {},
                &fixtures};
  bool solved = search.Run(0, start);
  Search* answer = &search;
  std::unique_ptr<Search> around;
  if (!solved && options_.manifold_detours && search.continuation_collided && !search.TimedOut()) {
    // No plan by continuation alone, and a continuation collided: again with
    // detours on the manifold. Where continuation suffices (most requests), it
    // costs nothing and gives the plans it gave before.
    around.reset(new Search{*this,
                            request,
                            SearchState{fixtures, {}, held, {}},
                            search.deadline,
                            {},
                            {},
                            &fixtures,
                            /*detours=*/true});
    solved = around->Run(0, start);
    if (solved || around->deepest.step >= search.deepest.step) answer = around.get();
  }
  if (solved) {
    result.segments = std::move(answer->segments);
    // Each tag carries its fixture's world pose as planned, so the executor can
    // tell how far a fixture moved since (the stored fixtures, not the ones the
    // search moved along with the gripper).
    for (auto& seg : result.segments) {
      const Eigen::VectorXd& q0 = seg.waypoints.front();
      const core::LinkPoseProvider links =
          [this, &q0](const std::string& link) -> std::optional<core::Pose> {
        const int index = model_.LinkIndex(link);
        if (index < 0) return std::nullopt;
        return core::Pose::FromIsometry(model_.LinkPose(q0, index, base_.ToIsometry()));
      };
      for (auto& tag : seg.tags) {
        try {
          tag.world_pose = core::ResolveInWorld(tag.name, fixtures, links);
        } catch (const std::exception&) {
          // Left as is: the executor then checks the revision only.
        }
      }
    }
    return finish(Status::kSuccess, -1, "");
  }
  return finish(answer->deepest.status, answer->deepest.step, answer->deepest.reason);
}

}  // namespace jig::planning
