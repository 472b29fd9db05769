#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace jig::core {

/** The types a fixture parameter can have. */
enum class ParamType {
  kNumber,   ///< a double; text "0.05", "90deg" (converted to radians)
  kText,     ///< a string; text "left"
  kVector,   ///< a 3-vector; text "0 0 1"
  kPoints,   ///< a list of 3-vectors; text "0 0 0; 1 0 0; 1 1 0"
  kLabels,   ///< labeled numbers (angles); text "min:0 max:90deg goal:90deg"
  kNumbers,  ///< a list of doubles; text "1 2 3"
};

using Points = std::vector<Eigen::Vector3d>;
using Labels = std::map<std::string, double>;
using ParamValue =
    std::variant<double, std::string, Eigen::Vector3d, Points, Labels, std::vector<double>>;
using ParamMap = std::map<std::string, ParamValue>;

/** "number", "text", "vector", "points", "labels", "numbers". */
const char* ParamTypeName(ParamType type);

ParamType TypeOf(const ParamValue& value);

/** Parses `text` as a value of `type`.
 * @throws std::invalid_argument naming `param_name` and quoting `text` when it
 *         does not parse or holds a non-finite number. */
ParamValue ParseParam(const std::string& param_name, ParamType type, const std::string& text);

/** The text form ParseParam reads back to the same value (17 significant digits). */
std::string FormatParam(const ParamValue& value);

/** Equality with exact doubles. */
bool ParamEquals(const ParamValue& a, const ParamValue& b);

}  // namespace jig::core
