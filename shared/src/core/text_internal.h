#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace jig::core::internal {

// The shortest decimal form that strtod reads back to exactly `value`
// ("0.1", not "0.10000000000000001"); "nan", "inf", "-inf" for non-finite values.
std::string FormatNumber(double value);

// "x y z" with FormatNumber.
std::string FormatVector(const Eigen::Vector3d& v);

// Splits on whitespace, dropping empty pieces.
std::vector<std::string> SplitWhitespace(const std::string& text);

// Splits on `separator`, keeping empty pieces.
std::vector<std::string> Split(const std::string& text, char separator);

std::string Trim(const std::string& text);

// Joins with ", ".
std::string Join(const std::vector<std::string>& items, const std::string& separator = ", ");

// Parses one whole token as a double (strtod syntax, so "nan" and "inf" are
// read and left to the caller to refuse). With `allow_deg`, a "deg" suffix
// converts degrees to radians. False when the token is not a number.
bool ParseNumberToken(const std::string& token, bool allow_deg, double* value);

}  // namespace jig::core::internal
