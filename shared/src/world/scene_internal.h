#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "jig/world/scene.h"

namespace jig::world::internal {

// Words of a scene line: whitespace-separated, double quotes group (and are
// removed), '#' outside a word starts a comment.
// @throws std::invalid_argument "unterminated quote".
std::vector<std::string> SplitSceneWords(const std::string& line);

// One finite number in strtod syntax (no "deg" suffix), surrounding blanks allowed.
bool ParsePlainNumber(const std::string& text, double* value);
// Whitespace-separated numbers; false if any token is not a finite number.
bool ParsePlainNumbers(const std::string& text, std::vector<double>* values);

// A validated parameter of `object` (the scene parser checked its form).
double NumberParam(const SceneObject& object, const std::string& key);
Eigen::Vector3d VectorParam(const SceneObject& object, const std::string& key);

// "%g"-like short form for messages.
std::string FormatCompact(double value);

// The shortest decimal form that strtod reads back to exactly `value`.
std::string FormatExact(double value);

}  // namespace jig::world::internal
