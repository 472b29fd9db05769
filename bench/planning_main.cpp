// jig-bench-planning: the DRC Trials manipulation scenarios (CMU CHIMP, seeds/001)
// with their fixtures placed as the paper describes, planned by jig's planner
// and, in the same process from the same starts, by two OMPL baselines.

#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/fixture_store.h>
#include <jig/planning/planner.h>
#include <jig/world/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_util.h"

namespace jig::bench {
namespace {

constexpr const char* kDescription =
    "The DRC Trials manipulation scenarios (lever valve, large and small wheel valves\n"
    "turned 360 deg, door handle, debris pick and liftoff, drill grasp and triangular\n"
    "wall cut), a sanity scenario (a straight 15 cm line along a Vector) and one with\n"
    "an obstacle that the continuation of an along= step runs into (wheel_rod: a rod\n"
    "beside the elbow's path in the large wheel's turn, seen after the plan was made,\n"
    "from the ready posture), the others planned from N random starts, by\n"
    "jig's planner, by the same planner committing to the first IK solution of every\n"
    "goal (the commit_early ablation), on the obstacle scenario by the planner without\n"
    "detours on the manifold (the continuation_only ablation), and by baselines\n"
    "that differ from it only in how along= steps are planned: OMPL RRTConnect on a\n"
    "ProjectedStateSpace, an AtlasStateSpace and a TangentBundleStateSpace, configured\n"
    "as OMPL's constrained-planning demos configure them. One JSON line per scenario,\n"
    "then a summary line. Progress and a table on stderr. The default run takes a few\n"
    "minutes; --full runs 100 seeds of everything with 10 s baseline budgets (hours).";

constexpr const char* kFooter =
    "Times are per scenario run (the sum over its requests), over all runs: a failed\n"
    "run counts the time it took to fail.";

struct Options {
  long seeds = 20;
  long baseline_seeds = 10;
  double baseline_budget = 1;
  bool full = false;
  double budget = 5;
  std::string scenario;
  std::string root = JIG_SOURCE_DIR;
  long goal_samples = -1;  // -1: the planner's default
  double limit_avoidance = -1;
};

void AddOptions(CLI::App& app, Options& o) {
  app.footer(kFooter);
  app.add_flag("--full", o.full,
               "the full run: 100 seeds of ours and of each baseline, 10 s baseline budgets "
               "(options given explicitly win)");
  app.add_option("--seeds", o.seeds,
                 "runs of jig's planner (and of the commit_early ablation) per scenario "
                 "(default 20; 100 with --full)")
      ->check(CLI::Range(1L, 100000L))
      ->type_name("N");
  app.add_option("--baseline-seeds", o.baseline_seeds,
                 "runs of each baseline per scenario (default 10; 100 with --full)")
      ->check(CLI::Range(0L, 100000L))
      ->type_name("N");
  app.add_option("--baseline-budget", o.baseline_budget,
                 "time budget of a baseline request (default 1 s; 10 s with --full)")
      ->check(CLI::Range(0.01, 3600.0))
      ->type_name("S");
  app.add_option("--budget", o.budget, "time budget of one of our requests (default 5 s)")
      ->check(CLI::Range(0.01, 3600.0))
      ->type_name("S");
  app.add_option("--scenario", o.scenario,
                 "only this scenario (sanity_line, lever_valve, large_wheel, small_wheel, "
                 "door_handle, debris, wall_cut, wheel_rod)")
      ->type_name("NAME");
  app.add_option("--goal-samples", o.goal_samples,
                 "goal samples per free-space step (default: the planner's)")
      ->check(CLI::Range(1L, 10000L))
      ->type_name("N");
  app.add_option("--limit-avoidance", o.limit_avoidance,
                 "the planner's limit_avoidance (default: the planner's)")
      ->check(CLI::Range(0.0, 1.0))
      ->type_name("G");
  app.add_option("--root", o.root, "the source tree with config/ (default: the build's)")
      ->type_name("DIR");
  app.final_callback([&o, &app] {
    if (!o.full) return;
    if (app.count("--seeds") == 0) o.seeds = 100;
    if (app.count("--baseline-seeds") == 0) o.baseline_seeds = 100;
    if (app.count("--baseline-budget") == 0) o.baseline_budget = 10;
  });
}

using core::Pose;

// A rotation from its columns (the new frame's axes in the old one).
const auto Columns = Pose::RotationFromAxes;

Pose At(const Eigen::Vector3d& p, const Eigen::Quaterniond& r = Eigen::Quaterniond::Identity()) {
  return Pose{p, r};
}

double Param(const world::SceneObject& o, const std::string& key) { return o.Number(key); }

Eigen::Vector3d VectorOf(const world::SceneObject& o, const std::string& key) {
  return o.Vector(key);
}

std::string Num(double v) { return fmt::format("{:.6g}", v); }

// Fixtures the way an operator makes them: validated by the store.
class Fixtures {
 public:
  void Add(const std::string& kind, const std::string& name, const core::FrameRef& parent,
           const Pose& pose, const std::map<std::string, std::string>& params) {
    store_.Apply(store_.PrepareCreate(author_, kind, name, parent, pose, params));
  }
  core::FixtureMap all() const { return store_.all(); }

