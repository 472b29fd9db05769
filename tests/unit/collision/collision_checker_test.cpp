#include <gtest/gtest.h>
#include <jig/collision/collision_checker.h>
#include <jig/world/scene.h>
#include <octomap/octomap.h>
#include <support/urdf_text.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <string>

namespace jig::collision {
namespace {

// A toy arm: a base block, an arm turning about z above it, a hand pitching at
// the arm's tip. Folded back (j2 = 135 deg) the hand dips into the base.
std::string ToyUrdf(bool disable_base_hand) {
  return std::string(R"(<?xml version="1.0"?>
<robot name="toy">
  <link name="base">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.4 0.2"/></geometry></collision>
  </link>
  <link name="arm">
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.04 0.04"/></geometry></collision>
  </link>
  <link name="hand">
    <collision><origin xyz="0.225 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.45"/></geometry></collision>
  </link>
)") +
         test::JointXml("j1", "revolute", "base", "arm", "0 0 0.3", "0 0 1",
                        R"(lower="-3.1" upper="3.1" effort="10" velocity="1")") +
         test::JointXml("j2", "revolute", "arm", "hand", "0.4 0 0", "0 1 0",
                        R"(lower="-2.5" upper="2.5" effort="10" velocity="1")") +
         (disable_base_hand ? "  <disable_collisions link1=\"base\" link2=\"hand\"/>\n" : "") +
         "</robot>\n";
}

std::shared_ptr<const octomap::OcTree> World(const std::string& scene_text) {
  return world::BuildOctree(world::Scene::FromString(scene_text, "test.scene"), 0.01);
}

Eigen::VectorXd Q(double j1, double j2) { return Eigen::Vector2d(j1, j2); }

// The hand lies along world x from 0.4 to 0.85 at z = 0.3 when j1 = j2 = 0.
const char* kObstacle = "box obstacle pose=\"0.6 0 0.3 0 0 0\" size=\"0.1 0.1 0.1\"\n";

TEST(CollisionCheckerTest, ArmAgainstBoxWorld) {
  const auto model = robot::RobotModel::FromUrdfString(ToyUrdf(false), "toy");
  CollisionChecker checker(model);
  EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::Identity()));  // no world yet
  checker.SetWorld(World(kObstacle));
  Contact contact;
  EXPECT_TRUE(checker.InCollision(Q(0, 0), core::Pose::Identity(), &contact));
  EXPECT_EQ(contact.first, "hand");
  EXPECT_EQ(contact.second, "world");
  EXPECT_FALSE(checker.InCollision(Q(M_PI / 2, 0), core::Pose::Identity()));
  // The hand pointing up clears the box.
  EXPECT_FALSE(checker.InCollision(Q(0, -M_PI / 2), core::Pose::Identity()));
  // Moving the base moves the robot into the box.
  EXPECT_TRUE(
      checker.InCollision(Q(M_PI / 2, 0), core::Pose::FromXyzRpy(0, 0, 0, 0, 0, -M_PI / 2)));
  EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::FromXyzRpy(0, 0, 1.0, 0, 0, 0)));
  // Repeating a configuration gives the same answer (results of unmoved shapes are reused).
  EXPECT_TRUE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
  EXPECT_TRUE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
  checker.SetWorld(nullptr);
  EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
}

TEST(CollisionCheckerTest, SelfCollisionSkipsAllowedPairs) {
  const Eigen::VectorXd folded = Q(0, 3 * M_PI / 4);
  {
    const auto model = robot::RobotModel::FromUrdfString(ToyUrdf(false), "toy");
    CollisionChecker checker(model);
    Contact contact;
    EXPECT_TRUE(checker.InCollision(folded, core::Pose::Identity(), &contact));
    EXPECT_EQ(contact.first, "base");
    EXPECT_EQ(contact.second, "hand");
    // Arm and hand overlap at the joint all the time: adjacent links are allowed.
    EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
    EXPECT_FALSE(checker.InCollision(Q(1, -1.0), core::Pose::Identity()));
  }
  {
    const auto model = robot::RobotModel::FromUrdfString(ToyUrdf(true), "toy");
    CollisionChecker checker(model);
    EXPECT_FALSE(checker.InCollision(folded, core::Pose::Identity()));
  }
}

