#pragma once

// URDF text for the small robots the tests build.

#include <string>

namespace jig::test {

/** One URDF <joint>: `limit` holds the <limit> element's attributes (no element
 * when empty); `axis` and `rpy` are left out when empty. */
inline std::string JointXml(const std::string& name, const std::string& type,
                            const std::string& parent, const std::string& child,
                            const std::string& xyz = "0 0 0", const std::string& axis = "",
                            const std::string& limit = "", const std::string& rpy = "") {
  std::string xml = "  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" +
                    parent + "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\"";
  if (!rpy.empty()) xml += " rpy=\"" + rpy + "\"";
  xml += "/>";
  if (!axis.empty()) xml += "<axis xyz=\"" + axis + "\"/>";
  if (!limit.empty()) xml += "\n    <limit " + limit + "/>";
  return xml + "\n  </joint>\n";
}

}  // namespace jig::test
