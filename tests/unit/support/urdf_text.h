#pragma once

// URDF text for the small robots the tests build.

#include <string>

namespace jig::test {

/** One URDF <joint>: `limit` is the <limit> element's attributes (none when
 * empty), `axis` and `rpy` are left out when empty. */
struct UrdfJoint {
  std::string name, type, parent, child;
  std::string xyz = "0 0 0";
  std::string axis;
  std::string limit;
  std::string rpy;
};

inline std::string JointXml(const UrdfJoint& j) {
  std::string xml = "  <joint name=\"" + j.name + "\" type=\"" + j.type +
                    "\">\n    <parent link=\"" + j.parent + "\"/><child link=\"" + j.child +
                    "\"/><origin xyz=\"" + j.xyz + "\"";
  if (!j.rpy.empty()) xml += " rpy=\"" + j.rpy + "\"";
  xml += "/>";
  if (!j.axis.empty()) xml += "<axis xyz=\"" + j.axis + "\"/>";
  if (!j.limit.empty()) xml += "\n    <limit " + j.limit + "/>";
  return xml + "\n  </joint>\n";
}

}  // namespace jig::test