 private:
  core::FixtureStore store_;
  core::Author author_{"bench", 1};
};

// One planning request of a scenario: the robot at `base` in `world`.
struct Phase {
  std::string steps;
  Pose base;
  std::shared_ptr<const octomap::OcTree> world;
  // Fixtures for this phase; given the configuration the previous phase ended in
  // (a tool is attached where the hand holds it).
  std::function<core::FixtureMap(const robot::RobotModel&, const Eigen::VectorXd&, const Pose&)>
      fixtures;
  // An obstacle the world map gains only after this phase was planned (null:
  // none): the segments it runs must clear it at the planner's step bound.
  std::shared_ptr<const octomap::OcTree> seen_after = nullptr;
  // How many of the plan's segments run before the next phase (-1: all).
  int executed = -1;
  // Where a free motion to be run crosses `seen_after` (the executor checks every
  // segment against the world map before it runs and refuses one that collides),
  // the operator plans it again to the same configuration with this world map,
  // which has the obstacle. Null: a crossing fails the run.
  std::shared_ptr<const octomap::OcTree> replan_world = nullptr;
};

struct Scenario {
  std::string name;
  std::string description;
  bool valve_composite = false;  // the 4-step valve composite: the timing goal applies
  std::vector<Phase> phases;
  // An obstacle that the continuation of an along= step runs into: the
  // continuation-only ablation runs, and the obstacle goals apply.
  bool obstacle = false;
  bool obstacle_time_goal = false;  // p90 < 100 ms (the valve)
  bool ready_start = false;         // every run starts at the ready posture
};

// A phase whose fixtures do not depend on how the previous phase ended.
Phase FixedPhase(std::string steps, const Pose& base, std::shared_ptr<const octomap::OcTree> world,
                 core::FixtureMap fixtures) {
  return {std::move(steps), base, std::move(world),
          [fixtures = std::move(fixtures)](const robot::RobotModel&, const Eigen::VectorXd&,
                                           const Pose&) { return fixtures; }};
}

const char* kValveComposite =
    "Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); "
    "Plan(along=A.initial_to_goal, to=A.goal); Plan(along=G.approach, to=G.pregrasp)";

// The obstacle of the scenario that needs a detour on the manifold (scene-file
// lines): a thin upright rod beside the elbow's path in the large wheel's turn.
const char* kWheelRod = "cylinder rod pose=\"0.57 -0.05 1.17 0 0 0\" radius=0.015 length=0.1\n";

std::shared_ptr<const octomap::OcTree> World(const world::Scene& scene) {
  return world::BuildOctree(scene);
}

// Valves: frame z = rotation axis into the wall, handle plane z = 0.
// Lever: the handle along +x from the hub, stops 0..90 deg about +z.
Scenario LeverValve(const world::Scene& scene) {
  const world::SceneObject& v = *scene.Find("lever_valve");
  const double length = Param(v, "handle_length");
  const double radius = Param(v, "handle_radius");
  Fixtures f;
  // The grasp near the lever's end, the gripper coming from the robot's side (-z).
  f.Add("GraspCylinder", "G", core::FrameRef::World(),
        v.pose * At(Eigen::Vector3d(0.68 * length, 0, 0),
                    Columns(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                            Eigen::Vector3d::UnitX())),
        {{"radius", Num(radius)}, {"length", "0.12"}, {"pregrasp_offset", "0.12"}});
  f.Add("Axis", "A", core::FrameRef::World(), v.pose,
        {{"points", "0.1 0 0; 0 0.1 0; -0.1 0 0"},
         {"labels", "min:0 max:90deg goal:90deg"},
         {"target", "G"}});
  const core::FixtureMap fixtures = f.all();
  Scenario s{
      "lever_valve", "90 deg lever valve: GraspCylinder on the lever, Axis 0..90 deg", true, {}};
  s.phases.push_back(
      FixedPhase(kValveComposite,
                 Pose::FromXyzRpy(v.pose.position.x() - 1.20, v.pose.position.y(), 0, 0, 0, 0),
                 World(scene), fixtures));
  return s;
}

// Wheel valves: a GraspCylinder on a rim segment (tangent to the rim), the gripper
// coming from the robot's side, and an Axis turning it a full turn.
Scenario Wheel(const world::Scene& scene, const std::string& object, const std::string& name,
               double rim_angle) {
  const world::SceneObject& v = *scene.Find(object);
  const double r = Param(v, "radius");
  const double radius = Param(v, "handle_radius");
  const Eigen::Vector3d radial(std::cos(rim_angle), std::sin(rim_angle), 0);
  const Eigen::Vector3d tangent(-std::sin(rim_angle), std::cos(rim_angle), 0);
  Fixtures f;
  f.Add("GraspCylinder", "G", core::FrameRef::World(),
        v.pose * At(r * radial, Columns(-Eigen::Vector3d::UnitZ(), -radial, tangent)),
        {{"radius", Num(radius)}, {"length", "0.08"}, {"pregrasp_offset", "0.12"}});
  f.Add("Axis", "A", core::FrameRef::World(), v.pose,
        {{"points", "0.1 0 0; 0 0.1 0; -0.1 0 0"},
         {"labels", "min:0 max:360deg goal:360deg"},
         {"target", "G"}});
  const core::FixtureMap fixtures = f.all();
  Scenario s{name, object + " (r = " + Num(r) + " m): rim grasp, Axis 0..360 deg", true, {}};
  s.phases.push_back(
      FixedPhase(kValveComposite,
                 Pose::FromXyzRpy(v.pose.position.x() - 1.20, v.pose.position.y(), 0, 0, 0, 0),
                 World(scene), fixtures));
  return s;
}

// Door: frame at the bottom centre of the panel, x towards the robot, z up; the
// lever handle near the latch edge points towards the hinge and turns down about
// the door normal through its root (the latch turn).
Scenario DoorHandle(const world::Scene& scene) {
  const world::SceneObject& d = *scene.Find("door");
  const Eigen::Vector3d size = VectorOf(d, "size");
  const double latch_side = d.Text("hinge") == "left" ? 1.0 : -1.0;
  const double inset = std::min(0.07, size.y() / 4);
  const double length = Param(d, "handle_length");
  // As the voxel world has it (world/octree.cpp): a 6 cm standoff from the face.
  const Eigen::Vector3d grip(size.x() / 2 + 0.06, latch_side * (size.y() / 2 - inset),
                             Param(d, "handle_height"));
  const Eigen::Vector3d toward_hinge(0, -latch_side, 0);
  Fixtures f;
  f.Add("GraspCylinder", "G", core::FrameRef::World(),
        d.pose * At(grip + toward_hinge * (0.6 * length),
                    Columns(Eigen::Vector3d::UnitX(), toward_hinge.cross(Eigen::Vector3d::UnitX()),
                            toward_hinge)),
        {{"radius", Num(Param(d, "handle_radius"))},
         {"length", "0.08"},
         {"pregrasp_offset", "0.12"}});
  // Turning down: about -toward_hinge x ... the door normal (+x), right-handed so
  // that a positive turn takes the handle's free end down.
  const Eigen::Vector3d axis = toward_hinge.cross(-Eigen::Vector3d::UnitZ()).normalized();
  // The scene's latch turn is in radians.
  const double latch_deg = Param(d, "latch_turn") * 180 / M_PI;
  const std::string labels =
      "min:0 max:" + Num(latch_deg + 15) + "deg goal:" + Num(latch_deg) + "deg";
  // Three points on the plane normal to `axis`, in the order that makes it the normal.
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  auto point = [](const Eigen::Vector3d& p) {
    return Num(p.x()) + " " + Num(p.y()) + " " + Num(p.z());
  };
  f.Add("Axis", "A", core::FrameRef::World(), d.pose * At(grip),
        {{"points", point(0.1 * u) + "; " + point(0.1 * w) + "; " + point(-0.1 * u)},
         {"labels", labels},
         {"target", "G"}});
  const core::FixtureMap fixtures = f.all();
  Scenario s{
      "door_handle",
      "door lever handle: GraspCylinder on the lever, Axis latch turn " + Num(latch_deg) + " deg",
      true,
      {}};
  const Eigen::Vector3d front = d.pose * grip;
  s.phases.push_back(FixedPhase(kValveComposite,
                                Pose::FromXyzRpy(front.x() - 1.20, front.y() + 0.1, 0, 0, 0, 0),
                                World(scene), fixtures));
  return s;
}

// Sanity: a straight 15 cm line up along a Vector from wherever the gripper is,
// in free space. Every method must solve it; one that does not is misconfigured.
Scenario SanityLine() {
  Fixtures f;
  f.Add("Vector", "V", core::FrameRef::World(), Pose::Identity(),
        {{"direction", "0 0 1"}, {"distance", "0.15"}});
  const core::FixtureMap fixtures = f.all();
  Scenario s{"sanity_line", "a straight 15 cm line up along a Vector, in free space", false, {}};
  s.phases.push_back({"Plan(along=V.along, to=V.end)", Pose::Identity(), World(world::Scene{}),
                      [fixtures](const robot::RobotModel&, const Eigen::VectorXd&, const Pose&) {
                        return fixtures;
                      }});
  return s;
}

// Debris: a board leaning on the backstop, grasped across its width from its upper
// face near the top end, then lifted off straight up.
Scenario Debris(const world::Scene& scene) {
  const world::SceneObject& b = *scene.Find("board3");
  const Eigen::Vector3d size = VectorOf(b, "size");
  Fixtures f;
  f.Add("GraspCylinder", "G", core::FrameRef::World(),
        b.pose * At(Eigen::Vector3d(0.25 * size.x(), 0, 0),
                    Columns(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY(),
                            Eigen::Vector3d::UnitX())),
        {{"radius", Num(0.5 * size.z())}, {"length", "0.15"}, {"pregrasp_offset", "0.12"}});
  f.Add("Vector", "V", core::FrameRef::World(), Pose::Identity(),
        {{"direction", "0 0 1"}, {"distance", "0.15"}});
  const core::FixtureMap fixtures = f.all();
  Scenario s{"debris",
             "debris board3 (leaning on the backstop): grasp, then Vector liftoff 0.15 m up",
             false,
             {}};
  s.phases.push_back(FixedPhase(
      "Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); Plan(along=V.along, to=V.end)",
      Pose::FromXyzRpy(b.pose.position.x() - 0.78, b.pose.position.y(), 0, 0, 0, 0), World(scene),
      fixtures));
  return s;
}

// Wall: grasp the drill's handle from behind (the bit pointing at the wall), then,
// with the drill in the hand (Box = its body, RotaryCutTool = the bit, both on the
// gripper where they are in the hand) in front of the drywall, cut a triangle:
// bit tip to the first vertex, push in by the cut depth (Vector), along the three
// edges, back out, planned as one request.
Scenario WallCut(const world::Scene& scene) {
  const world::SceneObject& drill = *scene.Find("drill");
  const world::SceneObject& wall = *scene.Find("drywall");
  const Eigen::Vector3d body = VectorOf(drill, "size");
  const double hr = Param(drill, "handle_radius");
  const double hl = Param(drill, "handle_length");
  const Pose handle = drill.pose * At(Eigen::Vector3d(-body.x() / 4, 0, -body.z() / 2 - hl / 2));
  Fixtures grasp;
  // Cylinder axis up the handle; the gripper on the robot's side (-x), approaching +x.
  grasp.Add("GraspCylinder", "Drill", core::FrameRef::World(),
            handle * At(Eigen::Vector3d::Zero(),
                        Columns(-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
                                Eigen::Vector3d::UnitZ())),
            {{"radius", Num(hr)}, {"length", Num(hl * 0.7)}, {"pregrasp_offset", "0.12"}});
  const core::FixtureMap grasp_fixtures = grasp.all();
  Scenario s{"wall_cut",
             "drill grasp, then a triangular cut (3 edges of 0.3 m, 15 mm deep) as one request",
             false,
             {}};
  s.phases.push_back(
      FixedPhase("Plan(to=Drill.pregrasp); Plan(along=Drill.approach, to=Drill.grasp)",
                 Pose::FromXyzRpy(handle.position.x() - 1.15, handle.position.y(), 0, 0, 0, 0),
                 World(scene), grasp_fixtures));
  // The drill is in the hand now: the world model no longer has it on the table.
  world::Scene without = scene;
  without.objects.erase(
      std::remove_if(without.objects.begin(), without.objects.end(),
                     [](const world::SceneObject& o) { return o.name == "drill"; }),
      without.objects.end());
  const Pose body_world = drill.pose;
  const Pose bit_world = drill.pose * At(Eigen::Vector3d(body.x() / 2, 0, 0),
                                         Eigen::Quaterniond::FromTwoVectors(
                                             Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d face =
      wall.pose.position - Eigen::Vector3d(VectorOf(wall, "size").x() / 2, 0, 0);
  // Path frame on the robot-facing surface: z out of the wall, y up.
  const Pose path =
      At(face + Eigen::Vector3d(0, 0, -0.1),
         Columns(-Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX()));
  const double depth = 0.015;
  s.phases.push_back(
      {"Plan(to=Tri.start); Plan(along=Approach.along, to=Approach.end); "
       "Plan(along=Tri.segment0, to=Tri.vertex1); Plan(along=Tri.segment1, to=Tri.vertex2); "
       "Plan(along=Tri.segment2, to=Tri.vertex0); Plan(along=Approach.along, to=Approach.start)",
       Pose::FromXyzRpy(face.x() - 1.35, 0, 0, 0, 0, 0), World(without),
       [=](const robot::RobotModel& model, const Eigen::VectorXd& q, const Pose& grasp_base) {
         // Where the drill is in the hand: from the pose the grasp ended in.
         const Pose tcp = Pose::FromIsometry(
             model.LinkPose(q, model.LinkIndex("gripper_tcp"), grasp_base.ToIsometry()));
         Fixtures f;
         f.Add("Box", "DrillBody", core::FrameRef::Link("gripper_tcp"), tcp.Inverse() * body_world,
               {{"size", Num(body.x()) + " " + Num(body.y()) + " " + Num(body.z())}});
         f.Add("RotaryCutTool", "Bit", core::FrameRef::Link("gripper_tcp"),
               tcp.Inverse() * bit_world,
               {{"length", "0.05"}, {"depth", Num(depth)}, {"axis", "0 0 1"}});
         f.Add("PlanarPath", "Tri", core::FrameRef::World(), path,
               {{"points", "-0.15 -0.1 0; 0.15 -0.1 0; 0 0.16 0"},
                {"closed", "1"},
                {"subject", "fixture:Bit"}});
         f.Add("Vector", "Approach", core::FrameRef::OfFixture("Tri"), Pose::Identity(),
               {{"direction", "0 0 -1"}, {"distance", Num(depth)}, {"subject", "fixture:Bit"}});
         return f.all();
       }});
  return s;
}

// The scene with `extra` (scene-file lines) added: an obstacle for a scenario.
world::Scene With(world::Scene scene, const std::string& extra) {
  const world::Scene more = world::Scene::FromString(extra, "obstacle");
  scene.objects.insert(scene.objects.end(), more.objects.begin(), more.objects.end());
  return scene;
}

// The large wheel with a rod beside the elbow's path in the turn, seen only once
// the plan was made: the whole wheel plan from the ready posture without the rod;
// then the rod is in the world map and the segments to the grasp are checked
// against it before they run: a free motion that crosses it is refused and
// planned again to the same configuration with the rod known. The arm goes to
// the grasp, and the turn and the release are planned again from there. The
// continuation of the turn from that grasp runs into the rod; the turn must go
// around it on the manifold.
Scenario WheelRod(const world::Scene& scene) {
  Scenario s = Wheel(scene, "large_wheel", "wheel_rod", -M_PI / 2);
  s.description =
      "large wheel (360 deg) from the ready posture, a rod beside the elbow's path seen after "
      "the plan was made: a free motion to the grasp that crosses it planned again to the same "
      "configuration, the turn and release planned again from the grasp";
  const Phase whole = s.phases.front();
  const auto with_rod = World(With(scene, kWheelRod));
  Phase grasp = whole;
  grasp.seen_after = World(world::Scene::FromString(kWheelRod, "obstacle"));
  grasp.executed = 2;  // to the pregrasp, then the approach to the grasp
  grasp.replan_world = with_rod;
  Phase turn = whole;
  turn.steps =
      "Plan(along=A.initial_to_goal, to=A.goal); Plan(along=G.approach, to=G.pregrasp)";
  turn.world = with_rod;
  s.phases = {grasp, turn};
  s.valve_composite = false;
  s.obstacle = true;
  s.obstacle_time_goal = true;
  s.ready_start = true;
  return s;
}

// ---------------------------------------------------------------------------
// Runs

// "Ready": the arm folded in front of the chest, the gripper pointing forward and
// down (about 0.7 m ahead of the base at 1.3 m). Random starts perturb every arm
// joint by up to +-0.3 rad (uniform) and keep the first collision-free one.
Eigen::VectorXd Ready(const robot::RobotModel& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_variables());
  const double ready[7] = {0, -0.2, 0, 2.0, 0, 0.6, 0};
  for (int i = 0; i < 7; ++i) {
    const int v = model.VariableIndex("arm_joint_" + std::to_string(i + 1));
    if (v >= 0) q[v] = ready[i];
  }
  return model.Clamp(q);
}

Eigen::VectorXd RandomStart(const robot::RobotModel& model, planning::Planner& planner,
                            std::mt19937& rng) {
  const Eigen::VectorXd ready = Ready(model);
  std::uniform_real_distribution<double> d(-0.3, 0.3);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    Eigen::VectorXd q = ready;
    for (int v : planner.arm_variables()) q[v] += d(rng);
    q = model.Clamp(q);
    if (planner.Valid(q)) return q;
  }
  throw std::runtime_error("no collision-free start near the ready posture");
}

enum class Method { kOurs, kCommitEarly, kContinuationOnly, kProjected, kAtlas, kTangentBundle };

const char* MethodName(Method m) {
  switch (m) {
    case Method::kOurs:
      return "ours";
    case Method::kCommitEarly:
      return "commit_early";
    case Method::kContinuationOnly:
      return "continuation_only";
    case Method::kProjected:
      return "projected";
    case Method::kAtlas:
      return "atlas";
    case Method::kTangentBundle:
      return "tangent_bundle";
  }
  return "?";
}

struct RunResult {
  bool ok = false;
  double ms = 0;
  std::string failure;
  int replans = 0;  // free motions refused for an obstacle seen after them and planned again
};

struct Stats {
  int runs = 0;
  int ok = 0;
  double median_ms = 0, p90_ms = 0;
  std::map<std::string, int> failures;  // reason -> count
  int replanned = 0;  // runs with a free motion planned again for an obstacle seen after it
  double success_rate() const { return runs > 0 ? static_cast<double>(ok) / runs : 0; }
};

Stats Summarise(const std::vector<RunResult>& runs) {
  Stats s;
  std::vector<double> ms;
  for (const auto& r : runs) {
    ++s.runs;
    if (r.replans > 0) ++s.replanned;
    if (r.ok)
      ++s.ok;
    else
      ++s.failures[r.failure];
    ms.push_back(r.ms);
  }
  s.median_ms = Quantile(ms, 0.5);
  s.p90_ms = Quantile(ms, 0.9);
  return s;
}

class Runner {
 public:
  Runner(const robot::RobotModel& model, const Scenario& scenario, Method method, double budget,
         long goal_samples, double limit_avoidance)
      : model_(model), scenario_(scenario), budget_(budget) {
    planning::PlannerOptions options;
    if (goal_samples > 0) options.goal_samples = static_cast<int>(goal_samples);
    if (limit_avoidance >= 0) options.limit_avoidance = limit_avoidance;
    // The ablation: only the first IK solution of each goal. The baselines differ
    // from ours in how they plan along= steps and nothing else.
    options.commit_early = method == Method::kCommitEarly;
    // The ablation of planning on the manifold: a colliding continuation fails.
    options.manifold_detours = method != Method::kContinuationOnly;
    if (method != Method::kOurs && method != Method::kCommitEarly &&
        method != Method::kContinuationOnly) {
      options.along_method = method == Method::kProjected ? planning::AlongMethod::kProjected
                             : method == Method::kAtlas   ? planning::AlongMethod::kAtlas
                                                          : planning::AlongMethod::kTangentBundle;
    }
    options_ = options;
    for (const Phase& phase : scenario.phases) {
      auto planner = std::make_unique<planning::Planner>(model, options);
      planner->SetWorld(phase.world);
      planner->SetBase(phase.base);
      planners_.push_back(std::move(planner));
      std::unique_ptr<planning::Planner> replanner;
      if (phase.replan_world) {
        replanner = std::make_unique<planning::Planner>(model, options);
        replanner->SetWorld(phase.replan_world);
        replanner->SetBase(phase.base);
      }
      replanners_.push_back(std::move(replanner));
    }
  }

