// Opening the DRC door with the hinge wizard: the handle turned about its latch
// Axis, then the door swung about its hinge Axis with the handle held turned,
// planned with the real OMPL, FCL and OctoMap on the door scene.
#include <gtest/gtest.h>
#include <jig/core/fixture_store.h>
#include <jig/plan/wizards.h>
#include <jig/planning/planner.h>
#include <jig/world/scene.h>
#include <support/chimp.h>

#include <cmath>
#include <string>

namespace jig::planning {
namespace {

using test::Chimp;
using test::TcpPose;
const auto Columns = core::Pose::RotationFromAxes;
constexpr double kDeg = M_PI / 180;

std::string Num(double v) { return std::to_string(v); }

struct Door {
  core::FixtureMap fixtures;
  Eigen::Vector3d hinge;  // a point on the hinge line (world), which is vertical
  double up = 1;          // +1: the door opens turning about +z, -1: about -z
};

// The swing of a hinge plan: every waypoint holds the turned handle on its
// circle about the hinge, turned with the door, from 0 to `swing` deg, within
// the joint limits. Returns the tcp's first and last positions.
std::pair<Eigen::Vector3d, Eigen::Vector3d> ExpectSwing(const plan::PlanResult& r, const Door& door,
                                                        const core::Pose& base, double swing) {
  const auto& turn = r.segments[2].waypoints;
  const auto& swing_path = r.segments[3].waypoints;
  EXPECT_LT((swing_path.front() - turn.back()).norm(), 1e-12);
  const core::Pose first = TcpPose(swing_path.front(), base);
  const Eigen::Vector3d r0 = first.position - door.hinge;
  const Eigen::Vector3d z = door.up * Eigen::Vector3d::UnitZ();
  double angle = 0;
  for (std::size_t i = 0; i < swing_path.size(); ++i) {
    const core::Pose tcp = TcpPose(swing_path[i], base);
    const Eigen::Vector3d ri = tcp.position - door.hinge;
    EXPECT_NEAR(ri.z(), r0.z(), 2e-3) << "waypoint " << i;
    EXPECT_NEAR(ri.head<2>().norm(), r0.head<2>().norm(), 2e-3) << "waypoint " << i;
    angle = std::atan2(r0.cross(ri).dot(z), r0.head<2>().dot(ri.head<2>()));
    const Eigen::Quaterniond swung(Eigen::AngleAxisd(angle, z) * first.orientation);
    EXPECT_LT(tcp.orientation.angularDistance(swung), 3e-3) << "waypoint " << i;
    EXPECT_GT(angle, -1e-3) << "waypoint " << i;
    EXPECT_TRUE(Chimp().WithinLimits(swing_path[i], 1e-6)) << "waypoint " << i;
  }
  EXPECT_NEAR(angle, swing * kDeg, 2e-3);
  return {first.position, TcpPose(swing_path.back(), base).position};
}

// The fixtures an operator places on config/scenes/door.scene's door (as the
// planning benchmark places the handle's): the GraspCylinder on the lever near
// its end, the latch Axis turning it down about the door normal through its
// root, and the hinge Axis up the hinge line, turning the same GraspCylinder.
Door DoorFixtures(const world::Scene& scene, double swing_deg) {
  const world::SceneObject& d = *scene.Find("door");
  const Eigen::Vector3d size = d.Vector("size");
  const double latch_side = d.Text("hinge") == "left" ? 1.0 : -1.0;
  const double inset = std::min(0.07, size.y() / 4);
  const double length = d.Number("handle_length");
  const Eigen::Vector3d grip(size.x() / 2 + 0.06, latch_side * (size.y() / 2 - inset),
                             d.Number("handle_height"));
  const Eigen::Vector3d toward_hinge(0, -latch_side, 0);
  test::FixtureBuilder f;
  f.Add("GraspCylinder", "Handle", core::FrameRef::World(),
        d.pose * core::Pose{grip + toward_hinge * (0.6 * length),
                            Columns(Eigen::Vector3d::UnitX(),
                                    toward_hinge.cross(Eigen::Vector3d::UnitX()), toward_hinge)},
        {{"radius", Num(d.Number("handle_radius"))},
         {"length", "0.08"},
         {"pregrasp_offset", "0.12"}});
  const Eigen::Vector3d axis = toward_hinge.cross(-Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  auto point = [](const Eigen::Vector3d& p) {
    return Num(p.x()) + " " + Num(p.y()) + " " + Num(p.z());
  };
  const double latch_deg = d.Number("latch_turn") / kDeg;
  const core::Pose latch = d.pose * core::Pose{grip, Eigen::Quaterniond::Identity()};
  f.Add("Axis", "Latch", core::FrameRef::World(), latch,
        {{"points", point(0.1 * u) + "; " + point(0.1 * w) + "; " + point(-0.1 * u)},
         {"labels", "min:0 max:" + Num(latch_deg + 15) + "deg goal:" + Num(latch_deg + 7) + "deg"},
         {"target", "Handle"}});
  // The hinge line at the panel's hinge edge; a push door hinged on the left
  // (seen from the robot) opens away from it turning about +z, a pull door
  // towards it, about -z (its points go round the other way).
  const Eigen::Vector3d hinge =
      d.pose * Eigen::Vector3d(0, -latch_side * size.y() / 2, d.Number("handle_height"));
  const bool about_up = (d.Text("opens") == "push") == (latch_side > 0);
  f.Add("Axis", "Hinge", core::FrameRef::World(), core::Pose{hinge, Eigen::Quaterniond::Identity()},
        {{"points", about_up ? "0.1 0 0; 0 0.1 0; -0.1 0 0" : "0.1 0 0; 0 -0.1 0; -0.1 0 0"},
         {"labels", "min:0 max:90deg goal:" + Num(swing_deg) + "deg"},
         {"target", "Handle"}});
  return {f.all(), hinge, about_up ? 1.0 : -1.0};
}

TEST(PlannerDoorTest, OpensTheDoorByItsHandleThenSwingsItAboutTheHinge) {
  const world::Scene scene =
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/door.scene");
  // deg: as far as the arm reaches along the handle's arc from a fixed base (the
  // door mission's base pushes it the rest of the way, driving through).
  const double swing = 5;
  const Door door = DoorFixtures(scene, swing);
  // Where config/scenarios/door/scenario puts the robot.
  const core::Pose base = core::Pose::FromXyzRpy(-0.28, -0.27, 0, 0, 0, 0);
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(scene));
  planner.SetBase(base);
  plan::PlanRequest request;
  request.id = "door";
  request.time_budget_s = 10;
  request.steps = plan::HingeSteps("Handle", "Latch", "Hinge", door.fixtures);
  // The gripper open, as the simulated robot starts and as it backs out: the
  // open fingers, beside the handle swung 6 cm, are where the voxel world still
  // has the shut leaf.
  Eigen::VectorXd start = test::Home();
  for (const char* finger : {"gripper_finger_left_joint", "gripper_finger_right_joint"}) {
    start[Chimp().VariableIndex(finger)] = 0.05;
  }
  const plan::PlanResult r = planner.Plan(request, door.fixtures, start);
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  ASSERT_EQ(r.segments.size(), 5u);
  EXPECT_EQ(r.segments[3].constraint, "along=Hinge.initial_to_goal to=Hinge.goal");
  EXPECT_EQ(r.segments[3].controller, "workspace_force");
  ASSERT_EQ(r.segments[3].tags.size(), 2u);
  EXPECT_EQ(r.segments[3].tags[0].name, "Hinge");
  EXPECT_EQ(r.segments[3].tags[1].name, "Handle");
  // The latch turn ends with the handle turned down by its goal about the door normal.
  const auto& turn = r.segments[2].waypoints;
  const core::Pose held = TcpPose(turn.front(), base), turned = TcpPose(turn.back(), base);
  EXPECT_NEAR(held.orientation.angularDistance(turned.orientation), 52 * kDeg, 2e-3);
  // The swing. (The planner checked the motions against the voxels less the
  // handle and the door it turns, which a check against the whole map here
  // would find the gripper touching.)
  const auto [first, last] = ExpectSwing(r, door, base, swing);
  // Opened away from the robot (+x): the handle 0.74 m from the hinge moves 6 cm.
  EXPECT_GT(last.x(), first.x() + 0.05);
}

// The DRC's pull doors (config/scenes/door_pull.scene; the spring door has the
// same leaf): from where config/scenarios/door_pull/scenario puts the robot,
// off to the latch side and out of the leaf's swing, the hinge wizard pulls
// the door 40 deg open towards the robot through the planner, enough for the
// base to get into the gap (the arm cannot follow the handle's arc past about
// 45 deg from there: the back-out then runs into the joint limits).
TEST(PlannerDoorTest, PullsAPullDoorFortyDegreesOpenAboutItsHinge) {
  const world::Scene scene =
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/door_pull.scene");
  const double swing = 40;
  const Door door = DoorFixtures(scene, swing);
  EXPECT_EQ(door.up, -1.0);
  const core::Pose base = core::Pose::FromXyzRpy(0, -0.6, 0, 0, 0, 0);
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(scene));
  planner.SetBase(base);
  plan::PlanRequest request;
  request.id = "pull";
  request.time_budget_s = 10;
  request.steps = plan::HingeSteps("Handle", "Latch", "Hinge", door.fixtures);
  const plan::PlanResult r = planner.Plan(request, door.fixtures, test::Home());
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  ASSERT_EQ(r.segments.size(), 5u);
  EXPECT_EQ(r.segments[3].constraint, "along=Hinge.initial_to_goal to=Hinge.goal");
  EXPECT_EQ(r.segments[3].controller, "workspace_force");
  const auto [first, last] = ExpectSwing(r, door, base, swing);
  // Towards the robot (-x): the handle, 0.81 m from the hinge, comes 0.5 m nearer.
  EXPECT_LT(last.x(), first.x() - 0.4);
}

}  // namespace
}  // namespace jig::planning
