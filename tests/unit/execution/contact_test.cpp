// Contact in the simulator: boards resting on the ground and on each other, a
// gripper pushing a door leaf about its hinge and a board along a table.
#include <gtest/gtest.h>
#include <jig/execution/contact.h>
#include <jig/execution/executor.h>
#include <jig/execution/simulator.h>
#include <jig/world/scene.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "execution_test_util.h"

namespace jig::execution {
namespace {

using testing::Chimp;
using testing::Home;

constexpr double kDeg = M_PI / 180;

void Simulate(SimulatedRobot& sim, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) sim.Step();
}

// Lowest world z of a free body's box.
double Lowest(const TaskObject& o) {
  double low = 1e9;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1 ? 1 : -1) * o.half_size.x(), (i & 2 ? 1 : -1) * o.half_size.y(),
                            (i & 4 ? 1 : -1) * o.half_size.z());
    low = std::min(low, (o.body_pose * c).z());
  }
  return low;
}

double Turned(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// How deep two free bodies overlap (0 when apart).
double Overlap(const TaskObject& a, const TaskObject& b) {
  double deepest = 0;
  for (const ContactPoint& c : ShapeContacts(BoxShape(2 * a.half_size), a.body_pose,
                                             BoxShape(2 * b.half_size), b.body_pose, 4)) {
    deepest = std::max(deepest, c.depth);
  }
  return deepest;
}

SimulatedRobot SceneRobot(const std::string& scene) {
  SimulatedRobot sim(Chimp());
  sim.SetConfiguration(Home());
  sim.LoadScene(world::Scene::FromString(scene, "contact.scene"));
  return sim;
}

TEST(ContactTest, ShapeContactsNormalPointsFromTheFirstShapeToTheSecond) {
  const robot::CollisionShape ground = BoxShape(Eigen::Vector3d(10, 10, 1));
  Eigen::Isometry3d below = Eigen::Isometry3d::Identity();
  below.translation().z() = -0.5;
  Eigen::Isometry3d board = Eigen::Isometry3d::Identity();
  board.translation().z() = 0.019;  // 1 mm into the ground
  const auto points =
      ShapeContacts(ground, below, BoxShape(Eigen::Vector3d(0.9, 0.09, 0.04)), board, 4);
  ASSERT_EQ(points.size(), 4u);
  for (const ContactPoint& c : points) {
    EXPECT_NEAR(c.normal.z(), 1, 1e-9);
    EXPECT_NEAR(c.depth, 0.001, 1e-9);
    EXPECT_NEAR(std::abs(c.point.x()), 0.45, 1e-6);
  }
  board.translation().z() = 0.021;  // 1 mm above it
  EXPECT_TRUE(
      ShapeContacts(ground, below, BoxShape(Eigen::Vector3d(0.9, 0.09, 0.04)), board, 4).empty());
}

TEST(ContactTest, BoardOnTheGroundStaysAtRestWithoutSinking) {
  SimulatedRobot sim =
      SceneRobot("debris board pose=\"0.5 -1.0 0.02 0 0 30deg\" size=\"0.9 0.09 0.04\" mass=1.8\n");
  sim.ReleaseSupport("board");
  const Eigen::Isometry3d start = sim.FindObject("board")->body_pose;
  Simulate(sim, 5.0);
  const TaskObject& b = *sim.FindObject("board");
  EXPECT_EQ(sim.contact_points(), 4);
  // Its weight compresses the four contact springs by m g / (4 k) = 0.22 mm, no more.
  EXPECT_GT(Lowest(b), -0.0005);
  EXPECT_LT(Lowest(b), -0.0001);
  EXPECT_LT((b.body_pose.translation() - start.translation()).head<2>().norm(), 1e-5);
  EXPECT_LT(Turned(b.body_pose, start), 0.01 * kDeg);
  EXPECT_LT(b.velocity.norm(), 1e-4);
  EXPECT_LT(b.angular_velocity.norm(), 1e-3);
}

TEST(ContactTest, DroppedBoardSettlesOnTheGround) {
  // Dropped from 0.3 m, tilted about both horizontal axes: it lands on a corner,
  // tips over and comes to rest flat on the ground.
  SimulatedRobot sim = SceneRobot(
      "debris board pose=\"0.5 -1.0 0.3 10deg 20deg 0\" size=\"0.9 0.09 0.04\" mass=1.8\n");
  sim.ReleaseSupport("board");
  double lowest = 1;
  for (int i = 0; i < 4000; ++i) {
    sim.Step();
    lowest = std::min(lowest, Lowest(*sim.FindObject("board")));
  }
  const TaskObject& b = *sim.FindObject("board");
  EXPECT_GT(lowest, -0.01);  // the impact compresses the springs, briefly
  EXPECT_GT(Lowest(b), -0.0005);
  EXPECT_NEAR(b.body_pose.translation().z(), 0.02, 0.001);
  // Flat: its thin axis is vertical again.
  EXPECT_GT(std::abs(b.body_pose.linear().col(2).z()), std::cos(0.5 * kDeg));
  EXPECT_LT(b.velocity.norm(), 1e-3);
  // Nothing pushed it sideways far: it lands about where it fell.
  EXPECT_LT((b.body_pose.translation() - Eigen::Vector3d(0.5, -1.0, 0.02)).head<2>().norm(), 0.25);
}

TEST(ContactTest, BoardRestsOnABoardWithoutInterpenetrating) {
  // One board flat on the ground, a second across it dropped from 5 cm.
  SimulatedRobot sim = SceneRobot(
      "debris lower pose=\"0.5 -1.0 0.02 0 0 0\" size=\"0.9 0.09 0.04\" mass=1.8\n"
      "debris upper pose=\"0.5 -1.0 0.11 0 0 90deg\" size=\"0.9 0.09 0.04\" mass=1.8\n");
  sim.ReleaseSupport("lower");
  sim.ReleaseSupport("upper");
  Simulate(sim, 3.0);
  const TaskObject& lower = *sim.FindObject("lower");
  const TaskObject& upper = *sim.FindObject("upper");
  const Eigen::Isometry3d lower_then = lower.body_pose, upper_then = upper.body_pose;
  // The upper board balances on the lower one: its centre 6 cm up, tipping it
  // would take a push, and neither sinks into the other more than a millimetre.
  EXPECT_NEAR(upper.body_pose.translation().z(), 0.06, 0.0015);
  EXPECT_NEAR(lower.body_pose.translation().z(), 0.02, 0.001);
  EXPECT_LT(Overlap(lower, upper), 0.001);
  EXPECT_GT(Lowest(lower), -0.001);
  Simulate(sim, 3.0);
  EXPECT_LT((upper.body_pose.translation() - upper_then.translation()).norm(), 1e-4);
  EXPECT_LT((lower.body_pose.translation() - lower_then.translation()).norm(), 1e-4);
  EXPECT_LT(upper.velocity.norm() + lower.velocity.norm(), 1e-3);
}

TEST(ContactTest, BoardLeaningOnABoardDoesNotCreep) {
  // One end on the ground, the other on a board lying across it: only static
  // friction keeps it from sliding down (about 5 degrees of slope).
  SimulatedRobot sim = SceneRobot(
      "debris lower pose=\"0.5 -1.0 0.02 0 0 90deg\" size=\"0.9 0.09 0.04\" mass=1.8\n"
      "debris ramp pose=\"0.85 -1.0 0.085 0 5.5deg 0\" size=\"0.9 0.09 0.04\" mass=1.8\n");
  sim.ReleaseSupport("lower");
  sim.ReleaseSupport("ramp");
  Simulate(sim, 3.0);
  const TaskObject& ramp = *sim.FindObject("ramp");
  const Eigen::Vector3d then = ramp.body_pose.translation();
  EXPECT_GT(std::abs(ramp.body_pose.linear().col(0).z()), std::sin(3 * kDeg));  // still sloping
  EXPECT_LT(Overlap(*sim.FindObject("lower"), ramp), 0.001);
  EXPECT_GT(Lowest(ramp), -0.001);
  Simulate(sim, 5.0);
  EXPECT_LT((ramp.body_pose.translation() - then).norm(), 2e-4);
}

// The farthest the gripper's contact shapes reach along `dir` (world).
double GripperReach(const SimulatedRobot& sim, const Eigen::Vector3d& dir) {
  const robot::RobotModel& m = sim.model();
  double reach = -1e9;
  for (const std::string& name : sim.options().contact.robot_links) {
    const int link = m.LinkIndex(name);
    for (const robot::CollisionShape& s : m.links()[link].collision) {
      const Eigen::Isometry3d pose =
          m.LinkPose(sim.ReadState().q, link, sim.ReadState().base.ToIsometry()) *
          s.origin.ToIsometry();
      if (s.type != robot::CollisionShape::Type::kBox) {
        reach = std::max(reach, pose.translation().dot(dir) + BoundingRadius(s));
        continue;
      }
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner((i & 1 ? 0.5 : -0.5) * s.box_size.x(),
                                     (i & 2 ? 0.5 : -0.5) * s.box_size.y(),
                                     (i & 4 ? 0.5 : -0.5) * s.box_size.z());
        reach = std::max(reach, (pose * corner).dot(dir));
      }
    }
  }
  return reach;
}