  // Run `seed`: the start from the seed (the same for every method), IK seeds too.
  RunResult Run(std::uint32_t seed) {
    std::mt19937 start_rng(seed * 7919u + 17u);
    Eigen::VectorXd q =
        scenario_.ready_start ? Ready(model_) : RandomStart(model_, *planners_[0], start_rng);
    RunResult out;
    out.ok = true;
    Pose previous_base = scenario_.phases[0].base;
    for (std::size_t i = 0; i < scenario_.phases.size(); ++i) {
      const Phase& phase = scenario_.phases[i];
      planning::Planner& planner = *planners_[i];
      planner.SetSeed(seed);
      plan::PlanRequest request;
      request.id = scenario_.name + "-" + std::to_string(seed) + "-" + std::to_string(i);
      request.time_budget_s = budget_;
      request.steps = plan::ParsePlanSteps(phase.steps);
      request.start = q;
      const core::FixtureMap fixtures = phase.fixtures(model_, q, previous_base);
      plan::PlanResult r = planner.Plan(request, fixtures, q);
      out.ms += 1e3 * r.planning_time_s;
      if (!r.ok()) {
        out.ok = false;
        out.failure = "request " + std::to_string(i + 1) + ": " + plan::StatusName(r.status) +
                      ": " + r.reason;
        return out;
      }
      const std::size_t executed =
          phase.executed < 0 ? r.segments.size()
                             : std::min(r.segments.size(), static_cast<std::size_t>(phase.executed));
      for (std::size_t k = 0; phase.seen_after && k < executed; ++k) {
        plan::Segment& seg = r.segments[k];
        if (ClearOf(phase.seen_after, phase.base, seg)) continue;
        const bool free_motion = seg.constraint.rfind("to=", 0) == 0;
        if (!replanners_[i] || !free_motion) {
          out.ok = false;
          out.failure = "request " + std::to_string(i + 1) + ": its " + seg.constraint +
                        " crosses the obstacle seen after it";
          return out;
        }
        // Refused before it runs; planned again to the same configuration with the
        // obstacle in the world map.
        ++out.replans;
        replanners_[i]->SetSeed(seed);
        const plan::PlanResult again = replanners_[i]->PlanMotion(
            seg.waypoints.front(), seg.waypoints.back(), budget_);
        out.ms += 1e3 * again.planning_time_s;
        if (!again.ok()) {
          out.ok = false;
          out.failure = "request " + std::to_string(i + 1) + ": its " + seg.constraint +
                        " crosses the obstacle seen after it, and planned again: " +
                        plan::StatusName(again.status) + ": " + again.reason;
          return out;
        }
        seg.waypoints = again.segments[0].waypoints;
        seg.times = again.segments[0].times;
      }
      q = r.segments[executed - 1].waypoints.back();
      previous_base = phase.base;
    }
    return out;
  }

