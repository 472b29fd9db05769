#pragma once

#include <jig/core/pose.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace jig::plan {

/** A fixture a segment satisfies, at the version it was planned with. */
struct FixtureTag {
  std::string name;
  std::uint32_t generation = 0;
  std::uint64_t revision = 0;
  core::Pose world_pose;  ///< the fixture's pose in the world when planned (identity if unknown)
};

/** One timed joint trajectory, one per request step. */
struct Segment {
  int step = 0;
  std::string constraint;  ///< "to" and "along" references, e.g. "along=A.b to=C.d"
  std::string controller;  ///< "joint" or "workspace_force"
  std::vector<FixtureTag> tags;
  std::vector<double> times;               ///< s from the segment start, increasing
  std::vector<Eigen::VectorXd> waypoints;  ///< full configurations
  double duration() const { return times.empty() ? 0 : times.back(); }
};

/** The outcome of a plan request. Failures are values, never exceptions. */
struct PlanResult {
  enum class Status {
    kSuccess,
    kInvalidRequest,     ///< malformed (no steps, bad start)
    kUnknownFixture,     ///< a step names a fixture that does not exist
    kUnknownConstraint,  ///< the fixture has no such constraint
    kNotAlong,           ///< the constraint cannot be used with along=
    kStartInCollision,   ///< the start configuration collides
    kUnreachable,        ///< no collision-free configuration or path found
    kTimeout,            ///< the time budget ran out
    kBusy,               ///< the planner's queue is full
    kNoWorld,            ///< the planner has no world map: nothing to check collisions against
  };
  std::string id;
  std::string operator_name;
  Status status = Status::kInvalidRequest;
  int failed_step = -1;  ///< 0-based, -1 when not step-specific
  std::string reason;
  std::vector<Segment> segments;
  std::vector<std::string> variable_names;
  double planning_time_s = 0;
  bool ok() const { return status == Status::kSuccess; }
};

const char* StatusName(PlanResult::Status status);

}  // namespace jig::plan
