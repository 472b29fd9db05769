// jig-bench-guidance: the guidance core. Evaluation of 1000+ active synthetic
// fixtures per 1 kHz tick, the clue's largest step while fixtures activate and
// deactivate along a path (against the same path with switched, unblended
// clues), and the simulated operator hand placing the tool on a feature with
// fixtures and without. JSON lines on stdout, the last one a summary.

#include <jig/core/cli.h>
#include <jig/core/fixture_kind.h>
#include <jig/guidance/guide.h>
#include <jig/guidance/hand.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "bench_util.h"

namespace jig::bench {
namespace {

constexpr const char* kFooter =
    "Summary fields: fixtures (active in every timed tick), tick_p50_us, tick_p99_us (one\n"
    "evaluation of all of them), per_fixture_ns (tick_p50_us / fixtures), max_force_step_n\n"
    "(largest change of the clue between 1 ms ticks along a path where fixtures activate\n"
    "and deactivate), steady_force_step_n (the same, away from any switching),\n"
    "switching_force_step_n (the same, on ticks where a fixture blends in or out: over\n"
    "the outer fifth of its activation distance and over 0.3 s by C1 smoothsteps),\n"
    "switched_force_step_n (the same path with clues switched, not blended),\n"
    "aided_error_mm, unaided_error_mm (mean final commanded error of the simulated hand\n"
    "placing the tool on a point, with fixtures and without), aided_time_ratio (mean\n"
    "time to be within 1 mm for good, with fixtures over without).";

using Clock = std::chrono::steady_clock;
using core::Pose;
using guidance::FieldSet;
using guidance::Guide;
using guidance::GuideOutput;

core::Fixture Make(const std::string& kind, const std::string& name,
                   const std::map<std::string, std::string>& params, const Pose& pose) {
  core::Fixture f;
  f.name = name;
  f.kind = kind;
  f.pose = pose;
  core::KindRegistry::Builtin().ApplyParams(f, params);
  return f;
}

// `n` fixtures of every guiding kind within 3 cm of the origin, all acting
// within 10 cm: each tick evaluates every one of them with its clue on.
std::shared_ptr<const FieldSet> DenseSet(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.03, 0.03), a(-M_PI, M_PI);
  const char* kinds[] = {"Point", "Line", "Path", "Surface", "ClosestSurface"};
  core::FixtureMap map;
  for (int i = 0; i < n; ++i) {
    const std::string kind = kinds[i % 5];
    std::map<std::string, std::string> params{{"activation_distance", "0.1"}};
    if (kind == "Path") {
      params["points"] = "0 0 0; 0.02 0 0; 0.03 0.01 0; 0.03 0.03 0";
      params["arcs"] = "2";
    }
    if (kind == "ClosestSurface") params["size_z"] = "0.02";
    if (i % 7 == 3) params["mode"] = "repulsive";
    const std::string name = "F" + std::to_string(i);
    map[name] =
        Make(kind, name, params, Pose::FromXyzRpy(u(rng), u(rng), u(rng), a(rng), a(rng), a(rng)));
  }
  return FieldSet::Compile(map);
}

struct Timing {
  double p50_us = 0, p99_us = 0, max_us = 0;
  std::size_t active_min = 0;
};

Timing TimeTicks(int fixtures, int ticks, std::mt19937_64& rng) {
  Guide guide;
  guide.Publish(DenseSet(fixtures, rng));
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(ticks));
  Timing timing;
  timing.active_min = static_cast<std::size_t>(fixtures);
  double t = 0;
  for (int i = 0; i < ticks + 500; ++i) {
    t += 1e-3;
    // The tool circles 5 mm about the origin, turning slowly.
    const Pose hand = Pose::FromXyzRpy(0.005 * std::cos(t), 0.005 * std::sin(t), 0, 0.1 * t, 0, 0);
    const auto start = Clock::now();
    const GuideOutput& out = guide.Tick(hand, 0.005, t);
    const auto end = Clock::now();
    if (i < 500) continue;  // activation ramps in, caches warm
    us.push_back(std::chrono::duration<double, std::micro>(end - start).count());
    timing.active_min = std::min(timing.active_min, out.active_count);
  }
  timing.p50_us = Quantile(us, 0.5);
  timing.p99_us = Quantile(us, 0.99);
  timing.max_us = *std::max_element(us.begin(), us.end());
  return timing;
}

