#pragma once

#include <jig/core/pose.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace jig::dds {

/** The simulator's truth about its task objects (topic jig/truth): the judge's, never
 * an operator's. */
struct TaskTruthView {
  bool valid = false;  ///< false until a sample arrived
  std::string robot;
  std::int64_t stamp_ns = 0;  ///< wall clock when published
  double sim_time_s = 0;
  /** One task object: true pose and joint angles (rad); a wall's cut trace (world points
   * of the bit tip inside it, in cut order). */
  struct Object {
    std::string name, kind;
    core::Pose pose;
    std::vector<double> angles;
    std::vector<Eigen::Vector3d> trace;
    /** Points of the whole trace (a received trace may lag behind by up to a second). */
    std::size_t trace_count = 0;
  };
  std::vector<Object> objects;
  /** Every object's trace holds all its points. */
  bool TracesComplete() const;
};

}  // namespace jig::dds
