// jig-bench-teleprogramming-model (scripts/bench teleprogramming --modelled): the bolting task
// (remove two bolts, insert one, one hole 8 mm from where the model has it) done two ways with the
// same simulated operator hand, in the same run: teleprogramming (symbolic commands streamed while
// the station's model runs ahead, errors detected at the remote site) and move-and-wait (the
// operator moves, then waits for the robot's state before the next move). Then the cost and catch
// of each conservativeness level with a seized bolt injected as well. JSON lines on stdout, the
// last one a summary.

#include <jig/core/cli.h>
#include <jig/link/profile.h>
#include <jig/teleprog/bolts_task.h>
#include <jig/teleprog/encoding.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_util.h"

namespace jig::bench {
namespace {

constexpr const char* kFooter =
    "Time is simulated: the station, the link and the remote site advance together in 1 ms\n"
    "steps, faster than real time, and every message takes the link's one-way delay plus its\n"
    "serialisation at the link's rate (queued behind the ones before it), a lost one a round\n"
    "trip more. task_s runs from the first hand motion until the station has heard the last\n"
    "command's outcome.\n"
    "Summary fields: teleprogramming_s, move_and_wait_s (median task time of each way),\n"
    "speedup (their ratio), link_use (the busier direction's bytes over its capacity during\n"
    "the teleprogrammed task, IP and UDP headers included), bytes_per_command (mean bytes of\n"
    "a command with its RTPS headers), errors_injected, errors_detected (teleprogrammed run),\n"
    "detection_commands (commands the robot finished between the faulty command and the one\n"
    "that detected it, largest over the runs).";

nlohmann::ordered_json Line(const std::string& phase, const teleprog::BoltsRunOptions& o,
                            const teleprog::BoltsRunResult& r) {
  nlohmann::ordered_json j{{"phase", phase},
                           {"seed", o.seed},
                           {"conservativeness", o.conservativeness},
                           {"completed", r.completed},
                           {"task_s", RoundTo(r.task_s, 2)},
                           {"points", r.points},
                           {"max_points", r.max_points},
                           {"commands", r.commands},
                           {"withdrawn", r.withdrawn},
                           {"bytes_per_command", RoundTo(r.bytes_per_command, 1)},
                           {"max_command_bytes", r.max_command_bytes},
                           {"link_use", RoundTo(r.link_use, 3)},
                           {"errors_injected", r.errors_injected},
                           {"errors_detected", r.errors_detected}};
  nlohmann::json errors = nlohmann::json::array();
  for (const auto& e : r.errors) {
    errors.push_back({{"command", e.command},
                      {"detected", e.detection},
                      {"state", e.state},
                      {"cause", e.cause},
                      {"reported_s", RoundTo(e.reported_s, 2)},
                      {"detection_commands", e.commands_after_faulty}});
  }
  j["errors"] = errors;
  return j;
}

int Main(int argc, char** argv) {
  int runs = 5;
  std::string profile_name = "acoustic";
  CLI::App app(
      "The bolting task over the acoustic link, teleprogrammed and move-and-wait, with the same "
      "simulated operator hand; then what each conservativeness level costs and catches.",
      "jig-bench-teleprogramming-model");
  app.footer(kFooter);
  app.add_option("--runs", runs, "runs each way, one loss pattern (seed) each (default 5)")
      ->check(CLI::Range(1, 1000))
      ->type_name("N");
  app.add_option("--profile", profile_name, "link profile (default acoustic)")->type_name("NAME");
  if (const auto status = core::ParseCommandLine(app, argc, argv)) return *status;
  const link::LinkProfile& profile = link::FindLinkProfile(profile_name);
  if (!profile.shaped()) {
    std::cerr << "jig-bench-teleprogramming: --profile must be a shaped link (got '" << profile_name
              << "')\n";
    return 2;
  }
  const link::LinkState& state = profile.states.front();

  std::vector<double> tele_s, wait_s;
  double link_use = 0, bytes = 0;
  int injected = 0, detected = 0, detection_commands = 0;
  for (int run = 0; run < runs; ++run) {
    for (const bool wait : {false, true}) {
      teleprog::BoltsRunOptions o;
      o.move_and_wait = wait;
      o.rate_bps = state.rate_bps;
      o.delay_s = state.delay_s;
      o.loss = state.loss;
      o.seed = static_cast<std::uint64_t>(run + 1);
      std::cerr << (wait ? "move-and-wait" : "teleprogramming") << " run " << run + 1 << "/" << runs
                << "...\n";
      const teleprog::BoltsRunResult r = teleprog::RunBolts(o);
      std::cout << Line(wait ? "move_and_wait" : "teleprogramming", o, r).dump() << std::endl;
      if (!r.completed) {
        std::cerr << "jig-bench-teleprogramming: the task did not complete\n";
        return 1;
      }
      if (wait) {
        wait_s.push_back(r.task_s);
        continue;
      }
      tele_s.push_back(r.task_s);
      link_use = std::max(link_use, r.link_use);
      bytes += r.bytes_per_command / runs;
      injected = r.errors_injected;
      detected = std::min(run == 0 ? r.errors_detected : detected, r.errors_detected);
      for (const auto& e : r.errors) {
        detection_commands = std::max(detection_commands, e.commands_after_faulty);
      }
    }
  }
  // Conservativeness: what each level costs (commands, bytes, time) and catches, with a
  // seized bolt in Hole2 as well as the misplaced hole.
  for (int level = 0; level <= 2; ++level) {
    teleprog::BoltsRunOptions o;
    o.conservativeness = level;
    o.rate_bps = state.rate_bps;
    o.delay_s = state.delay_s;
    o.loss = state.loss;
    o.layout.stuck_hole = "Hole2";
    std::cerr << "conservativeness " << level << "...\n";
    const teleprog::BoltsRunResult r = teleprog::RunBolts(o);
    auto line = Line("conservativeness", o, r);
    line["command_bytes_total"] = static_cast<long long>(r.bytes_per_command * r.commands + 0.5);
    std::cout << line.dump() << std::endl;
  }
  const double tp = Quantile(tele_s, 0.5), mw = Quantile(wait_s, 0.5);
  std::cout << nlohmann::ordered_json{{"summary", "teleprogramming"},
                                      {"profile", profile.name},
                                      {"runs", runs},
                                      {"teleprogramming_s", RoundTo(tp, 2)},
                                      {"move_and_wait_s", RoundTo(mw, 2)},
                                      {"speedup", RoundTo(mw / tp, 2)},
                                      {"link_use", RoundTo(link_use, 3)},
                                      {"bytes_per_command", RoundTo(bytes, 1)},
                                      {"errors_injected", injected},
                                      {"errors_detected", detected},
                                      {"detection_commands", detection_commands}}
                   .dump()
            << std::endl;
  return 0;
}

}  // namespace
}  // namespace jig::bench

int main(int argc, char** argv) {
  return jig::bench::RunMain("jig-bench-teleprogramming-model", jig::bench::Main, argc, argv);
}