TEST(CollisionCheckerTest, AttachedBoxCollidesWithWorldAndNonAdjacentLinks) {
  const auto model = robot::RobotModel::FromUrdfString(ToyUrdf(true), "toy");
  CollisionChecker checker(model);
  // Just beyond the hand's tip (0.85 m).
  checker.SetWorld(World("box far pose=\"0.93 0 0.3 0 0 0\" size=\"0.06 0.1 0.1\"\n"));
  EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
  const int hand = model.RequireLink("hand");
  checker.AttachBox("tool", hand, core::Pose::FromXyzRpy(0.5, 0, 0, 0, 0, 0),
                    Eigen::Vector3d(0.1, 0.05, 0.05));
  Contact contact;
  EXPECT_TRUE(checker.InCollision(Q(0, 0), core::Pose::Identity(), &contact));
  EXPECT_EQ(contact.first, "tool");
  EXPECT_EQ(contact.second, "world");
  checker.ClearAttached();
  EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::Identity()));

  // A box around the wrist overlaps the arm (adjacent to the hand): allowed.
  checker.SetWorld(nullptr);
  checker.AttachBox("cuff", hand, core::Pose::Identity(), Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
  // Folded back, a box on the hand hits the base: base-hand is allowed for the
  // hand's own shapes, not for what it holds.
  checker.ClearAttached();
  checker.AttachBox("tool", hand, core::Pose::FromXyzRpy(0.3, 0, 0, 0, 0, 0),
                    Eigen::Vector3d(0.1, 0.05, 0.05));
  EXPECT_TRUE(checker.InCollision(Q(0, 3 * M_PI / 4), core::Pose::Identity(), &contact));
  EXPECT_EQ(contact.first, "base");
  EXPECT_EQ(contact.second, "tool");
  EXPECT_THROW(checker.AttachBox("x", 7, core::Pose::Identity(), Eigen::Vector3d(1, 1, 1)),
               std::invalid_argument);
}

TEST(CollisionCheckerTest, ExclusionsRemoveTheContact) {
  const auto model = robot::RobotModel::FromUrdfString(ToyUrdf(false), "toy");
  CollisionChecker checker(model);
  checker.SetWorld(World(kObstacle));
  ASSERT_TRUE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
  OrientedBox around;
  around.pose = core::Pose::FromXyzRpy(0.6, 0, 0.3, 0, 0, 0.3);
  around.size = Eigen::Vector3d(0.2, 0.2, 0.2);
  checker.SetWorldExclusions({around});
  EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
  // Excluding half the box leaves the other half in the way.
  OrientedBox half;
  half.pose = core::Pose::FromXyzRpy(0.55, 0, 0.3, 0, 0, 0);
  half.size = Eigen::Vector3d(0.1, 0.2, 0.2);
  checker.SetWorldExclusions({half});
  Contact contact;
  EXPECT_TRUE(checker.InCollision(Q(0, 0), core::Pose::Identity(), &contact));
  EXPECT_EQ(contact.second, "world");
  checker.SetWorldExclusions({});
  EXPECT_TRUE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
}

TEST(CollisionCheckerTest, ExclusionsCutIntoPrunedVoxels) {
  // A 0.32 m cube at 1 cm on the grid collapses into large pruned leaves.
  const auto model = robot::RobotModel::FromUrdfString(ToyUrdf(false), "toy");
  CollisionChecker checker(model);
  checker.SetWorld(World("box big pose=\"0.64 0.16 0.16 0 0 0\" size=\"0.32 0.32 0.32\"\n"));
  // The hand at z = 0.3 passes through the cube (z 0..0.32).
  ASSERT_TRUE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
  OrientedBox slot;
  slot.pose = core::Pose::FromXyzRpy(0.64, 0, 0.3, 0, 0, 0);
  slot.size = Eigen::Vector3d(0.5, 0.1, 0.1);
  checker.SetWorldExclusions({slot});
  EXPECT_FALSE(checker.InCollision(Q(0, 0), core::Pose::Identity()));
  EXPECT_TRUE(checker.InCollision(Q(0.3, 0), core::Pose::Identity()));
}

