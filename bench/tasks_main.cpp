// scripts/bench tasks: the DRC tasks end to end (jig-mission per scenario, every
// process real), one JSON line per run and a summary line: points, task time,
// the share of it spent planning and waiting on the system (planning + comms
// on the critical path). CHIMP at the DRC Trials spent 7.5% to 23.7% of each
// task planning (valve: 23.7% of 1275 s); the goal here is under 2% everywhere,
// with full points everywhere. Scored as the Trials were: each task within 30
// minutes of task time (judged as it stands when the time is up), its
// interventions counted, and the points out of those of the tasks present, with
// what of the Trials' five manipulation tasks (3 points each) is missing. A
// task run as several scenarios (the door's push, pull and spring doors) is
// summed over them: its points, its time and its share of planning.
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <stdio.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_util.h"

namespace {

constexpr const char* kDescription =
    "Runs each DRC scenario end to end with jig-mission and reports, per run and per\n"
    "scenario, points, task time and the shares of planning and of waiting on the\n"
    "system. Goal: planning < 2% of the task time and full points in every scenario.";

// CHIMP's paper's five manipulation tasks of the Trials, 3 points each.
struct TrialsTask {
  const char* name;
  int points;
  const char* what;
};
constexpr TrialsTask kTrialsTasks[] = {
    {"debris", 3, "five pieces, the next five, driving through the doorway"},
    {"door", 3, "a push door, a pull door, a pull door with a spring closure"},
    {"wall", 3, "three edges of the triangle cut"},
    {"valve", 3, "a lever valve, a large and a small wheel valve"},
    {"hose", 3, "hose past the marker, nozzle to the wye, coupling threaded"},
};
constexpr double kTimeLimitS = 1800;  // the Trials' 30 minutes per task

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenarios = {"valve", "door",  "door_pull", "door_spring",
                                        "debris", "wall", "hose"};
  long runs = 1, operators = 3;
  int domain = 230;
  double speed = 1;
  CLI::App app(kDescription, "jig-bench-tasks");
  app.add_option_function<std::string>(
         "--scenarios",
         [&](const std::string& list) {
           scenarios = jig::core::Split(list, ',');
           for (const auto& s : scenarios) {
             if (s.empty())
               throw std::invalid_argument("--scenarios: empty name in '" + list + "'");
           }
         },
         "comma-separated (default valve,door,door_pull,door_spring,debris,wall,hose)")
      ->type_name("LIST");
  app.add_option("--runs", runs, "runs per scenario (default 1)")
      ->check(CLI::Range(1L, 100L))
      ->type_name("N");
  app.add_option(
         "--speed", speed,
         "simulated seconds per wall second (default 1: real time, as the DRC's were timed)")
      ->check(CLI::Range(0.1, 100.0))
      ->type_name("X");
  app.add_option("--operators", operators, "2, 3 (default) or 4")
      ->check(CLI::Range(2L, 4L))
      ->type_name("N");
  app.add_option_function<std::string>(
         "--domain", [&](const std::string& v) { domain = jig::core::ParseDomain(v); },
         "DDS domain id (default 230)")
      ->type_name("N");
  if (const auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;

  const std::string mission = jig::core::ExecutableDir() + "/jig-mission";
  bool all_full = true, all_planning = true;
  double total_points = 0, total_task = 0;
  int total_max = 0, total_interventions = 0;
  nlohmann::ordered_json table = nlohmann::ordered_json::array();
  for (const std::string& name : scenarios) {
    double task = 0, planning = 0, planning_s = 0, waiting = 0, worst_planning = 0;
    int points = 0, max_points = 0, full_runs = 0, interventions = 0, over_time = 0;
    for (long run = 0; run < runs; ++run) {
      std::cerr << "jig-bench-tasks: " << name << " run " << run + 1 << "/" << runs << " at "
                << speed << "x real time ..." << std::endl;
      const std::string command =
          fmt::format("'{}' '{}' --json --speed {} --operators {} --domain {} --time-limit {} 2>&1",
                      mission, name, speed, operators, domain, kTimeLimitS);
      const nlohmann::ordered_json summary = jig::bench::LastJsonObjectOf(command);
      if (!summary.is_object()) {
        std::cerr << "jig-bench-tasks: " << name << ": jig-mission printed no summary\n";
        all_full = false;
        continue;
      }
      std::cout << summary.dump() << std::endl;  // the run, as jig-mission reported it
      const int pts = summary.value("points", 0);
      max_points = summary.value("max_points", 0);
      const double share = summary.value("planning_share", 0.0);
      points += pts;
      full_runs += pts == max_points && !summary.value("stopped", true) ? 1 : 0;
      task += summary.value("task_s", 0.0);
      planning += share;
      planning_s += summary.value("planning_s", 0.0);
      waiting += summary.value("waiting_share", 0.0);
      worst_planning = std::max(worst_planning, share);
      interventions += summary.value("interventions", 0);
      over_time += summary.value("time_limit_reached", false) ? 1 : 0;
    }
    const double n = static_cast<double>(runs);
    const bool full = full_runs == runs;
    all_full = all_full && full;
    all_planning = all_planning && worst_planning < 0.02;
    table.push_back({{"scenario", name},
                     {"runs", runs},
                     {"full_point_runs", full_runs},
                     {"mean_points", points / n},
                     {"max_points", max_points},
                     {"mean_task_s", task / n},
                     {"mean_planning_share", planning / n},
                     {"mean_planning_s", planning_s / n},
                     {"worst_planning_share", worst_planning},
                     {"mean_waiting_share", waiting / n},
                     {"interventions", interventions},
                     {"time_limit_s", kTimeLimitS},
                     {"runs_over_time_limit", over_time}});
    total_points += points / n;
    total_max += max_points;
    total_task += task / n;
    total_interventions += interventions;
  }
  // Per Trials task, over its scenarios (its name, and NAME_X for its further
  // parts: door_pull), and what of the Trials' manipulation tasks these
  // scenarios leave out.
  nlohmann::ordered_json tasks = nlohmann::ordered_json::array();
  nlohmann::ordered_json missing = nlohmann::ordered_json::array();
  int trials_max = 0;
  bool all_task_planning = true;
  for (const TrialsTask& t : kTrialsTasks) {
    trials_max += t.points;
    int present = -1;
    double points = 0, task_s = 0, planning_s = 0;
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (const auto& row : table) {
      const std::string scenario = row["scenario"].get<std::string>();
      if (scenario == t.name || scenario.rfind(std::string(t.name) + "_", 0) == 0) {
        present = std::max(present, 0) + row["max_points"].get<int>();
        names.push_back(scenario);
        points += row["mean_points"].get<double>();
        task_s += row["mean_task_s"].get<double>();
        planning_s += row["mean_planning_s"].get<double>();
      }
    }
    if (present >= 0) {
      const double share = task_s > 0 ? planning_s / task_s : 0;
      all_task_planning = all_task_planning && share < 0.02;
      tasks.push_back({{"task", t.name},
                       {"scenarios", names},
                       {"mean_points", points},
                       {"max_points", present},
                       {"trials_points", t.points},
                       {"mean_task_s", task_s},
                       {"mean_planning_s", planning_s},
                       {"planning_share", share}});
    }
    if (present < t.points) {
      missing.push_back({{"task", t.name},
                         {"points_missing", t.points - std::max(present, 0)},
                         {"trials_subtasks", t.what},
                         {"why", present < 0 ? "no scenario run" : "fewer subtasks scored"}});
    }
  }
  const nlohmann::ordered_json summary = {{"benchmark", "tasks"},
                                          {"speed", speed},
                                          {"operators", operators},
                                          {"scenarios", table},
                                          {"tasks", tasks},
                                          {"points", total_points},
                                          {"max_points", total_max},
                                          {"trials_max_points", trials_max},
                                          {"missing", missing},
                                          {"total_task_s", total_task},
                                          {"interventions", total_interventions},
                                          {"time_limit_s", kTimeLimitS},
                                          {"chimp_planning_share", "7.5% (door) to 23.7% (valve)"},
                                          {"goal_planning_share_below", 0.02},
                                          {"all_full_points", all_full},
                                          {"all_goals_met", all_full && all_planning &&
                                                                all_task_planning}};
  std::cout << summary.dump() << std::endl;
  std::cerr << fmt::format(
      "jig-bench-tasks: points {} of {} (the Trials' {}) in {:.1f} s of task time\n", total_points,
      total_max, trials_max, total_task);
  for (const auto& task : tasks) {
    std::cerr << fmt::format("  {:7} {}/{}  {:7.1f} s  planning {:.2f}%\n",
                             task["task"].get<std::string>(), task["mean_points"].get<double>(),
                             task["max_points"].get<int>(), task["mean_task_s"].get<double>(),
                             100 * task["planning_share"].get<double>());
  }
  return all_full && all_planning && all_task_planning ? 0 : 1;
}
