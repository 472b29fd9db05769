// The DRC door: a lever handle that must be turned before the hinge moves, and
// a spring that closes the door again.
#include <gtest/gtest.h>
#include <jig/execution/simulator.h>
#include <jig/world/scene.h>

#include "execution_test_util.h"

namespace jig::execution {
namespace {

using testing::Chimp;

constexpr double kDeg = M_PI / 180;

void Simulate(SimulatedRobot& sim, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) sim.Step();
}

TEST(DoorTest, OpensOnlyOnceTheHandleIsTurnedAndItsSpringClosesIt) {
  SimulatedRobot sim(Chimp());
  // The DRC's third door (pull, spring closure); config/scenes/door.scene is the
  // first, a push door without a spring.
  sim.LoadScene(
      world::Scene::FromString("door door pose=\"1.0 0 0 0 0 180deg\" size=\"0.04 0.88 2.0\" "
                               "hinge=left spring=5 latch_turn=45deg opens=pull\n",
                               "spring_door.scene"));
  // Latched: a pull on the door does nothing.
  sim.SetExternalTorque("door", 0, 20);
  Simulate(sim, 1.0);
  EXPECT_NEAR(sim.ObjectAngle("door", 0), 0, 1e-9);
  // Turning the handle (joint 1) past the 45 degree latch frees the hinge.
  sim.SetExternalTorque("door", 1, 3);
  Simulate(sim, 2.0);
  EXPECT_GE(sim.ObjectAngle("door", 1), 45 * kDeg - 1e-6);
  EXPECT_GT(sim.ObjectAngle("door", 0), 20 * kDeg);
  // Let go of both: the hinge spring closes the door and the handle springs back.
  sim.SetExternalTorque("door", 0, 0);
  sim.SetExternalTorque("door", 1, 0);
  Simulate(sim, 20.0);
  EXPECT_LT(sim.ObjectAngle("door", 0), 2 * kDeg);
  EXPECT_LT(sim.ObjectAngle("door", 1), 45 * kDeg);
  // Closed again, it is latched: the same pull no longer opens it.
  sim.SetExternalTorque("door", 0, 20);
  Simulate(sim, 1.0);
  EXPECT_LT(sim.ObjectAngle("door", 0), 2 * kDeg);
}

// Drives the base at `speed` (m/s, +x) from `start` until its centre is `past`
// metres beyond the door's plane (x = 1.0); returns the hinge angle when the
// centre crossed the plane.
double DriveThrough(SimulatedRobot& sim, const core::Pose& start, double speed, double past) {
  sim.SetBase(start);
  sim.SetBaseVelocity(Eigen::Vector3d(speed, 0, 0));
  double at_crossing = -1;
  while (sim.ReadState().base.position.x() < 1.0 + past) {
    const double before = sim.ReadState().base.position.x();
    sim.Step();
    if (before < 1.0 && sim.ReadState().base.position.x() >= 1.0) {
      at_crossing = sim.ObjectAngle("door", 0);
    }
    if (sim.ReadState().time > 30) break;
  }
  sim.SetBaseVelocity(Eigen::Vector3d::Zero());
  return at_crossing;
}

// The push door, unlatched and pushed ajar: the base's front pushes the leaf
// open ahead of it as the robot drives through (contact: base link vs. leaf).
TEST(DoorTest, TheBaseDrivingThroughPushesAPushDoorOpen) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/door.scene"));
  sim.SetBase(core::Pose::FromXyzRpy(-2, -0.14, 0, 0, 0, 0));  // out of the way
  sim.SetExternalTorque("door", 1, 3);
  Simulate(sim, 1.0);
  sim.SetExternalTorque("door", 0, 3);
  while (sim.ObjectAngle("door", 0) < 5 * kDeg && sim.ReadState().time < 20) sim.Step();
  sim.SetExternalTorque("door", 0, 0);
  sim.SetExternalTorque("door", 1, 0);
  Simulate(sim, 2.0);
  const double ajar = sim.ObjectAngle("door", 0);
  ASSERT_GT(ajar, 1 * kDeg);
  ASSERT_LT(ajar, 30 * kDeg);
  // In line with the opening's latch side: the 0.6 m base spans y -0.44 .. 0.16.
  // When its centre crosses the plane the leaf rests on its front-left corner,
  // 0.4 m on and 0.28 m from the hinge: atan(0.4 / 0.28) = 55 deg.
  const double open = DriveThrough(sim, core::Pose::FromXyzRpy(0, -0.14, 0, 0, 0, 0), 0.4, 0.6);
  EXPECT_GT(open, 45 * kDeg);
  Simulate(sim, 5.0);  // the leaf, pushed aside at the base's speed, coasts to rest
  EXPECT_GT(sim.ObjectAngle("door", 0), 60 * kDeg);
  // Without a spring it stays where the base left it.
  const double left = sim.ObjectAngle("door", 0);
  Simulate(sim, 2.0);
  EXPECT_NEAR(sim.ObjectAngle("door", 0), left, 1 * kDeg);
}

// A pull door's leaf swings towards the robot: a base driving straight in
// with its side 0.28 m from the hinge gets past the leaf's free edge onto its
// far face only when the door is open more than acos(0.28 / 0.88) = 71 deg.
// The spring door let go at 80 deg, as the base starts 1.2 m from the plane:
// its closer brings the leaf onto the base's side, and the base holds it open
// as it passes; once the base is through, the closer shuts it.
TEST(DoorTest, TheBaseHoldsASpringDoorOpenWhileItPasses) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/door_spring.scene"));
  sim.SetBase(core::Pose::FromXyzRpy(-2, -0.14, 0, 0, 0, 0));  // out of the leaf's swing
  sim.SetExternalTorque("door", 1, 3);
  Simulate(sim, 1.0);
  sim.SetExternalTorque("door", 0, 40);
  while (sim.ObjectAngle("door", 0) < 80 * kDeg && sim.ReadState().time < 20) sim.Step();
  sim.SetExternalTorque("door", 0, 0);
  sim.SetExternalTorque("door", 1, 0);
  ASSERT_GE(sim.ObjectAngle("door", 0), 80 * kDeg);
  // Let go and left alone, the closer all but shuts it within seconds ...
  SimulatedRobot alone(sim);
  Simulate(alone, 12.0);
  EXPECT_LT(alone.ObjectAngle("door", 0), 5 * kDeg);
  // ... but the base drives in first, its sides spanning y -0.44 .. 0.16.
  const double open = DriveThrough(sim, core::Pose::FromXyzRpy(-0.2, -0.14, 0, 0, 0, 0), 0.5, 0.6);
  EXPECT_GT(open, 45 * kDeg);
  Simulate(sim, 15.0);
  EXPECT_LT(sim.ObjectAngle("door", 0), 10 * kDeg);
}

TEST(DoorTest, ExternalTorquesNeedAnExistingJoint) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/door.scene"));
  try {
    sim.SetExternalTorque("door", 2, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "task object 'door' has no joint 2 (it has 2)");
  }
  try {
    sim.SetExternalTorque("gate", 0, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "no task object named 'gate'");
  }
}

}  // namespace
}  // namespace jig::execution
