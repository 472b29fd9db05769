#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace jig::core {

/** The one text and number module of jig: every parser of a number from text and
 * every formatter of a number to text goes through here (fmt for the rest). */

/** The shortest decimal form that reads back to exactly `value` ("0.1", not
 * "0.10000000000000001"); "nan", "inf", "-inf" for non-finite values. */
std::string FormatNumber(double value);

/** `value` with `digits` digits after the decimal point ("1.50"). */
std::string FormatFixed(double value, int digits);

/** "x y z" with FormatNumber. */
std::string FormatVector(const Eigen::Vector3d& v);

/** Splits on whitespace, dropping empty pieces. */
std::vector<std::string> SplitWhitespace(const std::string& text);

/** Splits on `separator`, keeping empty pieces. */
std::vector<std::string> Split(const std::string& text, char separator);

/** `text` without leading and trailing whitespace. */
std::string Trim(const std::string& text);

/** Joins with `separator` (", " by default). */
std::string Join(const std::vector<std::string>& items, const std::string& separator = ", ");

/** Parses one whole token as a double (decimal strtod syntax without hexadecimal
 * floats or leading blanks; "nan" and "inf" are read and left to the caller to
 * refuse). With `allow_deg`, a "deg" suffix converts degrees to radians.
 * @return false when the token is not a number. */
bool ParseNumberToken(const std::string& token, bool allow_deg, double* value);

/** Parses one whole token as a finite double.
 * @param what names the value in the error, e.g. "--speed".
 * @throws std::invalid_argument "WHAT must be a number (got 'TOKEN')". */
double ParseNumber(const std::string& token, const std::string& what, bool allow_deg = false);

/** Parses a finite double in [lo, hi].
 * @throws std::invalid_argument "WHAT must be a number in [LO, HI] (got 'TOKEN')". */
double ParseNumberIn(const std::string& token, const std::string& what, double lo, double hi);

/** Parses a whole decimal integer.
 * @throws std::invalid_argument "WHAT must be an integer (got 'TOKEN')". */
long long ParseInteger(const std::string& token, const std::string& what);

}  // namespace jig::core
