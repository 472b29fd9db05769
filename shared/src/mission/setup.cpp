#include <jig/core/text.h>
#include <jig/mission/setup.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace jig::mission {

namespace fs = std::filesystem;

MissionSetup MissionSetup::Load(
    const std::string& name_or_dir, const std::string& config_dir,
    const std::vector<std::pair<std::string, core::Pose>>& model_errors) {
  const std::string scenarios = config_dir + "/scenarios";
  const std::string dir =
      name_or_dir.find('/') == std::string::npos ? scenarios + "/" + name_or_dir : name_or_dir;
  if (!fs::is_regular_file(dir + "/scenario")) {
    std::vector<std::string> known;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(scenarios, ec)) {
      if (fs::is_regular_file(e.path() / "scenario")) known.push_back(e.path().filename().string());
    }
    std::sort(known.begin(), known.end());
    throw std::invalid_argument("no scenario '" + name_or_dir + "' (known: " + core::Join(known) +
                                ")");
  }
  Scenario scenario = Scenario::FromFile(dir + "/scenario", config_dir);
  for (const auto& [object, pose] : model_errors) {
    bool replaced = false;
    for (auto& [name, error] : scenario.model_errors) {
      if (name == object) error = pose, replaced = true;
    }
    if (!replaced) scenario.model_errors.emplace_back(object, pose);
  }
  Playbook playbook = Playbook::FromFile(scenario.playbook_path);
  world::Scene scene = world::Scene::FromFile(scenario.scene_path);
  for (const auto& [object, pose] : scenario.model_errors) {
    if (!scene.Find(object)) {
      throw std::invalid_argument("model error: the scene " + scenario.scene_path +
                                  " has no object '" + object + "'");
    }
  }
  return {std::move(scenario), std::move(playbook), std::move(scene)};
}

}  // namespace jig::mission