// The corners of the gripper's contact boxes (its palm), world.
std::vector<Eigen::Vector3d> PalmCorners(const SimulatedRobot& sim) {
  const robot::RobotModel& m = sim.model();
  std::vector<Eigen::Vector3d> out;
  for (const std::string& name : sim.options().contact.robot_links) {
    const int link = m.LinkIndex(name);
    for (const robot::CollisionShape& s : m.links()[link].collision) {
      const Eigen::Isometry3d pose =
          m.LinkPose(sim.ReadState().q, link, sim.ReadState().base.ToIsometry()) *
          s.origin.ToIsometry();
      for (int i = 0; i < 8; ++i) {
        out.push_back(pose * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * s.box_size.x(),
                                             (i & 2 ? 0.5 : -0.5) * s.box_size.y(),
                                             (i & 4 ? 0.5 : -0.5) * s.box_size.z()));
      }
    }
  }
  return out;
}

// A push door whose leaf faces the gripper 2 cm in front of it (world +x), the
// hinge 0.44 m to the gripper's left (+y).
std::unique_ptr<SimulatedRobot> DoorInFront(double* face_x) {
  // The door stands where the gripper reaches, over the base's footprint: here
  // only the gripper pushes it (the base pushing leaves is DoorTest's).
  SimulatorOptions options;
  options.contact.base_links.clear();
  auto sim = std::make_unique<SimulatedRobot>(Chimp(), options);
  sim->SetConfiguration(Home());
  const Eigen::Vector3d tcp = sim->tcp().position;
  *face_x = GripperReach(*sim, Eigen::Vector3d::UnitX()) + 0.02;
  char line[256];
  std::snprintf(line, sizeof line,
                "door door pose=\"%.4f %.4f 0 0 0 180deg\" size=\"0.04 0.88 %.2f\" hinge=left "
                "latch_turn=45deg opens=push\n",
                *face_x + 0.02, tcp.y(), tcp.z() + 0.6);  // taller than the arm reaches up
  sim->LoadScene(world::Scene::FromString(line, "door.scene"));
  return sim;
}

