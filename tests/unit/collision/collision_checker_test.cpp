#include <gtest/gtest.h>
#include <jig/collision/collision_checker.h>
#include <jig/world/scene.h>
#include <octomap/octomap.h>
#include <support/expect_throw_message.h>
#include <support/toy_arm.h>
#include <support/urdf_text.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <string>

namespace jig::collision {
namespace {

using test::ToyUrdf;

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

TEST(CollisionCheckerTest, SweepBoundIsTheFarthestReachTimesTheJointMotion) {
  const auto model = robot::RobotModel::FromUrdfString(ToyUrdf(false), "toy");
  CollisionChecker checker(model);
  // Beyond j2: the hand's cylinder, 0.225 m out, half-diagonal hypot(0.02, 0.225).
  const double hand = 0.225 + std::hypot(0.02, 0.225);
  EXPECT_NEAR(checker.SweepBound(Q(0, 0), Q(0, 1)), hand, 1e-12);
  // Beyond j1: the hand again, 0.4 m further out.
  EXPECT_NEAR(checker.SweepBound(Q(0, 0), Q(-0.5, 0)), 0.5 * (0.4 + hand), 1e-12);
  EXPECT_NEAR(checker.SweepBound(Q(0, 0), Q(1, 1)), 0.4 + 2 * hand, 1e-12);
  // A box in the hand reaches farther.
  checker.AttachBox("tool", 2, core::Pose::FromXyzRpy(0.5, 0, 0, 0, 0, 0),
                    Eigen::Vector3d(0.1, 0.02, 0.02));
  EXPECT_NEAR(checker.SweepBound(Q(0, 0), Q(0, 1)), 0.5 + 0.5 * std::sqrt(0.0108), 1e-12);
}

TEST(CollisionCheckerTest, MotionThroughAThinPlateBetweenTwoFreeWaypointsCollides) {
  const auto model = robot::RobotModel::FromUrdfString(ToyUrdf(false), "toy");
  CollisionChecker checker(model);
  // A 1 cm plate across the hand's sweep at j1 = 0, 0.6 to 0.8 m out.
  checker.SetWorld(World("box plate pose=\"0.7 0.005 0.3 0 0 0\" size=\"0.2 0.01 0.2\"\n"));
  const Eigen::VectorXd a = Q(-0.25, 0), b = Q(0.25, 0);
  ASSERT_FALSE(checker.InCollision(a, core::Pose::Identity()));
  ASSERT_FALSE(checker.InCollision(b, core::Pose::Identity()));
  // Checking 5 cm apart steps over the plate; 1 cm apart cannot.
  EXPECT_FALSE(checker.MotionInCollision(a, b, core::Pose::Identity(), 0.5));
  Contact contact;
  double fraction = 0;
  EXPECT_TRUE(checker.MotionInCollision(a, b, core::Pose::Identity(), 0.01, &contact, &fraction));
  EXPECT_EQ(contact.first, "hand");
  EXPECT_EQ(contact.second, "world");
  EXPECT_GT(fraction, 0.4);
  EXPECT_LT(fraction, 0.6);
  EXPECT_FALSE(checker.MotionInCollision(a, Q(-0.6, 0), core::Pose::Identity(), 0.01));
  EXPECT_THROW_MESSAGE(checker.MotionInCollision(a, b, core::Pose::Identity(), 0),
                       "the step bound must be > 0 m (got 0)");
}

// The motion check skips states and shapes that provably cannot collide: on
// random motions among the valves (some free, some through the wall or the arm
// itself) it finds the same first colliding state and contact as checking every
// state at the step bound does.
TEST(CollisionCheckerTest, MotionCheckFindsWhatCheckingEveryStateFinds) {
  const std::string root = JIG_SOURCE_DIR;
  const auto model = robot::RobotModel::FromUrdfFile(root + "/config/robots/chimp.urdf");
  CollisionChecker checker(model);
  checker.SetWorld(
      world::BuildOctree(world::Scene::FromFile(root + "/config/scenes/valves.scene")));
  const core::Pose base = core::Pose::FromXyzRpy(0.1, 0, 0, 0, 0, 0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  const double step = 0.01;
  int free = 0, colliding = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(model.num_variables());
    Eigen::VectorXd b = a;
    for (int v = 0; v < a.size(); ++v) {
      a[v] = 1.5 * unit(rng);
      b[v] = a[v] + 0.4 * unit(rng);
    }
    a = model.Clamp(a);
    b = model.Clamp(b);
    const int n = std::max(1, static_cast<int>(std::ceil(checker.SweepBound(a, b) / step)));
    int first = -1;
    Contact expected;
    for (int i = 1; i <= n && first < 0; ++i) {
      if (checker.InCollision(a + (b - a) * (static_cast<double>(i) / n), base, &expected)) {
        first = i;
      }
    }
    Contact contact;
    double fraction = -1;
    const bool hit = checker.MotionInCollision(a, b, base, step, &contact, &fraction);
    ASSERT_EQ(hit, first >= 0) << "motion " << k;
    if (!hit) {
      ++free;
      continue;
    }
    ++colliding;
    EXPECT_DOUBLE_EQ(fraction, static_cast<double>(first) / n) << "motion " << k;
    EXPECT_EQ(contact.first, expected.first) << "motion " << k;
    EXPECT_EQ(contact.second, expected.second) << "motion " << k;
  }
  // Both kinds were tried.
  EXPECT_GT(free, 10);
  EXPECT_GT(colliding, 10);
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
