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
