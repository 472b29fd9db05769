#pragma once

#include <jig/core/pose.h>

#include <string>
#include <vector>

namespace jig::core {

/** A tool the robot's hand can hold: synthetic fixtures may name it as their tool
 * condition (`tool=impact_wrench`), and the guided hand works at its tool point. */
struct ToolSpec {
  std::string name;     ///< e.g. "impact_wrench"
  std::string summary;  ///< one line for `help`
  /** The tool point and frame in the gripper's tcp frame (m); the tool's faces are
   * the planes normal to this frame's axes. */
  Pose point;
};

/** The known tools: gripper (the bare hand, at the tcp), impact_wrench, drill,
 * cutter, probe. */
const std::vector<ToolSpec>& KnownTools();

/** The names of KnownTools(), in order. */
std::vector<std::string> ToolNames();

/** nullptr when unknown. */
const ToolSpec* FindTool(const std::string& name);

/** @throws std::invalid_argument "unknown tool 'X' (known: gripper, impact_wrench, ...)". */
const ToolSpec& GetTool(const std::string& name);

}  // namespace jig::core
