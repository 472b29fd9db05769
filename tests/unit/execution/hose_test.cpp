// The DRC hose: a hose end carried like debris until its coupling is let go of
// seated on a wye's inlet; then a thread turns it about the inlet's axis, each
// turn moving it one pitch further on, between the start and the thread's end.
#include <gtest/gtest.h>
#include <jig/execution/simulator.h>
#include <jig/world/scene.h>
#include <support/expect_throw_message.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "execution_test_util.h"

namespace jig::execution {
namespace {

using testing::Chimp;

constexpr double kDeg = M_PI / 180;

world::Scene HoseScene() {
  return world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/hose.scene");
}

void Simulate(SimulatedRobot& sim, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) sim.Step();
}

// The hose end's pose with its coupling's face at `face` in the inlet's frame
// (z into the wye), tilted by `tilt` about the inlet's x.
Eigen::Isometry3d CouplingAt(const SimulatedRobot& sim, const Eigen::Vector3d& face, double tilt) {
  const Eigen::Isometry3d inlet = sim.FindObject("wye")->TruePose();
  const double c = sim.FindObject("hose")->coupling_half_length;
  Eigen::Isometry3d pose = inlet;
  pose.translate(face);
  pose.rotate(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()));
  pose.translate(Eigen::Vector3d(0, 0, -c));
  return pose;
}

// Where the coupling's face is in the inlet's frame.
Eigen::Vector3d FaceInInlet(const SimulatedRobot& sim) {
  const TaskObject& hose = *sim.FindObject("hose");
  return sim.FindObject("wye")->TruePose().inverse() *
         (hose.HandleBody() * Eigen::Vector3d(0, 0, hose.coupling_half_length));
}

TEST(HoseTest, ACouplingLetGoOfOnTheInletSeatsAndItsThreadAdvancesItOnePitchATurn) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(HoseScene());
  sim.SetModelError("wye", Eigen::Isometry3d(Eigen::Translation3d(-0.003, 0.004, -0.003)));
  const TaskObject& hose = *sim.FindObject("hose");
  EXPECT_EQ(hose.type, TaskObject::Type::kHose);
  EXPECT_TRUE(hose.joints.empty());
  // 2 mm in front of the inlet's face, 6 mm off its axis, 3 degrees tilted.
  sim.PlaceBody("hose", CouplingAt(sim, Eigen::Vector3d(0.006, 0, -0.002), 3 * kDeg));
  sim.Step();
  ASSERT_EQ(hose.seated_on, "wye");
  ASSERT_EQ(hose.joints.size(), 1u);
  EXPECT_EQ(hose.joints[0].name, "thread");
  // On the inlet: its face on the inlet's face, its axis the inlet's.
  EXPECT_LT(FaceInInlet(sim).norm(), 1e-9);
  EXPECT_NEAR(sim.ObjectAngle("hose", 0), 0, 1e-9);
  // It stays there, gravity or not (the thread holds it).
  Simulate(sim, 1.0);
  EXPECT_LT(FaceInInlet(sim).norm(), 1e-9);
  // Turned (3 N m against 1 N m of friction), it advances one pitch a turn.
  sim.SetExternalTorque("hose", 0, 3);
  Simulate(sim, 2.0);
  const double angle = sim.ObjectAngle("hose", 0);
  EXPECT_GT(angle, 360 * kDeg);
  const double pitch = 0.0034;
  EXPECT_NEAR(FaceInInlet(sim).z(), pitch * angle / (2 * M_PI), 1e-9);
  EXPECT_NEAR(FaceInInlet(sim).head<2>().norm(), 0, 1e-9);
  // Up to the thread's end (2 cm of thread), and no further.
  Simulate(sim, 20.0);
  EXPECT_NEAR(FaceInInlet(sim).z(), 0.02, 1e-9);
  EXPECT_NEAR(sim.ObjectAngle("hose", 0), 2 * M_PI * 0.02 / pitch, 1e-9);
  // Backwards it comes off the thread no further than where it started.
  sim.SetExternalTorque("hose", 0, -3);
  Simulate(sim, 30.0);
  EXPECT_NEAR(sim.ObjectAngle("hose", 0), 0, 1e-9);
  EXPECT_LT(FaceInInlet(sim).norm(), 1e-9);
}

TEST(HoseTest, ACouplingOffTheInletTiltedOrShortOfItFallsInstead) {
  struct Case {
    const char* what;
    Eigen::Vector3d face;
    double tilt;
  };
  for (const Case& c : {Case{"2 cm off the axis", Eigen::Vector3d(0.02, 0, 0.001), 0.0},
                        Case{"12 degrees tilted", Eigen::Vector3d(0, 0, 0.001), 12 * kDeg},
                        Case{"1 cm short of the face", Eigen::Vector3d(0, 0, -0.01), 0.0},
                        Case{"past the coupling's length", Eigen::Vector3d(0, 0, 0.05), 0.0}}) {
    SimulatedRobot sim(Chimp());
    sim.LoadScene(HoseScene());
    sim.PlaceBody("hose", CouplingAt(sim, c.face, c.tilt));
    const double z0 = sim.FindObject("hose")->body_pose.translation().z();
    Simulate(sim, 0.3);
    const TaskObject& hose = *sim.FindObject("hose");
    EXPECT_EQ(hose.seated_on, "") << c.what;
    EXPECT_TRUE(hose.joints.empty()) << c.what;
    EXPECT_LT(hose.body_pose.translation().z(), z0 - 0.1) << c.what << ": it falls";
  }
}

TEST(HoseTest, OnTheReelItStaysUntilTakenAndOnlyFreeBodiesArePlaced) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(HoseScene());
  const Eigen::Isometry3d on_reel = sim.FindObject("hose")->body_pose;
  Simulate(sim, 0.5);
  EXPECT_TRUE(sim.FindObject("hose")->body_pose.isApprox(on_reel));
  EXPECT_TRUE(sim.FindObject("hose")->supported);
  EXPECT_EQ(sim.FindObject("wye")->type, TaskObject::Type::kWye);
  EXPECT_THROW_MESSAGE(sim.PlaceBody("wye", on_reel), "task object 'wye' is not a free body");
  EXPECT_THROW_MESSAGE(sim.PlaceBody("reel", on_reel), "no task object named 'reel'");
}

// A restart puts a seated coupling back on its thread, turned as far as it was.
TEST(HoseTest, ASavedSeatedCouplingIsRestoredOnItsThread) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(HoseScene());
  sim.PlaceBody("hose", CouplingAt(sim, Eigen::Vector3d(0, 0, 0.002), 0));
  sim.Step();  // it seats
  sim.SetExternalTorque("hose", 0, 3);
  Simulate(sim, 1.0);
  const double angle = sim.ObjectAngle("hose", 0);
  ASSERT_GT(angle, 0);
  const std::string saved = sim.SaveState();
  EXPECT_EQ(nlohmann::json::parse(saved)["objects"][0]["seated_on"], "wye");

  SimulatedRobot restarted(Chimp());
  restarted.LoadScene(HoseScene());
  restarted.RestoreState(saved);
  const TaskObject& hose = *restarted.FindObject("hose");
  EXPECT_EQ(hose.seated_on, "wye");
  EXPECT_DOUBLE_EQ(restarted.ObjectAngle("hose", 0), angle);
  EXPECT_TRUE(hose.HandleBody().isApprox(sim.FindObject("hose")->HandleBody(), 1e-12));
}

}  // namespace
}  // namespace jig::execution