TEST(CollisionCheckerTest, ChimpInValveSceneCost) {
  const std::string root = JIG_SOURCE_DIR;
  const auto model = robot::RobotModel::FromUrdfFile(root + "/config/robots/chimp.urdf");
  CollisionChecker checker(model);
  const auto tree =
      world::BuildOctree(world::Scene::FromFile(root + "/config/scenes/valves.scene"));
  checker.SetWorld(tree);
  const Eigen::VectorXd lo = model.LowerLimits(), hi = model.UpperLimits();
  std::mt19937 rng(7);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 2000; ++i) {
    Eigen::VectorXd q(model.num_variables());
    for (int v = 0; v < q.size(); ++v) {
      const double a = std::isfinite(lo[v]) ? lo[v] : -M_PI;
      const double b = std::isfinite(hi[v]) ? hi[v] : M_PI;
      q[v] = std::uniform_real_distribution<double>(a, b)(rng);
    }
    qs.push_back(q);
  }
  EXPECT_FALSE(
      checker.InCollision(Eigen::VectorXd::Zero(model.num_variables()), core::Pose::Identity()));
  int hits = 0, world_hits = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& q : qs) {
    Contact c;
    if (checker.InCollision(q, core::Pose::Identity(), &c)) {
      ++hits;
      if (c.second == "world") ++world_hits;
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  const double us = std::chrono::duration<double, std::micro>(t1 - t0).count() / qs.size();
  // The same configurations from a base that moves a little every call: no shape's
  // world result can be reused.
  double us_uncached = 0;
  {
    const auto t2 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < qs.size(); ++i) {
      checker.InCollision(qs[i], core::Pose::FromXyzRpy(1e-9 * (i + 1), 0, 0, 0, 0, 0));
    }
    const auto t3 = std::chrono::steady_clock::now();
    us_uncached = std::chrono::duration<double, std::micro>(t3 - t2).count() / qs.size();
  }
  // Closer to the wall (base 0.35 m forward): most arm configurations reach the valves.
  int near_hits = 0, near_world = 0;
  const auto t4 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < qs.size(); ++i) {
    Contact c;
    if (checker.InCollision(qs[i], core::Pose::FromXyzRpy(0.35 + 1e-9 * i, 0, 0, 0, 0, 0), &c)) {
      ++near_hits;
      if (c.second == "world") ++near_world;
    }
  }
  const auto t5 = std::chrono::steady_clock::now();
  const double us_near = std::chrono::duration<double, std::micro>(t5 - t4).count() / qs.size();
  // Excluding the large wheel (what a valve turn does) rebuilds the filtered world once.
  OrientedBox wheel;
  wheel.pose = core::Pose::FromXyzRpy(1.15, 0, 1.05, 0, 0, 0);
  wheel.size = Eigen::Vector3d(0.3, 0.5, 0.5);
  const auto t6 = std::chrono::steady_clock::now();
  checker.SetWorldExclusions({wheel});
  const auto t7 = std::chrono::steady_clock::now();
  const double ms_exclude = std::chrono::duration<double, std::milli>(t7 - t6).count();
  size_t shapes = 0;
  for (const auto& l : model.links()) shapes += l.collision.size();
  std::cout << "chimp (" << shapes << " shapes, " << model.num_variables()
            << " variables) in valves.scene (" << world::CountOccupiedVoxels(*tree)
            << " voxels): InCollision " << us << " us a call (" << us_uncached
            << " us without reuse), " << hits << "/" << qs.size() << " random configurations in "
            << "collision (" << world_hits << " with the world); base 0.35 m closer: " << us_near
            << " us a call, " << near_hits << " in collision (" << near_world
            << " with the world); "
            << "SetWorldExclusions (one 0.3 x 0.5 x 0.5 m box) " << ms_exclude << " ms"
            << std::endl;
}

}  // namespace
}  // namespace jig::collision