 private:
  // Every motion of `seg` clear of `obstacle` at the planner's step bound.
  bool ClearOf(std::shared_ptr<const octomap::OcTree> obstacle, const Pose& base,
               const plan::Segment& seg) const {
    planning::Planner check(model_, options_);
    check.SetWorld(std::move(obstacle));
    check.SetBase(base);
    for (std::size_t k = 1; k < seg.waypoints.size(); ++k) {
      if (!check.ValidMotion(seg.waypoints[k - 1], seg.waypoints[k])) return false;
    }
    return true;
  }

  const robot::RobotModel& model_;
  const Scenario& scenario_;
  double budget_;
  planning::PlannerOptions options_;
  std::vector<std::unique_ptr<planning::Planner>> planners_;
  std::vector<std::unique_ptr<planning::Planner>> replanners_;  // per phase; null: none
};

nlohmann::ordered_json StatsJson(const Stats& s) {
  nlohmann::ordered_json failures = nlohmann::ordered_json::array();
  for (const auto& [reason, count] : s.failures) {
    failures.push_back({{"count", count}, {"reason", reason}});
  }
  return {{"runs", s.runs},
          {"success_rate", s.success_rate()},
          {"median_ms", s.median_ms},
          {"p90_ms", s.p90_ms},
          {"replanned_runs", s.replanned},
          {"failures", failures}};
}

int Main(const Options& options) {
  const robot::RobotModel model =
      robot::RobotModel::FromUrdfFile(options.root + "/config/robots/chimp.urdf");
  auto scene = [&](const std::string& name) {
    return world::Scene::FromFile(options.root + "/config/scenes/" + name + ".scene");
  };
  const world::Scene valves = scene("valves"), door = scene("door"), debris = scene("debris"),
                     wall = scene("wall");
  std::vector<Scenario> scenarios;
  scenarios.push_back(SanityLine());
  scenarios.push_back(LeverValve(valves));
  scenarios.push_back(Wheel(valves, "large_wheel", "large_wheel", -M_PI / 2));
  scenarios.push_back(Wheel(valves, "small_wheel", "small_wheel", -M_PI / 2));
  scenarios.push_back(DoorHandle(door));
  scenarios.push_back(Debris(debris));
  scenarios.push_back(WallCut(wall));
  scenarios.push_back(WheelRod(valves));
  if (!options.scenario.empty()) {
    scenarios.erase(std::remove_if(scenarios.begin(), scenarios.end(),
                                   [&](const Scenario& s) { return s.name != options.scenario; }),
                    scenarios.end());
    if (scenarios.empty())
      throw std::invalid_argument("no scenario '" + options.scenario + "' (see --help)");
  }
  std::cerr << "jig-bench-planning: " << options.seeds << " seeds (ours and commit_early), "
            << options.baseline_seeds << " seeds per baseline, budget " << options.budget
            << " s (ours), " << options.baseline_budget << " s (baselines) per request\n";

  bool all_pass = true;
  nlohmann::ordered_json verdicts = nlohmann::ordered_json::array();
  nlohmann::ordered_json per_scenario = nlohmann::ordered_json::object();
  double commit_early_sum = 0;
  // Over the obstacle scenarios: ours, and the continuation alone.
  double obstacle_sum = 0, continuation_only_sum = 0;
  int obstacle_scenarios = 0;
  std::string table =
      "scenario      ours: ok%  med ms   p90 ms | early: ok%  med ms | projected: ok%  med ms | "
      "atlas: ok%  med   p90 | tangent: ok%  med   p90 | speedup p90  med/proj\n";
  for (const Scenario& scenario : scenarios) {
    std::map<Method, Stats> stats;
    std::vector<Method> methods{Method::kOurs, Method::kCommitEarly};
    if (scenario.obstacle) methods.push_back(Method::kContinuationOnly);
    for (Method m : {Method::kAtlas, Method::kTangentBundle, Method::kProjected}) {
      methods.push_back(m);
    }
    for (Method m : methods) {
      const bool ours_kind =
          m == Method::kOurs || m == Method::kCommitEarly || m == Method::kContinuationOnly;
      const long n = ours_kind ? options.seeds : options.baseline_seeds;
      const double budget = ours_kind ? options.budget : options.baseline_budget;
      Runner runner(model, scenario, m, budget, options.goal_samples, options.limit_avoidance);
      std::vector<RunResult> runs;
      for (long i = 0; i < n; ++i) {
        runs.push_back(runner.Run(static_cast<std::uint32_t>(i + 1)));
        if ((i + 1) % 10 == 0 || i + 1 == n) {
          std::cerr << "  " << scenario.name << " " << MethodName(m) << ": " << (i + 1) << "/" << n
                    << " runs\r" << std::flush;
        }
      }
      stats[m] = Summarise(runs);
      std::cerr << "  " << scenario.name << " " << MethodName(m) << ": " << stats[m].ok << "/"
                << stats[m].runs << " ok, median " << Num(stats[m].median_ms) << " ms, p90 "
                << Num(stats[m].p90_ms) << " ms"
                << (stats[m].replanned > 0
                        ? ", " + std::to_string(stats[m].replanned) + " planned again"
                        : std::string())
                << "\n";
      for (const auto& [reason, count] : stats[m].failures) {
        std::cerr << "      " << count << "x " << reason << "\n";
      }
    }
    const Stats& ours = stats[Method::kOurs];
    const Stats& atlas = stats[Method::kAtlas];
    const Stats& tangent = stats[Method::kTangentBundle];
    const Stats& projected = stats[Method::kProjected];
    const Stats& early = stats[Method::kCommitEarly];
    const Stats& continuation_only = stats[Method::kContinuationOnly];
    // The better of (b): higher success, then lower p90.
    const bool atlas_better =
        atlas.success_rate() > tangent.success_rate() ||
        (atlas.success_rate() == tangent.success_rate() && atlas.p90_ms <= tangent.p90_ms);
    const Stats& b = atlas_better ? atlas : tangent;
    const double speedup = ours.p90_ms > 0 ? b.p90_ms / ours.p90_ms : 0;
    const double vs_projected = ours.median_ms > 0 ? projected.median_ms / ours.median_ms : 0;
    const bool pass_success = ours.success_rate() >= 0.99;
    const bool pass_time = !scenario.valve_composite || (ours.median_ms < 30 && ours.p90_ms < 100);
    // The baselines' configuration check: Projected must solve the sanity line
    // and the debris liftoff (straight lines); where it does not, say why.
    const bool projected_check = scenario.name == "sanity_line" || scenario.name == "debris";
    const bool pass_projected =
        !projected_check || options.baseline_seeds == 0 || projected.success_rate() >= 0.9;
    std::string projected_note;
    if (!pass_projected) {
      int most = 0;
      for (const auto& [reason, count] : projected.failures) {
        if (count > most) {
          most = count;
          projected_note = fmt::format("{} of {} runs: {}", count, projected.runs, reason);
        }
      }
    }
    // Around obstacles on the manifold: every run, and the valve within 100 ms at p90.
    const bool pass_obstacle = !scenario.obstacle || ours.success_rate() >= 0.99;
    const bool pass_obstacle_time = !scenario.obstacle_time_goal || ours.p90_ms < 100;
    const bool pass =
        pass_success && pass_time && pass_projected && pass_obstacle && pass_obstacle_time;
    all_pass = all_pass && pass;

    const nlohmann::ordered_json goals = {{"success_ge_99pct", pass_success},
                                          {"time_goal_applies", scenario.valve_composite},
                                          {"median_lt_30ms_p90_lt_100ms", pass_time},
                                          {"projected_check_applies", projected_check},
                                          {"projected_ge_90pct", pass_projected},
                                          {"obstacle_goal_applies", scenario.obstacle},
                                          {"obstacle_success_ge_99pct", pass_obstacle},
                                          {"obstacle_p90_lt_100ms", pass_obstacle_time},
                                          {"pass", pass}};
    nlohmann::ordered_json line = {{"scenario", scenario.name},
                                   {"description", scenario.description},
                                   {"success_rate", ours.success_rate()},
                                   {"median_ms", ours.median_ms},
                                   {"p90_ms", ours.p90_ms},
                                   {"baseline_method", atlas_better ? "atlas" : "tangent_bundle"},
                                   {"baseline_success_rate", b.success_rate()},
                                   {"baseline_median_ms", b.median_ms},
                                   {"baseline_p90_ms", b.p90_ms},
                                   {"projected_success_rate", projected.success_rate()},
                                   {"projected_median_ms", projected.median_ms},
                                   {"projected_p90_ms", projected.p90_ms},
                                   {"projected_note", projected_note},
                                   {"commit_early_success_rate", early.success_rate()},
                                   {"commit_early_median_ms", early.median_ms},
                                   {"commit_early_p90_ms", early.p90_ms},
                                   {"speedup", speedup},
                                   {"median_speedup_vs_projected", vs_projected},
                                   {"seeds", options.seeds},
                                   {"baseline_seeds", options.baseline_seeds},
                                   {"baseline_budget_s", options.baseline_budget},
                                   {"ours", StatsJson(ours)},
                                   {"commit_early", StatsJson(early)},
                                   {"atlas", StatsJson(atlas)},
                                   {"tangent_bundle", StatsJson(tangent)},
                                   {"projected", StatsJson(projected)},
                                   {"goals", goals}};
    if (scenario.obstacle) {
      // Ours around the obstacle, and what the continuation alone does there.
      line["obstacle_success_rate"] = ours.success_rate();
      line["continuation_only_success_rate"] = continuation_only.success_rate();
      line["continuation_only_median_ms"] = continuation_only.median_ms;
      line["continuation_only"] = StatsJson(continuation_only);
    }
    std::cout << line.dump() << std::endl;
    verdicts.push_back({{"scenario", scenario.name}, {"pass", pass}});
    per_scenario[scenario.name] = {{"success_rate", ours.success_rate()},
                                   {"median_ms", ours.median_ms},
                                   {"p90_ms", ours.p90_ms},
                                   {"projected_success_rate", projected.success_rate()},
                                   {"atlas_success_rate", atlas.success_rate()},
                                   {"tangent_bundle_success_rate", tangent.success_rate()},
                                   {"commit_early_success_rate", early.success_rate()},
                                   {"commit_early_median_ms", early.median_ms}};
    if (!projected_note.empty()) per_scenario[scenario.name]["projected_note"] = projected_note;
    if (scenario.obstacle) {
      per_scenario[scenario.name]["obstacle_success_rate"] = ours.success_rate();
      per_scenario[scenario.name]["obstacle_p90_ms"] = ours.p90_ms;
      per_scenario[scenario.name]["continuation_only_success_rate"] =
          continuation_only.success_rate();
    }
    commit_early_sum += early.success_rate();
    if (scenario.obstacle) {
      ++obstacle_scenarios;
      obstacle_sum += ours.success_rate();
      continuation_only_sum += continuation_only.success_rate();
    }
    table += fmt::format(
        "{:<13} {:5.1f} {:8.2f} {:8.2f} | {:10.1f} {:6.1f} | {:14.1f} {:7.1f} | {:9.1f} {:5.0f} "
        "{:5.0f} | {:11.1f} {:5.0f} {:5.0f} | {:10.1f}x {:8.1f}x\n",
        scenario.name, 100 * ours.success_rate(), ours.median_ms, ours.p90_ms,
        100 * early.success_rate(), early.median_ms, 100 * projected.success_rate(),
        projected.median_ms, 100 * atlas.success_rate(), atlas.median_ms, atlas.p90_ms,
        100 * tangent.success_rate(), tangent.median_ms, tangent.p90_ms, speedup, vs_projected);
  }
  std::cerr << "\n" << table;
  const nlohmann::ordered_json summary = {
      {"summary", true},
      {"scenarios", scenarios.size()},
      {"seeds", options.seeds},
      {"baseline_seeds", options.baseline_seeds},
      {"baseline_budget_s", options.baseline_budget},
      {"budget_s", options.budget},
      {"results", verdicts},
      {"per_scenario", per_scenario},
      {"commit_early_success_rate", scenarios.empty() ? 0.0 : commit_early_sum / scenarios.size()},
      {"obstacle_success_rate",
       obstacle_scenarios > 0 ? nlohmann::ordered_json(obstacle_sum / obstacle_scenarios)
                              : nlohmann::ordered_json()},
      {"continuation_only_success_rate",
       obstacle_scenarios > 0 ? nlohmann::ordered_json(continuation_only_sum / obstacle_scenarios)
                              : nlohmann::ordered_json()},
      {"all_goals_met", all_pass}};
  std::cout << summary.dump() << std::endl;
  return 0;
}

}  // namespace
}  // namespace jig::bench

int main(int argc, char** argv) {
  jig::bench::Options options;
  CLI::App app(jig::bench::kDescription, "jig-bench-planning");
  jig::bench::AddOptions(app, options);
  if (const auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  try {
    return jig::bench::Main(options);
  } catch (const std::exception& e) {
    std::cerr << "jig-bench-planning: " << e.what() << "\n";
    return 2;
  }
}
