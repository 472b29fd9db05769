#include <jig/plan/lever_valve.h>

#include <Eigen/Geometry>

#include <jig/plan/wizards.h>

namespace jig::plan {

core::FixtureStore LeverValveStore(const Eigen::Vector3d& hub) {
  core::FixtureStore store;
  const core::Author ana{"ana", 1};
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(-1, 0, 0);
  r.col(1) = Eigen::Vector3d(0, 0, 1);
  r.col(2) = Eigen::Vector3d(0, 1, 0);
  const core::Pose handle{hub - Eigen::Vector3d(0, 0.12, 0), Eigen::Quaterniond(r)};
  store.Apply(store.PrepareCreate(ana, "GraspCylinder", "Handle", core::FrameRef::World(), handle,
                                  {{"radius", "0.015"}, {"length", "0.2"}, {"pregrasp_offset", "0.12"}}));
  const core::Pose axis{hub, Eigen::Quaterniond::Identity()};
  store.Apply(store.PrepareCreate(ana, "Axis", "Valve", core::FrameRef::World(), axis,
                                  {{"points", "0 0.1 0; 0 0 0.1; 0 -0.1 0"},
                                   {"labels", "min:0 max:90deg goal:90deg"},
                                   {"target", "Handle"}}));
  return store;
}

std::vector<PlanStep> LeverValveSteps() { return TurnSteps("Handle", "Valve", {}); }

}  // namespace jig::plan
