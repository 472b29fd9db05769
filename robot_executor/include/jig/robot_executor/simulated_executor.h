#pragma once

#include <jig/core/pose.h>
#include <jig/execution/executor.h>
#include <jig/execution/simulator.h>
#include <jig/robot/robot_model.h>
#include <jig/world/scene.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace jig::robot_executor {

/** The true pose of a scene object: its nominal pose times `delta` (object frame). */
using ModelError = std::pair<std::string, core::Pose>;

/** The executor on the built-in simulated robot, modelling a scene's task objects. */
class SimulatedExecutor {
 public:
  /** `model` must outlive this. `base` is the base's start pose. A `saved` simulator state
   * (SimulatedRobot::SaveState of an executor that was killed) puts the robot and the task
   * objects back where they were, at rest; "" for a fresh start.
   * @throws std::invalid_argument "--model-error: the scene has no task object 'NAME'", or
   *         "simulator state: REASON". */
  SimulatedExecutor(const robot::RobotModel& model, const world::Scene& scene,
                    const core::Pose& base, const std::vector<ModelError>& model_errors,
                    const std::string& saved = "");

  execution::Executor& executor() { return executor_; }
  /** The executor's robot (owned by the executor). */
  const execution::SimulatedRobot& simulator() const { return *simulator_; }

 private:
  SimulatedExecutor(const robot::RobotModel& model,
                    std::unique_ptr<execution::SimulatedRobot> simulator);
  static std::unique_ptr<execution::SimulatedRobot> MakeSimulator(
      const robot::RobotModel& model, const world::Scene& scene, const core::Pose& base,
      const std::vector<ModelError>& model_errors, const std::string& saved);

  const execution::SimulatedRobot* simulator_;
  execution::Executor executor_;
};

/** A rate or a speed option's value in (0, 10000].
 * @throws std::invalid_argument "OPTION must be a number in (0, 10000] (got 'TEXT')". */
double ParseRate(const std::string& option, const std::string& text);

/** The link profiles and their robot state rates, for --help:
 * "local (100 Hz), drc-good (10 Hz), ...". */
std::string LinkRatesText();

}  // namespace jig::robot_executor