TEST(ContactTest, PushedLeafRotatesAboutItsHinge) {
  double face = 0;
  auto owned = DoorInFront(&face);
  SimulatedRobot* sim = owned.get();
  const TaskObject& door = *sim->FindObject("door");
  const Eigen::Vector3d hinge = door.Body(0) * door.joints[0].center;
  // The handle held down (a person on the other side): the latch stays free.
  sim->SetExternalTorque("door", 1, 3);
  Executor ex(Chimp(), std::move(owned));
  for (int i = 0; i < 500; ++i) ex.Tick();
  ASSERT_FALSE(door.latched);
  ASSERT_NEAR(door.joints[0].angle, 0, 1e-9);
  ex.Teleop(Eigen::Vector3d(0.15, 0, 0));
  double pushed = 0, previous = 0;
  bool monotonic = true;
  for (int i = 0; i < 4000; ++i) {
    ex.Tick();
    pushed = std::max(pushed, ex.robot().ReadState().wrist.force.norm());
    if (door.joints[0].angle < previous - 1e-4) monotonic = false;
    previous = door.joints[0].angle;
  }
  // 13 cm of push 0.44 m from the hinge turns it about 17 deg; pushed, it swings
  // on (its hinge has 0.5 N m of friction), not back.
  EXPECT_GT(door.joints[0].angle, 15 * kDeg);
  EXPECT_LT(door.joints[0].angle, 110 * kDeg);
  EXPECT_TRUE(monotonic);
  EXPECT_GT(pushed, 1.0);  // the arm felt the leaf
  // About its hinge: the hinge line has not moved, the leaf turned about it.
  EXPECT_LT((door.Body(0) * door.joints[0].center - hinge).norm(), 1e-12);
  const Eigen::Vector3d normal = door.Body(1).linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::acos(-normal.x()), door.joints[0].angle, 1e-9);
  // The palm is not inside the leaf: what it pushed moved away in front of it (the
  // panel's approach face is its x = +0.02).
  double deepest = 0;
  for (const Eigen::Vector3d& c : PalmCorners(*sim)) {
    const Eigen::Vector3d on_leaf = door.Body(1).inverse() * c;
    if (std::abs(on_leaf.y()) < 0.44) deepest = std::max(deepest, 0.02 - on_leaf.x());
  }
  EXPECT_LT(deepest, 0.005);
  (void)face;
}

