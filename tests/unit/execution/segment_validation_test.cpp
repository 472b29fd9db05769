#include <gtest/gtest.h>
#include <jig/execution/segment_validation.h>
#include <jig/world/scene.h>
#include <support/toy_arm.h>

#include <chrono>
#include <cstdio>

#include "execution_test_util.h"

namespace jig::execution {
namespace {

using testing::Chimp;

const core::Author kBob{"bob", 2};

core::Pose Moved(const core::Pose& p, const Eigen::Vector3d& dp, double angle_deg) {
  core::Pose out = p;
  out.position += dp;
  out.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * M_PI / 180, Eigen::Vector3d::UnitZ())) *
      p.orientation;
  return out;
}

// The plan's approach (step 2: along Handle.approach) and turn (step 3).
const plan::Segment& Approach() { return testing::ValvePlan().segments.at(1); }
const plan::Segment& Turn() { return testing::ValvePlan().segments.at(2); }

class SegmentValidationTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(testing::ValvePlan().ok()) << testing::ValvePlan().reason; }
  SegmentValidator validator_{Chimp()};
  core::FixtureStore store_ = testing::LeverStore();
};

TEST_F(SegmentValidationTest, UnchangedFixturesPassAndTheStartIsTheRobot) {
  const plan::Segment& s = Turn();
  Eigen::VectorXd q = s.waypoints.front();
  q[0] += 0.01;
  ValidationResult r = validator_.Validate(s, store_.all(), q, core::Pose::Identity());
  ASSERT_EQ(r.status, ValidationResult::Status::kOk) << r.reason;
  EXPECT_EQ(r.segment.waypoints.size(), s.waypoints.size());
  EXPECT_DOUBLE_EQ(r.segment.waypoints.front()[0], q[0]);
  EXPECT_EQ(r.segment.waypoints.back(), s.waypoints.back());
}

TEST_F(SegmentValidationTest, RejectsSegmentWhoseFixtureWasDeleted) {
  store_.Apply(store_.PrepareDelete(kBob, "Valve"));
  const plan::Segment& s = Turn();
  ValidationResult r = validator_.Validate(s, store_.all(), s.waypoints.front(), {});
  EXPECT_EQ(r.status, ValidationResult::Status::kRefused);
  EXPECT_EQ(r.reason, "fixture 'Valve' was deleted after the plan (revision 1)");
  core::FixtureMap none;
  r = validator_.Validate(s, none, s.waypoints.front(), {});
  EXPECT_EQ(r.reason, "fixture 'Valve' was deleted after the plan (revision 1)");
}

TEST_F(SegmentValidationTest, RejectsAFixtureCreatedAgain) {
  plan::Segment s = Turn();
  for (auto& t : s.tags) t.generation += 1;
  const auto g = s.tags[0].generation;
  ValidationResult r = validator_.Validate(s, store_.all(), s.waypoints.front(), {});
  EXPECT_EQ(r.reason, "fixture 'Valve' was deleted and created again after the plan (generation " +
                          std::to_string(g) + ", now " + std::to_string(g - 1) + ")");
}

TEST_F(SegmentValidationTest, RejectsAFixtureMovedBeyondTheTolerance) {
  const core::Pose handle = store_.all().at("Handle").pose;
  store_.Apply(store_.PrepareSet(kBob, "Handle", {}, Moved(handle, {0.042, 0, 0}, 1.0)));
  store_.Apply(store_.PrepareSet(kBob, "Handle", {}, Moved(handle, {0.042, 0, 0}, 1.0)));
  ValidationResult r =
      validator_.Validate(Approach(), store_.all(), Approach().waypoints.front(), {});
  EXPECT_EQ(r.status, ValidationResult::Status::kRefused);
  EXPECT_EQ(r.reason,
            "fixture 'Handle' moved 4.2 cm / 1.0\u00b0 since revision 1 (now revision 3): beyond "
            "the 2 cm / 3\u00b0 tolerance");
  // A turn of 4 degrees is beyond it too, with a tolerance of 5 cm.
  ValidationOptions wide;
  wide.position_tolerance = 0.05;
  SegmentValidator lenient(Chimp(), wide);
  store_.Apply(store_.PrepareSet(kBob, "Handle", {}, Moved(handle, {0, 0, 0}, 4.0)));
  r = lenient.Validate(Approach(), store_.all(), Approach().waypoints.front(), {});
  EXPECT_EQ(r.reason,
            "fixture 'Handle' moved 0.0 cm / 4.0\u00b0 since revision 1 (now revision 4): beyond "
            "the 5 cm / 3\u00b0 tolerance");
}

