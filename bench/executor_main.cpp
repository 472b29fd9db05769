// jig-bench-executor: the robot executor's core. Segment validation of a
// 10-tag segment, the simulation flat out (a planned lever-valve turn under the
// workspace force controller), what contact costs a simulator step (ten boards
// falling into a pile and resting on each other and the ground, against the
// same steps without contact), and a 1 kHz real-time control loop paced with
// sleep_until (with that pile resting beside the robot, optionally beside a
// CPU-heavy thread). JSON lines on stdout, the last one a summary.

#include <jig/core/cli.h>
#include <jig/core/fixture_store.h>
#include <jig/execution/executor.h>
#include <jig/execution/pacer.h>
#include <jig/execution/segment_validation.h>
#include <jig/execution/simulator.h>
#include <jig/plan/lever_valve.h>
#include <jig/planning/planner.h>
#include <jig/world/scene.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"

namespace jig::bench {
namespace {

constexpr const char* kFooter =
    "Summary fields: validate_us (one 10-tag segment, no adjustment needed),\n"
    "adjust_us (the same segment when its fixtures moved 1 cm), sim_speed (simulated\n"
    "seconds per wall second of the executor and simulator flat out), sim_steps_per_s,\n"
    "missed_deadline_rate (fraction of 1 kHz ticks finishing after their deadline),\n"
    "tick_us_p50/p99/max and late_us_max; contact_us_per_tick (the median step with ten\n"
    "boards in contact less the median step without contact), contact_step_us_p99,\n"
    "contact_points (in the resting pile).";

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

int Main(int argc, char** argv) {
  double duration = 20;
  bool load = false;
  std::string root = JIG_SOURCE_DIR;
  CLI::App app(
      "The executor's figures: segment validation, the simulator flat out and the "
      "1 kHz real-time loop.",
      "jig-bench-executor");
  app.footer(kFooter);
  app.add_option("--duration", duration, "seconds of the 1 kHz real-time loop (default 20)")
      ->check(CLI::Range(0.1, 3600.0))
      ->type_name("S");
  app.add_flag("--load", load, "run a CPU-heavy thread beside the real-time loop");
  app.add_option("--root", root, "the source tree with config/ (default: the build's)")
      ->type_name("DIR");
  if (const auto status = core::ParseCommandLine(app, argc, argv)) return *status;
  const robot::RobotModel model =
      robot::RobotModel::FromUrdfFile(root + "/config/robots/chimp.urdf");
  const Eigen::VectorXd home = model.Clamp(Eigen::VectorXd::Zero(model.num_variables()));
  core::FixtureStore store = plan::LeverValveStore();

  planning::Planner planner(model);
  planner.SetWorld(world::BuildOctree(world::Scene{}));  // the lever alone: free space
  plan::PlanRequest request;
  request.id = "valve";
  request.time_budget_s = 5;
  request.steps = plan::LeverValveSteps();
  plan::PlanResult plan = planner.Plan(request, store.all(), home);
  if (!plan.ok()) throw std::runtime_error("planning the valve turn failed: " + plan.reason);
  for (auto& s : plan.segments) execution::StampTagPoses(s, store.all());

  // --- Validation: the turn segment with ten tags.
  core::Author ana{"ana", 1};
  plan::Segment ten = plan.segments[2];
  ten.tags.clear();
  for (int i = 0; i < 10; ++i) {
    const std::string name = "Box" + std::to_string(i);
    store.Apply(store.PrepareCreate(ana, "Box", name, core::FrameRef::World(),
                                    core::Pose::FromXyzRpy(1, 0.1 * i, 1, 0, 0, 0.1 * i), {}));
    const core::Fixture& f = store.all().at(name);
    ten.tags.push_back({f.name, f.stamp.generation, f.stamp.revision, f.pose});
  }
  execution::SegmentValidator validator(model);
  const int reps = 20000;
  std::vector<double> us;
  us.reserve(reps);
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    execution::ValidationResult r =
        validator.Validate(ten, store.all(), ten.waypoints.front(), core::Pose::Identity());
    us.push_back(Seconds(Clock::now() - t0) * 1e6);
    if (r.status != execution::ValidationResult::Status::kOk) throw std::runtime_error(r.reason);
  }
  const double validate_us = Quantile(us, 0.5);
  // Adjusted: every box moved by the same 1 cm.
  core::FixtureStore moved = store;
  for (int i = 0; i < 10; ++i) {
    const std::string name = "Box" + std::to_string(i);
    core::Pose p = moved.all().at(name).pose;
    p.position.x() += 0.01;
    moved.Apply(moved.PrepareSet(ana, name, {}, p));
  }
  std::vector<double> adjust;
  execution::ValidationOptions loose;
  loose.start_tolerance = 10;
  execution::SegmentValidator adjuster(model, loose);
  for (int i = 0; i < 200; ++i) {
    const auto t0 = Clock::now();
    execution::ValidationResult r =
        adjuster.Validate(ten, moved.all(), ten.waypoints.front(), core::Pose::Identity());
    adjust.push_back(Seconds(Clock::now() - t0) * 1e6);
    if (r.status != execution::ValidationResult::Status::kAdjusted)
      throw std::runtime_error(r.reason);
  }
  const nlohmann::ordered_json v = {{"phase", "validate"},
                                    {"tags", 10},
                                    {"waypoints", ten.waypoints.size()},
                                    {"validate_us_p50", validate_us},
                                    {"validate_us_p99", Quantile(us, 0.99)},
                                    {"adjust_us_p50", Quantile(adjust, 0.5)}};
  std::cout << v.dump() << std::endl;