// The pull door's missing step (docs/scenarios.md): after the hinge wizard has
// pulled it 40 deg open, the hand pushes the leaf's far face on past 75 deg,
// where a base driving in gets past its free edge. Here the door is placed
// about the gripper (only the gripper pushes, as in DoorInFront): 0.35 m from
// the hinge, its far face at 40 deg stands 2 cm in front of the palm (+x).
TEST(ContactTest, HandPushesAPullDoorsFarFaceFromFortyPastSeventyFiveDegrees) {
  SimulatorOptions options;
  options.contact.base_links.clear();
  auto owned = std::make_unique<SimulatedRobot>(Chimp(), options);
  SimulatedRobot* sim = owned.get();
  sim->SetConfiguration(Home());
  const Eigen::Vector3d tcp = sim->tcp().position;
  const double reach = GripperReach(*sim, Eigen::Vector3d::UnitX());
  // In the door's frame (x: its normal on the approach side, the hinge at
  // y = -0.44), a pull door's leaf at angle a runs from the hinge along
  // (sin a, cos a) and its far face looks along (-cos a, sin a). Turned by
  // `yaw`, the push direction -far(40 deg) is the world's +x.
  const double open = 40 * kDeg, yaw = 40 * kDeg, r = 0.35;
  const Eigen::Vector2d hinge(0, -0.44), along(std::sin(open), std::cos(open)),
      far(-std::cos(open), std::sin(open));
  const Eigen::Vector2d on_face = hinge + r * along + 0.02 * far;  // door frame
  const Eigen::Rotation2Dd turn(yaw);
  const Eigen::Vector2d target(reach + 0.02, tcp.y());
  const Eigen::Vector2d centre = target - turn * on_face;
  char line[256];
  std::snprintf(line, sizeof line,
                "door door pose=\"%.4f %.4f 0 0 0 %.4f\" size=\"0.04 0.88 %.2f\" hinge=left "
                "latch_turn=45deg opens=pull\n",
                centre.x(), centre.y(), yaw, tcp.z() + 0.6);
  // The leaf is pulled open with the robot out of its swing (the hinge wizard's part).
  sim->SetBase(core::Pose::FromXyzRpy(-3, 0, 0, 0, 0, 0));
  sim->LoadScene(world::Scene::FromString(line, "door.scene"));
  sim->SetExternalTorque("door", 1, 3);
  Simulate(*sim, 1.0);
  // Held at 40 deg for 3 s (a damped spring on the hinge, as the arm holds it)
  // and let go at rest: the leaf has 0.5 N m of hinge friction and no closer.
  double previous = sim->ObjectAngle("door", 0);
  for (int i = 0; i < 3000; ++i) {
    const double now = sim->ObjectAngle("door", 0);
    sim->SetExternalTorque("door", 0, 40 * (open - now) - 20 * (now - previous) / 1e-3);
    previous = now;
    sim->Step();
  }
  sim->SetExternalTorque("door", 0, 0);
  sim->SetExternalTorque("door", 1, 0);
  Simulate(*sim, 1.0);
  const double pulled = sim->ObjectAngle("door", 0);
  ASSERT_GT(pulled, 38 * kDeg);
  ASSERT_LT(pulled, 50 * kDeg);
  sim->SetBase(core::Pose::Identity());
  Executor ex(Chimp(), std::move(owned));
  double felt = 0;
  for (int push = 0; push < 3; ++push) {
    ex.Teleop(Eigen::Vector3d(0.1, 0, 0));
    for (int i = 0; i < 3000; ++i) {
      ex.Tick();
      felt = std::max(felt, ex.robot().ReadState().wrist.force.norm());
    }
  }
  const double angle = sim->ObjectAngle("door", 0);
  EXPECT_GT(felt, 1.0);  // the palm pushed the leaf
  EXPECT_GT(angle, 75 * kDeg) << "pulled to " << pulled / kDeg << " deg, pushed to " << angle / kDeg
                              << " deg";
}