TEST_F(SegmentValidationTest, AdjustsASegmentAlongAFixtureMovedWithinTheTolerance) {
  const core::Pose handle = store_.all().at("Handle").pose;
  const core::Pose moved = Moved(handle, {0.01, -0.005, 0.008}, 1.5);
  store_.Apply(store_.PrepareSet(kBob, "Handle", {}, moved));
  const plan::Segment& s = Approach();
  const core::Pose delta = moved * handle.Inverse();
  // Every waypoint moves with the handle: first find where the segment now starts.
  ValidationOptions loose;
  loose.start_tolerance = 10;
  ValidationResult r =
      SegmentValidator(Chimp(), loose).Validate(s, store_.all(), s.waypoints.front(), {});
  ASSERT_EQ(r.status, ValidationResult::Status::kAdjusted) << r.reason;
  ASSERT_EQ(r.moved, std::vector<std::string>{"Handle"});
  EXPECT_LT(r.max_ik_residual, 1e-4);
  for (std::size_t i = 1; i < s.waypoints.size(); ++i) {
    const core::Pose want = delta * jig::test::TcpPose(s.waypoints[i]);
    const core::Pose got = jig::test::TcpPose(r.segment.waypoints[i]);
    EXPECT_LT((want.position - got.position).norm(), 2e-4) << i;
    EXPECT_LT(want.orientation.angularDistance(got.orientation), 2e-4) << i;
    EXPECT_LT((r.segment.waypoints[i] - s.waypoints[i]).norm(), 0.2) << i;  // a small change
  }
  // From the adjusted start (where the adjusted previous segment ended) it passes.
  Eigen::VectorXd start = s.waypoints.front();
  {
    ValidationResult again = SegmentValidator(Chimp(), loose).Validate(s, store_.all(), start, {});
    start = again.segment.waypoints[1];  // close to the adjusted start
  }
  ValidationResult strict = validator_.Validate(s, store_.all(), start, {});
  EXPECT_EQ(strict.status, ValidationResult::Status::kAdjusted) << strict.reason;
  // The robot left at the old start is too far for a strict tolerance.
  ValidationOptions tight;
  tight.start_tolerance = 1e-3;
  tight.join_tolerance = 1e-3;
  ValidationResult far =
      SegmentValidator(Chimp(), tight).Validate(s, store_.all(), s.waypoints.front(), {});
  EXPECT_NE(far.reason.find("rad from the start of segment 2"), std::string::npos) << far.reason;
}

TEST_F(SegmentValidationTest, AdjustsAMotionToAFixtureFromWhereTheRobotIs) {
  const core::Pose handle = store_.all().at("Handle").pose;
  const core::Pose moved = Moved(handle, {0, 0.015, 0}, 0);
  store_.Apply(store_.PrepareSet(kBob, "Handle", {}, moved));
  const plan::Segment& s = testing::ValvePlan().segments.at(0);  // to=Handle.pregrasp
  ValidationResult r = validator_.Validate(s, store_.all(), s.waypoints.front(), {});
  ASSERT_EQ(r.status, ValidationResult::Status::kAdjusted) << r.reason;
  EXPECT_EQ(r.segment.waypoints.front(), s.waypoints.front());
  const core::Pose want = (moved * handle.Inverse()) * jig::test::TcpPose(s.waypoints.back());
  EXPECT_LT((jig::test::TcpPose(r.segment.waypoints.back()).position - want.position).norm(), 2e-4);
}

TEST_F(SegmentValidationTest, RefusesWhenTheRobotIsNotAtTheStart) {
  const plan::Segment& s = Turn();
  Eigen::VectorXd q = s.waypoints.front();
  q[3] += 0.31;
  ValidationResult r = validator_.Validate(s, store_.all(), q, {});
  EXPECT_EQ(r.reason, "the robot is 0.31 rad from the start of segment 3");
}

TEST_F(SegmentValidationTest, StartsACompliantSegmentFromTheRobotsJointsNearItsStartPose) {
  // After a compliant turn the handle springs back a few degrees in the hand: a
  // compliant segment after it (a door's swing) is solved again from the robot's
  // joints for its planned tcp poses.
  const plan::Segment& s = Turn();
  ASSERT_EQ(s.controller, "workspace_force");
  Eigen::VectorXd q = s.waypoints.front();
  const int roll = Chimp().ChainVariables(Chimp().RequireLink("gripper_tcp")).back();
  q[roll] += 0.08;  // the tcp turned 4.6 deg about its axis
  ValidationResult r = validator_.Validate(s, store_.all(), q, {});
  ASSERT_EQ(r.status, ValidationResult::Status::kAdjusted) << r.reason;
  EXPECT_EQ(r.joined.rfind("solved again from the robot's joints, 0.08 rad off its start", 0), 0u)
      << r.joined;
  ASSERT_EQ(r.segment.waypoints.size(), s.waypoints.size());
  EXPECT_EQ(r.segment.waypoints.front(), q);
  EXPECT_EQ(r.segment.times, s.times);
  for (std::size_t i = 1; i < s.waypoints.size(); ++i) {
    const core::Pose want = jig::test::TcpPose(s.waypoints[i]);
    const core::Pose got = jig::test::TcpPose(r.segment.waypoints[i]);
    EXPECT_LT((want.position - got.position).norm(), 2e-4) << i;
    EXPECT_LT(want.orientation.angularDistance(got.orientation), 2e-4) << i;
  }
  // Turned further than the compliant tolerance, it is refused.
  q[roll] += 0.1;
  EXPECT_EQ(validator_.Validate(s, store_.all(), q, {}).reason,
            "the robot is 0.18 rad from the start of segment 3");
}

