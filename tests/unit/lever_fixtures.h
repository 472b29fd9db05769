#pragma once

// The lever valve the planning and execution tests share: a GraspCylinder
// handle along world y, 12 cm from the hub on its -y side, grasped from the
// robot's side, and the Axis (world +x) that turns it 90 degrees down.

#include <Eigen/Geometry>

#include "jig/core/fixture_store.h"

namespace jig::test_fixtures {

inline core::FixtureStore LeverStore(double x = 0.95, double y = -0.3, double z = 1.0) {
  core::FixtureStore store;
  core::Author ana{"ana", 1};
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(-1, 0, 0);
  r.col(1) = Eigen::Vector3d(0, 0, 1);
  r.col(2) = Eigen::Vector3d(0, 1, 0);
  core::Pose handle{Eigen::Vector3d(x, y - 0.12, z), Eigen::Quaterniond(r)};
  store.Apply(store.PrepareCreate(ana, "GraspCylinder", "Handle", core::FrameRef::World(), handle,
                                  {{"radius", "0.015"}, {"length", "0.2"}, {"pregrasp_offset", "0.12"}}));
  core::Pose hub{Eigen::Vector3d(x, y, z), Eigen::Quaterniond::Identity()};
  store.Apply(store.PrepareCreate(ana, "Axis", "Valve", core::FrameRef::World(), hub,
                                  {{"points", "0 0.1 0; 0 0 0.1; 0 -0.1 0"},
                                   {"labels", "min:0 max:90deg goal:90deg"},
                                   {"target", "Handle"}}));
  return store;
}

}  // namespace jig::test_fixtures