TEST(ContactTest, LatchedLeafStopsTheGripper) {
  double face = 0;
  auto owned = DoorInFront(&face);
  SimulatedRobot* sim = owned.get();
  const TaskObject& door = *sim->FindObject("door");
  ExecutorOptions options;
  options.limits.max_force = 1e9;  // see how hard it pushes
  Executor ex(Chimp(), std::move(owned), options);
  for (int i = 0; i < 500; ++i) ex.Tick();
  ex.Teleop(Eigen::Vector3d(0.15, 0, 0));
  double pushed = 0;
  for (int i = 0; i < 4000; ++i) {
    ex.Tick();
    pushed = std::max(pushed, ex.robot().ReadState().wrist.force.norm());
  }
  EXPECT_TRUE(door.latched);
  EXPECT_EQ(door.joints[0].angle, 0);
  EXPECT_GT(pushed, 20.0);
  // Stopped at the leaf: the gripper's front is at most a few millimetres into it.
  EXPECT_LT(GripperReach(*sim, Eigen::Vector3d::UnitX()), face + 0.01);
  EXPECT_GT(sim->contact_points(), 0);
}

TEST(ContactTest, GripperPushesABoardAlongATable) {
  SimulatedRobot probe(Chimp());
  probe.SetConfiguration(Home());
  const Eigen::Vector3d tcp = probe.tcp().position;
  const double front = GripperReach(probe, Eigen::Vector3d::UnitX());
  Eigen::Vector3d palm = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : PalmCorners(probe)) palm += c / 8;
  // A table whose top is 2 cm below the palm's centre; a board on it, 2 cm in front
  // of the palm, lying across the push.
  const double top = palm.z() - 0.02;
  char scene[512];
  std::snprintf(scene, sizeof scene,
                "box table pose=\"%.4f %.4f %.4f 0 0 0\" size=\"1.0 1.0 %.4f\"\n"
                "debris board pose=\"%.4f %.4f %.4f 0 0 90deg\" size=\"0.5 0.09 0.04\" "
                "mass=1.0\n",
                front + 0.5, tcp.y(), top / 2, top, front + 0.02 + 0.045, tcp.y(), top + 0.02);
  auto owned = std::make_unique<SimulatedRobot>(Chimp());
  owned->SetConfiguration(Home());
  owned->LoadScene(world::Scene::FromString(scene, "table.scene"));
  owned->ReleaseSupport("board");
  SimulatedRobot* sim = owned.get();
  const TaskObject& board = *sim->FindObject("board");
  Executor ex(Chimp(), std::move(owned));
  for (int i = 0; i < 1000; ++i) ex.Tick();
  const Eigen::Vector3d rest = board.body_pose.translation();
  EXPECT_NEAR(Lowest(board), top, 0.001);  // on the table, not sunk into it
  ex.Teleop(Eigen::Vector3d(0.12, 0, 0));
  for (int i = 0; i < 4000; ++i) ex.Tick();
  const Eigen::Vector3d moved = board.body_pose.translation() - rest;
  // Pushed at least the 10 cm the gripper went past where it first touched (12 cm
  // less the 2 cm gap), and slid on a little once the gripper stopped.
  std::printf("pushed board moved %.3f m along x, %.3f m across\n", moved.x(), moved.y());
  EXPECT_GT(moved.x(), 0.07);
  EXPECT_LT(moved.x(), 0.30);
  EXPECT_NEAR(Lowest(board), top, 0.001);  // still on the table, on its face
  EXPECT_GT(std::abs(board.body_pose.linear().col(2).z()), std::cos(2 * kDeg));
}

TEST(ContactTest, ReleaseSupportNeedsAFreeBody) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/door.scene"));
  try {
    sim.ReleaseSupport("door");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "task object 'door' is not a free body");
  }
  try {
    sim.ReleaseSupport("plank");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "no task object named 'plank'");
  }
}

TEST(ContactTest, ContactCanBeSwitchedOff) {
  SimulatorOptions options;
  options.contact.enabled = false;
  SimulatedRobot sim(Chimp(), options);
  sim.LoadScene(world::Scene::FromString(
      "debris board pose=\"0.5 -1.0 0.02 0 0 0\" size=\"0.9 0.09 0.04\" mass=1.8\n", "s.scene"));
  sim.ReleaseSupport("board");
  Simulate(sim, 0.5);
  // Nothing holds it up: it falls through the ground.
  EXPECT_LT(sim.FindObject("board")->body_pose.translation().z(), -1.0);
  EXPECT_EQ(sim.contact_points(), 0);
}

}  // namespace
}  // namespace jig::execution
