#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/link/profile.h>
#include <jig/robot_executor/simulated_executor.h>

#include <cmath>
#include <stdexcept>

namespace jig::robot_executor {

std::unique_ptr<execution::SimulatedRobot> SimulatedExecutor::MakeSimulator(
    const robot::RobotModel& model, const world::Scene& scene, const core::Pose& base,
    const std::vector<ModelError>& model_errors, const std::string& saved) {
  auto sim = std::make_unique<execution::SimulatedRobot>(model);
  sim->LoadScene(scene);
  for (const auto& [object, delta] : model_errors) {
    if (!sim->FindObject(object)) {
      throw std::invalid_argument("--model-error: the scene has no task object '" + object + "'");
    }
    sim->SetModelError(object, delta.ToIsometry());
  }
  sim->SetBase(base);
  if (!saved.empty()) sim->RestoreState(saved);
  return sim;
}

SimulatedExecutor::SimulatedExecutor(const robot::RobotModel& model, const world::Scene& scene,
                                     const core::Pose& base,
                                     const std::vector<ModelError>& model_errors,
                                     const std::string& saved)
    : SimulatedExecutor(model, MakeSimulator(model, scene, base, model_errors, saved)) {}

SimulatedExecutor::SimulatedExecutor(const robot::RobotModel& model,
                                     std::unique_ptr<execution::SimulatedRobot> simulator)
    : simulator_(simulator.get()), executor_(model, std::move(simulator)) {}

double ParseRate(const std::string& option, const std::string& text) {
  double v = 0;
  if (!core::ParseNumberToken(text, false, &v) || !std::isfinite(v) || v <= 0 || v > 10000) {
    throw std::invalid_argument(option + " must be a number in (0, 10000] (got '" + text + "')");
  }
  return v;
}

std::string LinkRatesText() {
  std::string links;
  for (const auto& p : link::LinkProfiles()) {
    links += fmt::format("{}{} ({} Hz)", links.empty() ? "" : ", ", p.name, p.robot_state_hz);
  }
  return links;
}

}  // namespace jig::robot_executor
