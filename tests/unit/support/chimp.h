#pragma once

// The built-in CHIMP-like robot of every test that needs the real robot, and
// the fixtures the tests build the way an operator does.

#include <jig/core/fixture_store.h>
#include <jig/robot/robot_model.h>

#include <Eigen/Geometry>
#include <map>
#include <string>

namespace jig::test {

inline std::string ChimpPath() { return std::string(JIG_SOURCE_DIR) + "/config/robots/chimp.urdf"; }

/** The robot, loaded once. */
inline const robot::RobotModel& Chimp() {
  static const robot::RobotModel model = robot::RobotModel::FromUrdfFile(ChimpPath());
  return model;
}

/** Every joint at zero, clamped into its limits. */
inline Eigen::VectorXd Home() {
  return Chimp().Clamp(Eigen::VectorXd::Zero(Chimp().num_variables()));
}

/** The arm folded in front of the chest (the planning benchmark's ready posture). */
inline Eigen::VectorXd Ready() {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(Chimp().num_variables());
  const double ready[7] = {0, -0.2, 0, 2.0, 0, 0.6, 0};
  for (int i = 0; i < 7; ++i) {
    q[Chimp().VariableIndex("arm_joint_" + std::to_string(i + 1))] = ready[i];
  }
  return Chimp().Clamp(q);
}

/** The gripper tool frame's pose at `q`, the base at `base`, as fixtures and
 * TSRs take poses. */
inline core::Pose TcpPose(const Eigen::VectorXd& q,
                          const core::Pose& base = core::Pose::Identity()) {
  return core::Pose::FromIsometry(
      Chimp().LinkPose(q, Chimp().LinkIndex("gripper_tcp"), base.ToIsometry()));
}

/** Fixtures made the way an operator makes them: validated by the store. */
class FixtureBuilder {
 public:
  void Add(const std::string& kind, const std::string& name, const core::FrameRef& parent,
           const core::Pose& pose, const std::map<std::string, std::string>& params) {
    store_.Apply(store_.PrepareCreate(author_, kind, name, parent, pose, params));
  }
  core::FixtureMap all() const { return store_.all(); }

 private:
  core::FixtureStore store_;
  core::Author author_{"ana", 1};
};

}  // namespace jig::test
