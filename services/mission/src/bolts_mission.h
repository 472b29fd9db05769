// The teleprogramming scenario (config/scenarios/bolts): the remote site and one station
// across the acoustic link, judged against the site's truth.
#pragma once

#include <string>

#include "mission_runner.h"

namespace jig::mission {

/** Whether `dir`/scenario declares a teleprogramming scenario (`teleprog bolts`). */
bool IsTeleprogScenario(const std::string& dir);

/** Runs the bolting task of scenario directory `dir`: jig-executor --teleprog on the
 * robot side and a jig station playing the scenario's playbook on the operator side of
 * the scenario's link (needs network namespaces; says so and returns 1 without them).
 * Prints the score and, with options.json, a JSON summary last (scenario, points,
 * max_points, task_s, errors_detected, errors_injected, commands, bytes_per_command,
 * link_use). Returns 0 with full points, 1 otherwise, 2 for a bad scenario. */
int RunBoltsMission(const std::string& dir, const RunOptions& options);

}  // namespace jig::mission
