// The camera view, the hand loop (admittance for devices without force
// feedback) and the simulated operator hand.

#include <gtest/gtest.h>
#include <jig/guidance/hand.h>
#include <support/expect_throw_message.h>
#include <support/kind_test_util.h>

#include <cmath>

namespace jig::guidance {
namespace {

using core::Pose;

TEST(CameraViewTest, LeftOnTheDeviceIsLeftOnTheScreen) {
  // Looking at the robot from its +x side, horizontally: the screen's right is
  // world +y, up is world +z, out of the screen (towards the viewer) world +x.
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d::UnitY();
  r.col(1) = Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  const CameraView view(Pose{Eigen::Vector3d(2, 0, 1), Eigen::Quaterniond(r)}, 1);
  EXPECT_TRUE(view.MotionToWorld(Eigen::Vector3d(-0.01, 0, 0))
                  .isApprox(Eigen::Vector3d(0, -0.01, 0), 1e-12));
  EXPECT_TRUE(
      view.MotionToWorld(Eigen::Vector3d(0, 0.01, 0)).isApprox(Eigen::Vector3d(0, 0, 0.01), 1e-12));
  EXPECT_TRUE(
      view.RotationToWorld(Eigen::Vector3d(0, 0, 0.1)).isApprox(Eigen::Vector3d(0.1, 0, 0), 1e-12));
  // The default view looks down: device x, y, z are the world's.
  EXPECT_TRUE(
      CameraView().MotionToWorld(Eigen::Vector3d(1, 2, 3)).isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(CameraViewTest, MotionAndForcesScaleWithTheZoom) {
  const Pose yawed = Pose::FromXyzRpy(0, 0, 2, 0, 0, M_PI / 2);
  const CameraView view(yawed, 4);
  // Zoomed in 4x: 4 cm on the device is 1 cm in the world (turned 90 degrees).
  EXPECT_TRUE(
      view.MotionToWorld(Eigen::Vector3d(0.04, 0, 0)).isApprox(Eigen::Vector3d(0, 0.01, 0), 1e-12));
  EXPECT_TRUE(view.MotionToDevice(Eigen::Vector3d(0, 0.01, 0))
                  .isApprox(Eigen::Vector3d(0.04, 0, 0), 1e-12));
  // A 1 N clue feels like 4 N, in the screen's axes.
  EXPECT_TRUE(
      view.ForceToDevice(Eigen::Vector3d(0, 1, 0)).isApprox(Eigen::Vector3d(4, 0, 0), 1e-12));
  EXPECT_TRUE(
      view.ForceToWorld(Eigen::Vector3d(4, 0, 0)).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(
      view.TorqueToDevice(Eigen::Vector3d(0, 1, 0)).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  // Rotations do not scale.
  EXPECT_TRUE(
      view.RotationToWorld(Eigen::Vector3d(0.1, 0, 0)).isApprox(Eigen::Vector3d(0, 0.1, 0), 1e-12));
}

TEST(CameraViewTest, RefusesAZoomThatIsNotPositive) {
  EXPECT_THROW_MESSAGE(CameraView(Pose(), 0), "zoom must be a number > 0 (got 0)");
  EXPECT_THROW_MESSAGE(CameraView(Pose(), -2), "zoom must be a number > 0 (got -2)");
  EXPECT_THROW_MESSAGE(CameraView(Pose(), NAN), "zoom must be a number > 0 (got nan)");
}

TEST(DeviceTest, RefusesAnUnknownDevice) {
  EXPECT_EQ(ParseDevice("sim"), DeviceKind::kSim);
  EXPECT_EQ(ParseDevice("keys"), DeviceKind::kKeys);
  EXPECT_EQ(ParseDevice("spacenav"), DeviceKind::kSpacenav);
  EXPECT_THROW_MESSAGE(ParseDevice("joystick"),
                       "unknown device 'joystick' (known: sim, keys, spacenav)");
}

// A device without force feedback that moves at a constant device velocity.
class Jog : public HandDevice {
 public:
  explicit Jog(Eigen::Vector3d velocity) : velocity_(velocity) {}
  DeviceMotion Read(double dt) override {
    DeviceMotion m;
    m.translation = velocity_ * dt;
    return m;
  }
  Eigen::Vector3d velocity_;
};

TEST(HandTest, MapsTheDeviceThroughTheCameraAndBiasesItWithTheClue) {
  Guide guide;
  Jog jog(Eigen::Vector3d(0.02, 0, 0));  // 2 cm/s to the right of the screen
  Hand hand(&jog, &guide);
  hand.SetCamera(CameraView(Pose::FromXyzRpy(0, 0, 1, 0, 0, M_PI / 2), 2));
  hand.Start(Pose::FromXyzRpy(0, 0, 0, 0, 0, 0), 0);
  for (int i = 1; i <= 1000; ++i) hand.Step(i * 1e-3);
  // One second: 1 cm along world +y (right of the screen, zoomed 2x).
  EXPECT_TRUE(hand.pose().position.isApprox(Eigen::Vector3d(0, 0.01, 0), 1e-9))
      << hand.pose().position.transpose();
  EXPECT_NEAR(hand.speed(), 0.01, 1e-6);

  // With a point fixture 1 cm below, the clue pulls the hand at admittance * F.
  core::FixtureMap map;
  map["P"] = core::test::MakeFixture("Point", "P", {}, Pose::FromXyzRpy(0, 0.01, -0.01, 0, 0, 0));
  guide.Publish(FieldSet::Compile(map));
  jog.velocity_.setZero();
  hand.Step(1.001);
  const double z0 = hand.pose().position.z();
  for (int i = 2; i <= 1000; ++i) hand.Step(1 + i * 1e-3);
  EXPECT_LT(hand.pose().position.z(), z0 - 0.001) << "the clue moved the hand towards the point";
  EXPECT_NEAR(hand.pose().position.y(), 0.01, 1e-9);
}

TEST(HandTest, HandSpeedIsBoundedByTheExecutorsSpeed) {
  Guide guide;
  Jog jog(Eigen::Vector3d(1.0, 0, 0));  // 1 m/s asked
  HandOptions options;
  options.max_speed = 0.1;
  Hand hand(&jog, &guide, options);
  hand.Start(Pose(), 0);
  for (int i = 1; i <= 100; ++i) hand.Step(i * 1e-3);
  EXPECT_NEAR(hand.pose().position.x(), 0.01, 1e-9);
}

// Runs the simulated hand towards `goal` until it settles or `limit_s` passes.
struct Placement {
  double seconds = 0;
  double error = 0;
  bool snapped = false;
};
Placement Place(Guide* guide, const Eigen::Vector3d& goal, std::uint64_t seed,
                double limit_s = 20) {
  CameraView view;
  SimHandOptions options;
  options.seed = seed;
  SimHand sim(&view, options);
  Hand hand(&sim, guide);
  hand.Start(Pose(), 0);
  sim.AimAt(goal, Eigen::Vector3d::Zero());
  Placement run;
  double t = 0;
  while (!sim.settled() && t < limit_s) {
    t += 1e-3;
    const GuideOutput& out = hand.Step(t);
    sim.See(out.commanded.position, out.snapped >= 0);
    run.error = (out.commanded.position - goal).norm();
    run.snapped = out.snapped >= 0;
  }
  run.seconds = t;
  return run;
}

TEST(SimHandTest, IsGoalDirectedButImprecise) {
  Guide guide;
  const Eigen::Vector3d goal(0.1, 0.05, 0);
  double worst = 0, total = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Placement run = Place(&guide, goal, seed);
    EXPECT_LT(run.seconds, 20);
    EXPECT_LT(run.error, 0.01) << "seed " << seed;
    worst = std::max(worst, run.error);
    total += run.error;
  }
  // Not a perfect hand: some error remains without fixtures (tremor, aiming).
  EXPECT_GT(total / 10, 0.0002);
}

TEST(SimHandTest, APointFixtureMakesItExactAndFaster) {
  const Eigen::Vector3d goal(0.1, 0.05, 0);
  core::FixtureMap map;
  map["P"] = core::test::MakeFixture("Point", "P", {}, Pose{goal, Eigen::Quaterniond::Identity()});
  double aided_time = 0, unaided_time = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Guide aided;
    aided.Publish(FieldSet::Compile(map));
    const Placement a = Place(&aided, goal, seed);
    EXPECT_TRUE(a.snapped) << seed;
    EXPECT_EQ(a.error, 0) << seed;
    Guide bare;
    const Placement u = Place(&bare, goal, seed);
    aided_time += a.seconds;
    unaided_time += u.seconds;
  }
  EXPECT_LT(aided_time, unaided_time);
}

}  // namespace
}  // namespace jig::guidance
