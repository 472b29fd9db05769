#include <jig/core/text.h>
#include <jig/core/tools.h>

#include <stdexcept>

namespace jig::core {

const std::vector<ToolSpec>& KnownTools() {
  // Tool points along the tcp's z (the approach direction), where each tool works.
  static const std::vector<ToolSpec> tools{
      {"gripper", "the bare gripper, working at its tcp", Pose::Identity()},
      {"impact_wrench", "impact wrench, socket 12 cm beyond the tcp",
       Pose::FromXyzRpy(0, 0, 0.12, 0, 0, 0)},
      {"drill", "drill, bit tip 15 cm beyond the tcp", Pose::FromXyzRpy(0, 0, 0.15, 0, 0, 0)},
      {"cutter", "rotary cutter, cutting tip 20 cm beyond the tcp",
       Pose::FromXyzRpy(0, 0, 0.2, 0, 0, 0)},
      {"probe", "contact probe, tip 10 cm beyond the tcp", Pose::FromXyzRpy(0, 0, 0.1, 0, 0, 0)},
  };
  return tools;
}

std::vector<std::string> ToolNames() {
  std::vector<std::string> names;
  for (const ToolSpec& t : KnownTools()) names.push_back(t.name);
  return names;
}

const ToolSpec* FindTool(const std::string& name) {
  for (const ToolSpec& t : KnownTools()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const ToolSpec& GetTool(const std::string& name) {
  if (const ToolSpec* t = FindTool(name)) return *t;
  throw std::invalid_argument("unknown tool '" + name + "' (known: " + Join(ToolNames()) + ")");
}

}  // namespace jig::core
