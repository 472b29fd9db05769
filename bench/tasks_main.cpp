// scripts/bench tasks: the DRC tasks end to end (jig-mission per scenario, every
// process real), one JSON line per run and a summary line: points, task time,
// the share of it spent planning and waiting on the system (planning + comms
// on the critical path). CHIMP at the DRC Trials spent 7.5% to 23.7% of each
// task planning (valve: 23.7% of 1275 s); the goal here is under 2% everywhere,
// with full points everywhere.
#include <stdio.h>
#include <sys/wait.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "bench_util.h"
#include "jig/core/cli.h"
#include "jig/core/json_writer.h"
#include "jig/core/words.h"

namespace {

const char* kUsage =
    "usage: jig-bench-tasks [--scenarios LIST] [--runs N] [--speed X] [--operators N] [--domain N]\n"
    "\n"
    "Runs each DRC scenario end to end with jig-mission and reports, per run and per\n"
    "scenario, points, task time and the shares of planning and of waiting on the\n"
    "system. Goal: planning < 2% of the task time and full points in every scenario.\n"
    "\n"
    "  --scenarios LIST    comma-separated (default valve,door,debris,wall)\n"
    "  --runs N            runs per scenario (default 1)\n"
    "  --speed X           simulated seconds per wall second (default 1: real time, as\n"
    "                      the DRC's were timed)\n"
    "  --operators N       2, 3 (default) or 4\n"
    "  --domain N          DDS domain id (default 230)\n"
    "  --help              this text\n";

std::string Field(const std::string& line, const std::string& key) {
  const std::string pattern = "\"" + key + "\":";
  const auto at = line.find(pattern);
  if (at == std::string::npos) return "";
  std::size_t i = at + pattern.size();
  if (i < line.size() && line[i] == '"') {
    const auto end = line.find('"', i + 1);
    return line.substr(i + 1, end - i - 1);
  }
  const auto end = line.find_first_of(",}", i);
  return line.substr(i, end - i);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenarios = {"valve", "door", "debris", "wall"};
  long runs = 1, operators = 3, domain = 230;
  double speed = 1;
  try {
    jig::core::ArgReader args(argc, argv);
    while (args.Next()) {
      if (args.IsHelp()) {
        std::cout << kUsage;
        return 0;
      } else if (args.Is("--scenarios")) {
        std::string list = args.Value();
        scenarios.clear();
        std::size_t start = 0;
        while (start <= list.size()) {
          const auto comma = list.find(',', start);
          const std::string s = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
          if (s.empty()) throw std::invalid_argument("--scenarios: empty name in '" + list + "'");
          scenarios.push_back(s);
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
      } else if (args.Is("--runs")) {
        runs = jig::bench::ParseInt("--runs", args.Value(), 1, 100);
      } else if (args.Is("--speed")) {
        speed = jig::bench::ParseNumber("--speed", args.Value(), 0.1, 100);
      } else if (args.Is("--operators")) {
        operators = jig::bench::ParseInt("--operators", args.Value(), 2, 4);
      } else if (args.Is("--domain")) {
        domain = jig::bench::ParseInt("--domain", args.Value(), 0, 232);
      } else {
        args.Unknown();
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "jig-bench-tasks: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
  const std::string mission = jig::core::ExecutableDir() + "/jig-mission";
  bool all_full = true, all_planning = true;
  std::vector<jig::core::JsonObject> table;
  for (const std::string& name : scenarios) {
    double task = 0, planning = 0, waiting = 0, worst_planning = 0;
    int points = 0, max_points = 0, full_runs = 0;
    for (long run = 0; run < runs; ++run) {
      std::cerr << "jig-bench-tasks: " << name << " run " << run + 1 << "/" << runs << " at " << speed
                << "x real time ..." << std::endl;
      char speed_text[32];
      std::snprintf(speed_text, sizeof speed_text, "%g", speed);
      const std::string cmd = "'" + mission + "' '" + name + "' --json --speed " + speed_text + " --operators " +
                              std::to_string(operators) + " --domain " + std::to_string(domain) + " 2>&1";
      FILE* p = popen(cmd.c_str(), "r");
      if (!p) {
        std::cerr << "jig-bench-tasks: cannot run " << mission << "\n";
        return 1;
      }
      std::string line, summary;
      char buf[8192];
      while (fgets(buf, sizeof buf, p)) {
        line = buf;
        if (!line.empty() && line[0] == '{') summary = line;
      }
      const int status = pclose(p);
      if (summary.empty()) {
        std::cerr << "jig-bench-tasks: " << name << ": jig-mission printed no summary (status " << status << ")\n";
        all_full = false;
        continue;
      }
      while (!summary.empty() && (summary.back() == '\n' || summary.back() == '\r')) summary.pop_back();
      std::cout << summary << std::endl;  // the run, as jig-mission reported it
      const int pts = std::atoi(Field(summary, "points").c_str());
      max_points = std::atoi(Field(summary, "max_points").c_str());
      const double share = std::atof(Field(summary, "planning_share").c_str());
      points += pts;
      full_runs += (pts == max_points && Field(summary, "stopped") == "false") ? 1 : 0;
      task += std::atof(Field(summary, "task_s").c_str());
      planning += share;
      waiting += std::atof(Field(summary, "waiting_share").c_str());
      worst_planning = std::max(worst_planning, share);
    }
    const double n = static_cast<double>(runs);
    const bool full = full_runs == runs;
    all_full = all_full && full;
    all_planning = all_planning && worst_planning < 0.02;
    table.push_back(jig::core::JsonObject()
                        .Add("scenario", name)
                        .Add("runs", static_cast<int>(runs))
                        .Add("full_point_runs", full_runs)
                        .Add("mean_points", points / n)
                        .Add("max_points", max_points)
                        .Add("mean_task_s", task / n)
                        .Add("mean_planning_share", planning / n)
                        .Add("worst_planning_share", worst_planning)
                        .Add("mean_waiting_share", waiting / n));
  }
  std::cout << jig::core::JsonObject()
                   .Add("benchmark", "tasks")
                   .Add("speed", speed)
                   .Add("operators", static_cast<int>(operators))
                   .Add("scenarios", table)
                   .Add("chimp_planning_share", "7.5% (door) to 23.7% (valve)")
                   .Add("goal_planning_share_below", 0.02)
                   .Add("all_full_points", all_full)
                   .Add("all_goals_met", all_full && all_planning)
                   .str()
            << std::endl;
  return all_full && all_planning ? 0 : 1;
}
