// jig-world, jig-executor (the simulated robot at the lever valve) and jig-planner on the
// valves scene, for one test in its own folder and on its own domain.
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>

#include "harness.h"
#include "lever_fixtures.h"
#include "readiness.h"

namespace jig::testing {

struct Services {
  /** `speed`: the simulated robot's (20: faster than real time; 1: real time). */
  explicit Services(const std::string& test, const std::string& speed = "20")
      : dir(TestDir(test)),
        domain(std::to_string(TestDomain())),
        world({Bin("jig-world"), "--domain", domain, "--scene",
               std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene", "--no-watch"},
              dir + "/world.log"),
        executor({Bin("jig-executor"), "--domain", domain, "--scene",
                  std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene", "--speed", speed,
                  "--base", "0 -0.55 0 0 0 0"},
                 dir + "/executor.log"),
        planner({Bin("jig-planner"), "--domain", domain}, dir + "/planner.log") {
    WaitUntilReady();
  }
  // Until the world map is published, the executor's status and state are on
  // their topics and a planner reads requests (it gets the durable map as this
  // test did). @throws std::runtime_error (failing the test) with what is missing.
  void WaitUntilReady() {
    using namespace std::chrono_literals;
    Readiness ready;
    const auto check = [&ready](bool ok, const Process& process) {
      if (!ok) throw std::runtime_error(ready.missing() + "\n" + ReadFile(process.log()));
    };
    check(ready.WaitForWorld("valves", 20s), world);
    check(ready.WaitForExecutor(20s), executor);
    check(ready.WaitForPlanner(20s), planner);
  }
  // ana's client: the lever valve's fixtures, a moment for the planner and the
  // executor to see them and the robot state, then `script`.
  Process StartAna(const std::string& script) const {
    return StartClient(dir, "ana", std::string(kLeverFixtures) + "sleep 1\n" + script);
  }
  std::string dir;
  std::string domain;
  Process world, executor, planner;
};

}  // namespace jig::testing