struct Steps {
  double max_n = 0;         // over every tick
  double steady_n = 0;      // over ticks away from any switching
  double switching_n = 0;   // over ticks where a fixture switches
  double peak_force_n = 0;  // largest clue on the way
  int switching_ticks = 0;
};

// The tool at 0.1 m/s (the executor's teleoperation speed) along a line past a
// row of fixtures 1-4 cm off it, so that they activate and deactivate one after
// the other; half way the tool in the hand changes, ramping half of them out.
Steps ForceSteps(const guidance::GuideOptions& options) {
  core::FixtureMap map;
  const char* kinds[] = {"Point", "Line", "Surface", "Path", "ClosestSurface"};
  for (int i = 0; i < 40; ++i) {
    const std::string name = "S" + std::to_string(i);
    const double x = 0.05 * i, off = 0.01 + 0.03 * ((i * 7) % 10) / 10.0;
    std::map<std::string, std::string> params{
        {"activation_distance", "0.05"}, {"snap_distance", "0"}, {"tool", i % 2 ? "drill" : ""}};
    if (i % 5 == 3) params["points"] = "0 0 0; 0.01 0 0; 0.02 0.01 0";
    if (i % 5 == 3) params["arcs"] = "1";
    if (i % 3 == 2) params["mode"] = "repulsive";
    map[name] = Make(kinds[i % 5], name, params, Pose::FromXyzRpy(x, off, 0, 0, 0, 0));
  }
  Guide guide(options);
  guide.Publish(FieldSet::Compile(map));
  guide.SetConditions(guidance::Conditions::ForTool("drill"));
  Steps steps;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  std::size_t last_active = 0;
  double t = 0;
  const double speed = 0.1, length = 2.0;
  const int ticks = static_cast<int>(length / speed / 1e-3);
  int toggled_at = -1;
  for (int i = 0; i <= ticks; ++i) {
    t = i * 1e-3;
    if (i == ticks / 2) {
      guide.SetConditions(guidance::Conditions::ForTool("gripper"));
      toggled_at = i;
    }
    const GuideOutput& out =
        guide.Tick(Pose::FromXyzRpy(-0.1 + speed * t, 0, 0, 0, 0, 0), speed, t);
    // A tick is switching when a fixture that acts is in its distance blend, or is
    // ramping for the change of tool. A fixture whose tool is no longer in the hand
    // acts no more once ramped out: its distance says nothing then (counting it
    // put the steepest steady tick, a repulsive point passed at 1 cm, among the
    // switching ones).
    bool switching = out.active_count != last_active;
    const bool ramp_window =
        toggled_at >= 0 && (i - toggled_at) * 1e-3 <= options.blend_time_s + 2e-3;
    for (std::size_t k = 0; k < out.set->size() && !switching; ++k) {
      const guidance::GuideFixture& g = out.set->fixtures()[k];
      const bool conditioned = g.tool >= 0;  // the drill's: out after the change
      if (toggled_at >= 0 && conditioned && !ramp_window) continue;
      const double ta = g.activation_distance;
      const double d = out.distance[k];
      if (d > ta + 1e-3) continue;
      switching = (toggled_at >= 0 && conditioned && ramp_window) ||
                  d >= (1 - options.blend_fraction) * ta - 1e-3;
    }
    const double step = (out.force - last).norm();
    if (i > 0) {
      steps.max_n = std::max(steps.max_n, step);
      if (switching) {
        ++steps.switching_ticks;
        steps.switching_n = std::max(steps.switching_n, step);
      } else {
        steps.steady_n = std::max(steps.steady_n, step);
      }
    }
    steps.peak_force_n = std::max(steps.peak_force_n, out.force.norm());
    last = out.force;
    last_active = out.active_count;
  }
  return steps;
}

