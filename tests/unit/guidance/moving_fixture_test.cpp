// Fixtures that ride on a robot link: placed from the robot model's forward
// kinematics at the latest joint angles, they move with the link.

#include <gtest/gtest.h>
#include <jig/guidance/guide.h>
#include <jig/robot/robot_model.h>
#include <support/kind_test_util.h>
#include <support/toy_arm.h>

#include <cmath>

namespace jig::guidance {
namespace {

using core::Pose;
using core::test::MakeFixture;

// The toy arm's links at joint angles `q`, as a client makes them from a robot state.
core::LinkPoseProvider LinksAt(const robot::RobotModel& model, const Eigen::VectorXd& q) {
  return [&model, q](const std::string& link) -> std::optional<Pose> {
    const int index = model.LinkIndex(link);
    if (index < 0) return std::nullopt;
    return Pose::FromIsometry(model.LinkPose(q, index));
  };
}

class MovingFixtureTest : public ::testing::Test {
 protected:
  MovingFixtureTest() : model_(robot::RobotModel::FromUrdfString(test::ToyUrdf(), "toy")) {
    // A point 10 cm out along the hand's x, and a point riding on that one.
    core::Fixture tip = MakeFixture("Point", "Tip", {}, Pose::FromXyzRpy(0.1, 0, 0, 0, 0, 0));
    tip.parent = core::FrameRef::Link("hand");
    core::Fixture above = MakeFixture("Point", "Above", {}, Pose::FromXyzRpy(0, 0, 0.02, 0, 0, 0));
    above.parent = core::FrameRef::OfFixture("Tip");
    map_["Tip"] = tip;
    map_["Above"] = above;
    map_["Fixed"] = MakeFixture("Point", "Fixed", {}, Pose::FromXyzRpy(0.5, 0, 0.3, 0, 0, 0));
  }
  Eigen::Vector3d Expected(const Eigen::VectorXd& q, double z) const {
    return model_.LinkPose(q, model_.LinkIndex("hand")) * Eigen::Vector3d(0.1, 0, z);
  }
  robot::RobotModel model_;
  core::FixtureMap map_;
};

TEST_F(MovingFixtureTest, ALinksFixtureIsPlacedByForwardKinematics) {
  const Eigen::VectorXd q = Eigen::Vector2d(0.4, -0.3);
  const auto set = FieldSet::Compile(map_, LinksAt(model_, q));
  ASSERT_EQ(set->size(), 3u);
  EXPECT_TRUE(set->moves());
  const GuideFixture& tip = set->fixtures()[static_cast<std::size_t>(set->Find("Tip"))];
  const GuideFixture& above = set->fixtures()[static_cast<std::size_t>(set->Find("Above"))];
  const GuideFixture& fixed = set->fixtures()[static_cast<std::size_t>(set->Find("Fixed"))];
  EXPECT_EQ(tip.link, "hand");
  EXPECT_EQ(above.link, "hand");  // through its parent fixture
  EXPECT_EQ(fixed.link, "");
  EXPECT_LT((tip.feature.a - Expected(q, 0)).norm(), 1e-12);
  EXPECT_LT((above.feature.a - Expected(q, 0.02)).norm(), 1e-12);
  EXPECT_LT((tip.local.a - Eigen::Vector3d(0.1, 0, 0)).norm(), 1e-12);
}

TEST_F(MovingFixtureTest, MovedFollowsTheLinkAndTheGuideFollowsTheFeature) {
  const Eigen::VectorXd q0 = Eigen::Vector2d(0, 0);
  const auto set = FieldSet::Compile(map_, LinksAt(model_, q0));
  Guide guide;
  guide.Publish(set);
  const Eigen::VectorXd q1 = Eigen::Vector2d(0.5, 0.2);
  const Eigen::Vector3d tip1 = Expected(q1, 0);
  // The hand rests 2 mm beside where the tip will be: far from where it was.
  const Pose hand = Pose::FromXyzRpy(tip1.x(), tip1.y() + 0.002, tip1.z(), 0, 0, 0);
  guide.Tick(hand, 0, 0);
  const GuideOutput& before = guide.Tick(hand, 0, 1.0);
  const int tip = set->Find("Tip");
  EXPECT_GT(before.distance[tip], 0.05);
  EXPECT_EQ(before.snapped, -1);

  const auto moved = set->Moved(LinksAt(model_, q1));
  EXPECT_LT((set->fixtures()[static_cast<std::size_t>(tip)].feature.a - Expected(q0, 0)).norm(),
            1e-12);
  guide.Publish(moved);
  const GuideOutput& after = guide.Tick(hand, 0, 1.001);
  EXPECT_NEAR(after.distance[tip], 0.002, 1e-9);
  // The fixture was already fully active (its level is kept across the swap): it snaps.
  EXPECT_EQ(after.snapped, tip);
  EXPECT_LT((after.commanded.position - tip1).norm(), 1e-12);
  // The fixed fixture did not move.
  const int fixed = set->Find("Fixed");
  EXPECT_EQ(moved->fixtures()[static_cast<std::size_t>(fixed)].feature.a,
            set->fixtures()[static_cast<std::size_t>(fixed)].feature.a);
}

TEST_F(MovingFixtureTest, AnUnknownLinkIsSkippedAndAnUnplacedOneStaysWhereItWas) {
  core::FixtureMap map = map_;
  map["Tip"].parent = core::FrameRef::Link("wing");
  std::vector<std::string> skipped;
  const auto set = FieldSet::Compile(map, LinksAt(model_, Eigen::Vector2d(0, 0)), &skipped);
  EXPECT_EQ(set->size(), 1u);  // Tip and Above (on Tip) cannot be placed
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_NE(skipped[0].find("wing"), std::string::npos) << skipped[0];
  const auto on_hand = FieldSet::Compile(map_, LinksAt(model_, Eigen::Vector2d(0, 0)));
  const auto same =
      on_hand->Moved([](const std::string&) -> std::optional<Pose> { return std::nullopt; });
  for (std::size_t i = 0; i < same->size(); ++i) {
    EXPECT_EQ(same->fixtures()[i].feature.a, on_hand->fixtures()[i].feature.a);
  }
}

}  // namespace
}  // namespace jig::guidance
