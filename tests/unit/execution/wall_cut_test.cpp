// The simulator's wall cut trace: the held drill's true bit tip inside a wall.
#include <gtest/gtest.h>
#include <jig/execution/executor.h>
#include <jig/execution/simulator.h>

#include <cstdio>
#include <memory>
#include <string>

#include "execution_test_util.h"

namespace jig::execution {
namespace {

using testing::Chimp;

constexpr double kBody = 0.22, kBodyZ = 0.08, kHandle = 0.12, kBit = 0.05, kThick = 0.03;

Eigen::VectorXd Reach() { return testing::ValvePlan().segments.at(0).waypoints.back(); }

// A drill whose handle centre is at the tcp of Reach() (body axes = world axes,
// so the bit points along world +x), and a wall with a cut whose robot-facing
// face is `gap` (m) beyond the bit tip.
struct Bench {
  Eigen::Vector3d tip;  // the bit tip before anything moves
  double face_x = 0;    // the wall's nominal robot-facing face
  world::Scene scene;
};

Bench MakeBench(double gap) {
  SimulatedRobot probe(Chimp());
  probe.SetConfiguration(Reach());
  const Eigen::Vector3d p = probe.tcp().position;
  Bench b;
  const Eigen::Vector3d drill = p + Eigen::Vector3d(kBody / 4, 0, kBodyZ / 2 + kHandle / 2);
  b.tip = drill + Eigen::Vector3d(kBody / 2 + kBit, 0, 0);
  b.face_x = b.tip.x() + gap;
  char text[512];
  std::snprintf(text, sizeof text,
                "drill drill pose=\"%.6f %.6f %.6f 0 0 0\" size=\"%g 0.07 %g\" handle_length=%g "
                "bit_length=%g\n"
                "wall drywall pose=\"%.6f %.6f %.6f 0 0 0\" size=\"%g 1.2 1.2\" "
                "cut=\"-0.015 -0.1 -0.1; -0.015 0.1 -0.1; -0.015 0 0.1\"\n"
                "wall plain pose=\"%.6f 0 0 0 0 0\" size=\"0.03 5 5\"\n",
                drill.x(), drill.y(), drill.z(), kBody, kBodyZ, kHandle, kBit,
                b.face_x + kThick / 2, b.tip.y(), b.tip.z(), kThick, b.face_x + kThick / 2);
  b.scene = world::Scene::FromString(text, "wall.scene");
  return b;
}

struct Rig {
  SimulatedRobot* sim = nullptr;
  std::unique_ptr<Executor> executor;
  void Run(int ticks) {
    for (int i = 0; i < ticks; ++i) executor->Tick();
  }
  const std::vector<Eigen::Vector3d>& trace() const { return sim->FindObject("drywall")->trace; }
};

Rig MakeRig(const Bench& b, const core::Pose* wall_error = nullptr) {
  auto sim = std::make_unique<SimulatedRobot>(Chimp());
  sim->LoadScene(b.scene);
  sim->SetConfiguration(Reach());
  if (wall_error != nullptr) sim->SetModelError("drywall", wall_error->ToIsometry());
  Rig r;
  r.sim = sim.get();
  r.executor = std::make_unique<Executor>(Chimp(), std::move(sim));
  return r;
}

void Grasp(Rig& r) {
  r.executor->SetGripper(true);
  r.Run(800);
  ASSERT_EQ(r.sim->grasped(), "drill");
}

TEST(WallCutTest, LoadsWallsWithACutAsTaskObjects) {
  const Bench b = MakeBench(0.01);
  SimulatedRobot sim(Chimp());
  sim.LoadScene(b.scene);
  const TaskObject* wall = sim.FindObject("drywall");
  ASSERT_NE(wall, nullptr);
  EXPECT_EQ(wall->type, TaskObject::Type::kWall);
  ASSERT_EQ(wall->cut.size(), 3u);
  EXPECT_TRUE(wall->cut[2].isApprox(Eigen::Vector3d(-0.015, 0, 0.1)));
  EXPECT_TRUE(wall->half_size.isApprox(Eigen::Vector3d(0.015, 0.6, 0.6)));
  EXPECT_EQ(sim.FindObject("plain"), nullptr);  // no cut: scenery
  const TaskObject* drill = sim.FindObject("drill");
  ASSERT_NE(drill, nullptr);
  EXPECT_TRUE((drill->body_pose * drill->bit_tip).isApprox(b.tip, 1e-5));
  // A free body on its support stays there until grasped.
  for (int i = 0; i < 500; ++i) sim.Step();
  EXPECT_TRUE((drill->body_pose * drill->bit_tip).isApprox(b.tip, 1e-5));
}

TEST(WallCutTest, HeldDrillPushedIntoTheWallRecordsATrace) {
  const Bench b = MakeBench(0.01);
  Rig r = MakeRig(b);
  Grasp(r);
  EXPECT_TRUE(r.trace().empty());
  r.executor->Teleop(Eigen::Vector3d(0.02, 0, 0));  // the tip 10 mm into the 30 mm slab
  r.Run(2000);
  r.executor->Teleop(Eigen::Vector3d(0, 0.04, 0));  // then 4 cm along the face
  r.Run(2000);
  const auto& trace = r.trace();
  ASSERT_GE(trace.size(), 15u);
  EXPECT_LE(trace.size(), 25u);  // one point per 2 mm of cut (and the last of the push in)
  const SimulatorOptions options;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    // Inside the slab, deeper than the skin.
    EXPECT_GE(trace[i].x(), b.face_x + options.cut_min_depth - 1e-9) << i;
    EXPECT_LE(trace[i].x(), b.face_x + kThick - options.cut_min_depth + 1e-9) << i;
    if (i > 0) {
      EXPECT_GE((trace[i] - trace[i - 1]).norm(), options.cut_trace_spacing - 1e-12) << i;
    }
  }
  // Along the move: from the entry point to about 4 cm to the left.
  EXPECT_NEAR(trace.back().y() - b.tip.y(), 0.04, 0.005);
  EXPECT_NEAR(trace.back().z(), b.tip.z(), 0.005);
  EXPECT_NEAR(trace.back().x(), b.face_x + 0.01, 0.003);
  // The simulator stays copyable (previews run on a copy): the trace comes along.
  const SimulatedRobot copy = *r.sim;
  EXPECT_EQ(copy.FindObject("drywall")->trace.size(), trace.size());
}

TEST(WallCutTest, NothingIsRecordedOutsideTheWallOrWhenNotHeld) {
  {
    // Held, moving in front of the wall and along it: never inside.
    Rig r = MakeRig(MakeBench(0.01));
    Grasp(r);
    r.executor->Teleop(Eigen::Vector3d(0.005, 0.03, 0));
    r.Run(2000);
    EXPECT_TRUE(r.trace().empty());
  }
  {
    // Held, only 2 mm into the face: the skin, not a cut.
    Rig r = MakeRig(MakeBench(0.01));
    Grasp(r);
    r.executor->Teleop(Eigen::Vector3d(0.012, 0, 0));
    r.Run(2000);
    r.executor->Teleop(Eigen::Vector3d(0, 0.02, 0));
    r.Run(2000);
    EXPECT_TRUE(r.trace().empty());
  }
  {
    // The drill stands with its bit deep in the wall, but nobody holds it.
    Rig r = MakeRig(MakeBench(-0.01));
    r.Run(500);
    r.executor->Teleop(Eigen::Vector3d(0, 0.03, 0));
    r.Run(2000);
    EXPECT_EQ(r.sim->grasped(), "");
    EXPECT_TRUE(r.trace().empty());
  }
}

TEST(WallCutTest, ModelErrorMovesTheWall) {
  core::Pose error;
  error.position = Eigen::Vector3d(0.02, 0, 0);  // 2 cm further away than the scene says
  const Bench b = MakeBench(0.01);
  Rig r = MakeRig(b, &error);
  const TaskObject* wall = r.sim->FindObject("drywall");
  EXPECT_NEAR(wall->TruePose().translation().x() - wall->nominal.translation().x(), 0.02, 1e-12);
  Grasp(r);
  r.executor->Teleop(
      Eigen::Vector3d(0.02, 0, 0));  // 10 mm into the nominal wall: short of the true one
  r.Run(2000);
  EXPECT_TRUE(r.trace().empty());
  r.executor->Teleop(Eigen::Vector3d(0.02, 0, 0));  // 10 mm into the true wall
  r.Run(2000);
  ASSERT_FALSE(r.trace().empty());
  for (const Eigen::Vector3d& p : r.trace()) EXPECT_GE(p.x(), b.face_x + 0.02 + 0.003 - 1e-9);
  EXPECT_THROW(r.sim->SetModelError("plain", error.ToIsometry()), std::invalid_argument);
}

}  // namespace
}  // namespace jig::execution
