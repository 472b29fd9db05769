// scripts/bench faults: the valve task (jig-mission, every process real) with one crash
// (SIGKILL, then a restart) of each process kind at a random moment, per run: the
// executor, the planner, the world service, the store and an operator's client. One JSON
// line per run (jig-mission's summary) and a summary line: `faults` (the fewest kinds
// crashed in a run), `points_full` (every run earned full points), `lost_fixtures` and
// `duplicate_segments` (summed over the runs; both must be 0).
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <stdio.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "bench_util.h"

namespace {

constexpr const char* kDescription =
    "Runs the valve task with jig-mission --faults all: the executor, the planner, the\n"
    "world service, the store and an operator's client each killed (SIGKILL) once at a\n"
    "random moment and started again. Reports per run and in all: the kinds crashed, full\n"
    "points, fixtures lost and segments that started twice (goals: >= 5, yes, 0, 0).";

}  // namespace

int main(int argc, char** argv) {
  long runs = 1, seed = 1;
  int domain = 232;
  double speed = 20, window = 8;
  std::string scenario = "valve";
  CLI::App app(kDescription, "jig-bench-faults");
  app.add_option("--runs", runs, "runs, each with its own crash moments (default 1)")
      ->check(CLI::Range(1L, 100L))
      ->type_name("N");
  app.add_option("--seed", seed, "the first run's seed; run k uses seed + k (default 1)")
      ->check(CLI::Range(0L, 1000000L))
      ->type_name("N");
  app.add_option("--speed", speed, "simulated seconds per wall second (default 20)")
      ->check(CLI::Range(0.1, 100.0))
      ->type_name("X");
  app.add_option("--window", window,
                 "crash moments are drawn in [2, S] wall seconds after the operators start\n"
                 "(default 8: a valve run at 20x lasts about 10 s)")
      ->check(CLI::Range(3.0, 3600.0))
      ->type_name("S");
  app.add_option("--scenario", scenario, "the scenario (default valve)")->type_name("NAME");
  app.add_option_function<std::string>(
         "--domain", [&](const std::string& v) { domain = jig::core::ParseDomain(v); },
         "DDS domain id (default 232)")
      ->type_name("N");
  if (const auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;

  const std::string mission = jig::core::ExecutableDir() + "/jig-mission";
  int fewest_kinds = 1 << 30, lost = 0, duplicates = 0, full_runs = 0;
  for (long run = 0; run < runs; ++run) {
    std::cerr << "jig-bench-faults: " << scenario << " run " << run + 1 << "/" << runs << ", seed "
              << seed + run << " ..." << std::endl;
    const std::string command = fmt::format(
        "'{}' '{}' --json --no-record --speed {} --domain {} --faults all --fault-seed {} "
        "--fault-window {} 2>&1",
        mission, scenario, speed, domain, seed + run, window);
    const nlohmann::ordered_json s = jig::bench::LastJsonObjectOf(command);
    if (!s.is_object() || !s.contains("faults")) {
      std::cerr << "jig-bench-faults: run " << run + 1 << ": jig-mission printed no summary\n";
      fewest_kinds = 0;
      continue;
    }
    std::cout << s.dump() << std::endl;
    fewest_kinds = std::min(fewest_kinds, s.value("faults", 0));
    lost += s.value("lost_fixtures", 0);
    duplicates += s.value("duplicate_segments", 0);
    full_runs += s.value("points_full", false) ? 1 : 0;
  }
  const bool full = full_runs == runs;
  const nlohmann::ordered_json summary = {
      {"benchmark", "faults"}, {"scenario", scenario},
      {"runs", runs},          {"faults", fewest_kinds},
      {"points_full", full},   {"full_point_runs", full_runs},
      {"lost_fixtures", lost}, {"duplicate_segments", duplicates}};
  std::cout << summary.dump() << std::endl;
  return fewest_kinds >= 5 && full && lost == 0 && duplicates == 0 ? 0 : 1;
}