struct Placement {
  double error_mm = 0;
  double time_s = 0;  // to be within 1 mm for good (the trial's length if never)
  bool within = false;
  int movements = 0;
};

// The simulated operator brings the tool from 8-12 cm away onto a point.
Placement Place(bool aided, std::uint64_t seed, double limit_s) {
  std::mt19937_64 rng(seed * 7919);
  std::uniform_real_distribution<double> u(-1, 1), r(0.08, 0.12);
  Eigen::Vector3d dir(u(rng), u(rng), u(rng));
  dir.normalize();
  const Eigen::Vector3d goal(0.6, 0.1, 0.9);
  const Eigen::Vector3d start = goal + r(rng) * dir;
  Guide guide;
  if (aided) {
    core::FixtureMap map;
    map["Target"] = Make("Point", "Target", {}, Pose{goal, Eigen::Quaterniond::Identity()});
    guide.Publish(FieldSet::Compile(map));
  }
  guidance::CameraView view;
  guidance::SimHandOptions options;
  options.seed = seed;
  guidance::SimHand sim(&view, options);
  guidance::Hand hand(&sim, &guide);
  hand.Start(Pose{start, Eigen::Quaterniond::Identity()}, 0);
  sim.AimAt(goal, start);
  Placement p;
  double t = 0, entered = -1;
  double error = (start - goal).norm();
  // The trial goes on a second after the operator is done, to see that it stays.
  double done_at = -1;
  while (t < limit_s && (done_at < 0 || t < done_at + 1.0)) {
    t += 1e-3;
    const GuideOutput& out = hand.Step(t);
    sim.See(out.commanded.position, out.snapped >= 0);
    error = (out.commanded.position - goal).norm();
    if (error <= 0.001) {
      if (entered < 0) entered = t;
    } else {
      entered = -1;
    }
    if (done_at < 0 && sim.settled()) done_at = t;
  }
  p.error_mm = error * 1000;
  p.within = entered >= 0;
  p.time_s = p.within ? entered : t;
  p.movements = sim.movements();
  return p;
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

int Main(int argc, char** argv) {
  int fixtures = 1000, ticks = 20000, trials = 40;
  double limit_s = 15;
  CLI::App app(
      "The guidance core's figures: 1 kHz evaluation of many fixtures, the clue's steps while "
      "fixtures switch, and the simulated hand with fixtures and without.",
      "jig-bench-guidance");
  app.footer(kFooter);
  app.add_option("--fixtures", fixtures, "active fixtures per timed tick (default 1000)")
      ->check(CLI::Range(1, 1000000))
      ->type_name("N");
  app.add_option("--ticks", ticks, "timed ticks (default 20000)")
      ->check(CLI::Range(100, 10000000))
      ->type_name("N");
  app.add_option("--trials", trials, "placements of the simulated hand each way (default 40)")
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  app.add_option("--limit", limit_s, "seconds a placement may take at most (default 15)")
      ->check(CLI::Range(1.0, 600.0))
      ->type_name("S");
  if (const auto status = core::ParseCommandLine(app, argc, argv)) return *status;

  std::mt19937_64 rng(42);
  std::cerr << "timing " << ticks << " ticks over " << fixtures << " fixtures...\n";
  const Timing timing = TimeTicks(fixtures, ticks, rng);
  const double per_fixture_ns = timing.p50_us * 1000 / fixtures;
  std::cout << nlohmann::ordered_json{{"phase", "tick"},
                                      {"fixtures", fixtures},
                                      {"active_min", timing.active_min},
                                      {"ticks", ticks},
                                      {"tick_p50_us", RoundTo(timing.p50_us, 2)},
                                      {"tick_p99_us", RoundTo(timing.p99_us, 2)},
                                      {"tick_max_us", RoundTo(timing.max_us, 2)},
                                      {"per_fixture_ns", RoundTo(per_fixture_ns, 1)},
                                      {"sayers_per_fixture_ns", 1e6}}
                   .dump()
            << std::endl;

  std::cerr << "force steps along a path...\n";
  const guidance::GuideOptions blended;
  guidance::GuideOptions switched;
  switched.blend_fraction = 0;
  switched.blend_time_s = 0;
  const Steps steps = ForceSteps(blended);
  const Steps raw = ForceSteps(switched);
  std::cout << nlohmann::ordered_json{{"phase", "force_steps"},
                                      {"max_force_step_n", RoundTo(steps.max_n, 4)},
                                      {"steady_force_step_n", RoundTo(steps.steady_n, 4)},
                                      {"switching_force_step_n", RoundTo(steps.switching_n, 4)},
                                      {"switching_ticks", steps.switching_ticks},
                                      {"blend_fraction", blended.blend_fraction},
                                      {"blend_time_s", blended.blend_time_s},
                                      {"peak_force_n", RoundTo(steps.peak_force_n, 3)},
                                      {"switched_force_step_n", RoundTo(raw.max_n, 4)}}
                   .dump()
            << std::endl;

  std::cerr << "placing the tool " << trials << " times each way...\n";
  std::vector<double> aided_err, unaided_err, aided_t, unaided_t;
  int aided_within = 0, unaided_within = 0;
  double aided_moves = 0, unaided_moves = 0;
  for (int i = 0; i < trials; ++i) {
    const auto seed = static_cast<std::uint64_t>(i + 1);
    const Placement a = Place(true, seed, limit_s);
    const Placement u = Place(false, seed, limit_s);
    aided_err.push_back(a.error_mm);
    unaided_err.push_back(u.error_mm);
    aided_t.push_back(a.time_s);
    unaided_t.push_back(u.time_s);
    aided_within += a.within;
    unaided_within += u.within;
    aided_moves += a.movements;
    unaided_moves += u.movements;
  }
  const double aided_error = Mean(aided_err), unaided_error = Mean(unaided_err);
  const double ratio = Mean(aided_t) / Mean(unaided_t);
  std::cout << nlohmann::ordered_json{{"phase", "placement"},
                                      {"trials", trials},
                                      {"aided_error_mm", RoundTo(aided_error, 3)},
                                      {"unaided_error_mm", RoundTo(unaided_error, 3)},
                                      {"aided_time_s", RoundTo(Mean(aided_t), 3)},
                                      {"unaided_time_s", RoundTo(Mean(unaided_t), 3)},
                                      {"aided_within_1mm", aided_within},
                                      {"unaided_within_1mm", unaided_within},
                                      {"aided_movements", RoundTo(aided_moves / trials, 2)},
                                      {"unaided_movements", RoundTo(unaided_moves / trials, 2)},
                                      {"aided_time_ratio", RoundTo(ratio, 3)}}
                   .dump()
            << std::endl;

  std::cout << nlohmann::ordered_json{{"summary", true},
                                      {"fixtures", fixtures},
                                      {"tick_p50_us", RoundTo(timing.p50_us, 2)},
                                      {"tick_p99_us", RoundTo(timing.p99_us, 2)},
                                      {"per_fixture_ns", RoundTo(per_fixture_ns, 1)},
                                      {"max_force_step_n", RoundTo(steps.max_n, 4)},
                                      {"steady_force_step_n", RoundTo(steps.steady_n, 4)},
                                      {"switching_force_step_n", RoundTo(steps.switching_n, 4)},
                                      {"switched_force_step_n", RoundTo(raw.max_n, 4)},
                                      {"aided_error_mm", RoundTo(aided_error, 3)},
                                      {"unaided_error_mm", RoundTo(unaided_error, 3)},
                                      {"aided_time_ratio", RoundTo(ratio, 3)}}
                   .dump()
            << std::endl;
  return 0;
}

}  // namespace
}  // namespace jig::bench

int main(int argc, char** argv) {
  return jig::bench::RunMain("jig-bench-guidance", jig::bench::Main, argc, argv);
}
