#pragma once

#include <jig/core/pose.h>
#include <jig/mission/scenario.h>
#include <jig/world/scene.h>

#include <string>
#include <utility>
#include <vector>

namespace jig::mission {

/** A scenario ready to run: its model errors as asked for, its playbook and its scene. */
struct MissionSetup {
  Scenario scenario;
  Playbook playbook;
  world::Scene scene;

  /** Loads scenario `name_or_dir`: a name under `config_dir`/scenarios/, or a
   * directory (any argument with a '/') holding a `scenario` file. Each of
   * `model_errors` replaces the scenario's error of its object, or adds one.
   * @throws std::invalid_argument "no scenario 'X' (known: door, valve, ...)",
   *         "model error: the scene FILE has no object 'X'", or the files' own errors. */
  static MissionSetup Load(const std::string& name_or_dir, const std::string& config_dir,
                           const std::vector<std::pair<std::string, core::Pose>>& model_errors);
};

}  // namespace jig::mission