  // --- Flat out: the valve turn (with a 1 cm / 3 deg model error) on the executor.
  const world::Scene scene = world::Scene::FromString(
      "valve lever pose=\"0.95 -0.3 1.0 -90deg 0 -90deg\" kind=lever handle_length=0.25 "
      "stops=\"-10deg 110deg\" friction_coulomb=2 friction_viscous=0.5\n",
      "lever.scene");
  const auto make_executor = [&](execution::SimulatedRobot** sim_out) {
    auto sim = std::make_unique<execution::SimulatedRobot>(model);
    sim->LoadScene(scene);
    core::Pose error;
    error.position = Eigen::Vector3d(0, 0.01, 0);
    error.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitY()));
    sim->SetModelError("lever", error.ToIsometry());
    sim->SetConfiguration(home);
    if (sim_out) *sim_out = sim.get();
    execution::ExecutorOptions options;
    options.limits.max_force = 1e9;
    auto ex = std::make_unique<execution::Executor>(model, std::move(sim), options);
    ex->SetFixtures(plan::LeverValveStore().all());
    return ex;
  };
  execution::SimulatedRobot* sim = nullptr;
  auto ex = make_executor(&sim);
  long ticks = 0;
  const auto run_until_idle = [&](execution::Executor& e) {
    while (e.busy() && ticks < 10000000) {
      e.Tick();
      ++ticks;
    }
  };
  const auto flat_start = Clock::now();
  ex->SetGripper(false);
  for (int i = 0; i < 600; ++i, ++ticks) ex->Tick();
  ex->Enqueue("valve", plan.segments[0]);
  ex->Enqueue("valve", plan.segments[1]);
  ex->Run();
  run_until_idle(*ex);
  ex->SetGripper(true);
  for (int i = 0; i < 700; ++i, ++ticks) ex->Tick();
  ex->Enqueue("valve", plan.segments[2]);
  ex->Run();
  run_until_idle(*ex);
  const double flat_wall = Seconds(Clock::now() - flat_start);
  const double sim_speed = ticks * 1e-3 / flat_wall;
  const double peak = ex->peak_wrench().force.norm();
  const double angle = sim->ObjectAngle("lever");

  execution::SimulatedRobot bare(model);
  bare.LoadScene(scene);
  bare.SetConfiguration(home);
  const auto bare_start = Clock::now();
  const int bare_steps = 200000;
  for (int i = 0; i < bare_steps; ++i) bare.Step();
  const double steps_per_s = bare_steps / Seconds(Clock::now() - bare_start);
  const nlohmann::ordered_json f = {
      {"phase", "flat_out"},       {"ticks", ticks},
      {"sim_speed", sim_speed},    {"sim_steps_per_s", steps_per_s},
      {"turn_peak_force_n", peak}, {"valve_angle_deg", angle * 180 / M_PI},
      {"grasped", sim->grasped()}};
  std::cout << f.dump() << std::endl;

  // --- Contact: ten boards dropped crosswise into a pile, then resting; each step
  // timed, and the same steps of the same scene with contact off.
  std::string pile;
  for (int i = 0; i < 10; ++i) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "debris pile%d pose=\"%.3f %.3f %.3f 0 0 %ddeg\" size=\"0.9 0.09 0.04\" "
                  "mass=1.8\n",
                  i, 0.3 + 0.04 * (i % 3), -1.2 + 0.03 * (i % 4), 0.05 + 0.06 * i, i % 2 ? 90 : 0);
    pile += line;
  }
  const world::Scene pile_scene = world::Scene::FromString(pile, "pile.scene");
  const auto time_steps = [&](bool contact, int* points) {
    execution::SimulatorOptions options;
    options.contact.enabled = contact;
    execution::SimulatedRobot sim(model, options);
    sim.LoadScene(pile_scene);
    sim.SetConfiguration(home);
    for (const auto& o : pile_scene.objects) sim.ReleaseSupport(o.name);
    std::vector<double> step_us;
    const int steps = 6000;
    step_us.reserve(steps);
    for (int i = 0; i < steps; ++i) {
      const auto t0 = Clock::now();
      sim.Step();
      step_us.push_back(Seconds(Clock::now() - t0) * 1e6);
    }
    if (points) *points = sim.contact_points();
    return step_us;
  };
  int pile_points = 0;
  const std::vector<double> with_contact = time_steps(true, &pile_points);
  const std::vector<double> without_contact = time_steps(false, nullptr);
  const double contact_p50 = Quantile(with_contact, 0.5);
  const double bare_p50 = Quantile(without_contact, 0.5);
  const nlohmann::ordered_json c = {{"phase", "contact"},
                                    {"bodies", pile_scene.objects.size()},
                                    {"steps", with_contact.size()},
                                    {"contact_points", pile_points},
                                    {"contact_step_us_p50", contact_p50},
                                    {"contact_step_us_p99", Quantile(with_contact, 0.99)},
                                    {"contact_step_us_max", Quantile(with_contact, 1.0)},
                                    {"no_contact_step_us_p50", bare_p50},
                                    {"contact_us_per_tick", contact_p50 - bare_p50}};
  std::cout << c.dump() << std::endl;

  // --- Real time: 1 kHz with sleep_until, the arm moving to the pregrasp and back,
  // the settled pile of boards in contact beside it.
  std::atomic<bool> stop{false};
  std::thread burner;
  if (load) {
    burner = std::thread([&] {
      volatile double x = 1;
      while (!stop.load(std::memory_order_relaxed)) {
        for (int i = 0; i < 100000; ++i) x = std::sqrt(x + i);
      }
    });
  }
  const bool realtime = execution::TryRealTimePriority();
  auto rt_sim = std::make_unique<execution::SimulatedRobot>(model);
  rt_sim->LoadScene(pile_scene);
  for (const auto& o : pile_scene.objects) rt_sim->ReleaseSupport(o.name);
  for (int i = 0; i < 6000; ++i) rt_sim->Step();  // the pile settles
  rt_sim->LoadScene(scene);
  {
    core::Pose error;
    error.position = Eigen::Vector3d(0, 0.01, 0);
    error.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitY()));
    rt_sim->SetModelError("lever", error.ToIsometry());
  }
  rt_sim->SetConfiguration(home);
  execution::ExecutorOptions rt_options;
  rt_options.limits.max_force = 1e9;
  auto rt = std::make_unique<execution::Executor>(model, std::move(rt_sim), rt_options);
  rt->SetFixtures(plan::LeverValveStore().all());
  plan::Segment there = plan.segments[0];
  const long n = static_cast<long>(duration * 1000);
  std::vector<double> tick_us;
  tick_us.reserve(n);
  long missed = 0;
  double late_max = 0;
  int round = 0;
  const auto period = std::chrono::microseconds(1000);
  auto deadline = Clock::now() + period;
  for (long i = 0; i < n; ++i) {
    if (!rt->busy()) {
      plan::Segment s = there;
      if (round % 2 == 1) std::reverse(s.waypoints.begin(), s.waypoints.end());
      s.step = round++;
      rt->Enqueue("rt", s);
      rt->Run();
    }
    const auto t0 = Clock::now();
    rt->Tick();
    const auto t1 = Clock::now();
    tick_us.push_back(Seconds(t1 - t0) * 1e6);
    if (t1 > deadline) {
      ++missed;
      late_max = std::max(late_max, Seconds(t1 - deadline) * 1e6);
    }
    execution::WaitUntil(deadline);
    deadline += period;
    // After a long stall, do not try to catch up with a burst of ticks.
    const auto now = Clock::now();
    if (now > deadline + 10 * period) deadline = now + period;
  }
  stop = true;
  if (burner.joinable()) burner.join();
  const double missed_rate = static_cast<double>(missed) / n;
  const nlohmann::ordered_json r = {{"phase", "real_time"},
                                    {"ticks", n},
                                    {"load", load},
                                    {"missed", missed},
                                    {"missed_deadline_rate", missed_rate},
                                    {"realtime_priority", realtime},
                                    {"tick_us_p50", Quantile(tick_us, 0.5)},
                                    {"tick_us_p99", Quantile(tick_us, 0.99)},
                                    {"tick_us_max", Quantile(tick_us, 1.0)},
                                    {"late_us_max", late_max},
                                    {"segments", round},
                                    {"resting_boards", pile_scene.objects.size()}};
  std::cout << r.dump() << std::endl;

  const nlohmann::ordered_json summary = {{"summary", true},
                                          {"validate_us", validate_us},
                                          {"adjust_us", Quantile(adjust, 0.5)},
                                          {"sim_speed", sim_speed},
                                          {"sim_steps_per_s", steps_per_s},
                                          {"missed_deadline_rate", missed_rate},
                                          {"load", load},
                                          {"duration_s", duration},
                                          {"tick_us_p99", Quantile(tick_us, 0.99)},
                                          {"late_us_max", late_max},
                                          {"turn_peak_force_n", peak},
                                          {"contact_us_per_tick", contact_p50 - bare_p50},
                                          {"contact_step_us_p99", Quantile(with_contact, 0.99)},
                                          {"contact_points", pile_points}};
  std::cout << summary.dump() << std::endl;
  return 0;
}

}  // namespace
}  // namespace jig::bench

int main(int argc, char** argv) {
  return jig::bench::RunMain("jig-bench-executor", jig::bench::Main, argc, argv);
}