TEST_F(SegmentValidationTest, JoinsAJointSegmentFromNearItsStart) {
  // After a compliant turn the arm ends off the planned end: the retract joins
  // from where the robot is with a straight joint move.
  const plan::Segment& s = testing::ValvePlan().segments.at(3);
  ASSERT_EQ(s.controller, "joint");
  Eigen::VectorXd q = s.waypoints.front();
  q[3] += 0.19;
  ValidationResult r = validator_.Validate(s, store_.all(), q, {});
  ASSERT_EQ(r.status, ValidationResult::Status::kAdjusted) << r.reason;
  EXPECT_EQ(r.joined, "joined from 0.19 rad off its start");
  ASSERT_EQ(r.segment.waypoints.size(), s.waypoints.size() + 1);
  EXPECT_EQ(r.segment.waypoints.front(), q);
  EXPECT_EQ(r.segment.waypoints[1], s.waypoints.front());
  EXPECT_EQ(r.segment.times.front(), 0.0);
  EXPECT_GT(r.segment.times[1], 0.1);
  EXPECT_NEAR(r.segment.duration() - r.segment.times[1], s.duration(), 1e-9);
  // Beyond the join tolerance it is refused, and a closed-chain segment is never joined.
  q[3] += 0.4;
  EXPECT_EQ(validator_.Validate(s, store_.all(), q, {}).reason,
            "the robot is 0.59 rad from the start of segment 4");
}

TEST_F(SegmentValidationTest, RefusesFixturesThatMovedDifferently) {
  const core::Pose handle = store_.all().at("Handle").pose;
  store_.Apply(store_.PrepareSet(kBob, "Handle", {}, Moved(handle, {0.015, 0, 0}, 0)));
  const plan::Segment& s = Turn();
  ValidationResult r = validator_.Validate(s, store_.all(), s.waypoints.front(), {});
  EXPECT_EQ(
      r.reason,
      "fixtures 'Handle' and 'Valve' moved differently (1.5 cm / 0.0\u00b0 apart): cannot adjust");
}

TEST(SegmentCollisionTest, AThinPlateBetweenTwoWaypointsRefusesTheSegment) {
  const auto toy = robot::RobotModel::FromUrdfString(test::ToyUrdf(), "toy");
  collision::CollisionChecker checker(toy);
  checker.SetWorld(world::BuildOctree(
      world::Scene::FromString("box plate pose=\"0.7 0.005 0.3 0 0 0\" size=\"0.2 0.01 0.2\"\n",
                               "plate.scene"),
      0.01));
  plan::Segment seg;
  seg.step = 2;
  seg.waypoints = {Eigen::Vector2d(-0.6, 0), Eigen::Vector2d(-0.25, 0), Eigen::Vector2d(0.25, 0)};
  seg.times = {0, 1, 2};
  EXPECT_EQ(CheckSegmentCollisions(checker, toy, seg, {}, core::Pose::Identity(), {}, 0.01),
            "segment 3 collides between waypoints 1 and 2 (hand with world at 44% of the way, "
            "checked every 1.0 cm)");
  // The plate is the object the segment grasps (a cylinder along it): its voxels
  // are not an obstacle.
  core::FixtureStore store;
  store.Apply(store.PrepareCreate(kBob, "GraspCylinder", "Plate", core::FrameRef::World(),
                                  core::Pose::FromXyzRpy(0.7, 0.005, 0.3, 0, M_PI / 2, 0),
                                  {{"radius", "0.01"}, {"length", "0.2"}}));
  seg.tags = {plan::FixtureTag{"Plate", 1, 1, store.all().at("Plate").pose}};
  EXPECT_EQ(
      CheckSegmentCollisions(checker, toy, seg, store.all(), core::Pose::Identity(), {}, 0.01), "");
}

TEST_F(SegmentValidationTest, ValidatesTenTagsQuickly) {
  // Ten fixtures, unchanged: the common case just before every segment runs.
  core::Author ana{"ana", 1};
  plan::Segment s = Turn();
  s.tags.clear();
  for (int i = 0; i < 10; ++i) {
    const std::string name = "Box" + std::to_string(i);
    store_.Apply(store_.PrepareCreate(ana, "Box", name, core::FrameRef::World(),
                                      core::Pose::FromXyzRpy(1, 0.1 * i, 1, 0, 0, 0.1 * i), {}));
  }
  for (int i = 0; i < 10; ++i) {
    const auto& f = store_.all().at("Box" + std::to_string(i));
    s.tags.push_back({f.name, f.stamp.generation, f.stamp.revision, f.pose});
  }
  const int n = 2000;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    ValidationResult r = validator_.Validate(s, store_.all(), s.waypoints.front(), {});
    ASSERT_EQ(r.status, ValidationResult::Status::kOk) << r.reason;
  }
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() /
      n;
  std::printf("validate (10 tags, no adjustment, %zu waypoints): %.1f us\n", s.waypoints.size(),
              us);
}

}  // namespace
}  // namespace jig::execution
