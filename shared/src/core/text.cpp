#include <fmt/format.h>
#include <jig/core/text.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace jig::core {

std::string FormatNumber(double value) {
  // printf prints "-nan" for some NaNs; messages should read the same whatever the sign bit.
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  // 17 significant digits always round-trip; fewer usually do and read better.
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

std::string FormatFixed(double value, int digits) {
  if (std::isnan(value)) return "nan";
  return fmt::format("{:.{}f}", value, digits);
}

std::string FormatVector(const Eigen::Vector3d& v) {
  return FormatNumber(v.x()) + " " + FormatNumber(v.y()) + " " + FormatNumber(v.z());
}

std::vector<std::string> SplitWhitespace(const std::string& text) {
  std::vector<std::string> pieces;
  std::string current;
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
      if (!current.empty()) pieces.push_back(std::move(current));
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) pieces.push_back(std::move(current));
  return pieces;
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> pieces(1);
  for (char c : text) {
    if (c == separator) {
      pieces.emplace_back();
    } else {
      pieces.back() += c;
    }
  }
  return pieces;
}

std::string Trim(const std::string& text) {
  const char* kSpace = " \t\n\r\f\v";
  const auto begin = text.find_first_not_of(kSpace);
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(kSpace);
  return text.substr(begin, end - begin + 1);
}

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

bool ParseNumberToken(const std::string& token, bool allow_deg, double* value) {
  std::string number = token;
  bool degrees = false;
  if (allow_deg && number.size() > 3 && number.compare(number.size() - 3, 3, "deg") == 0) {
    number.resize(number.size() - 3);
    degrees = true;
  }
  if (number.empty()) return false;
  // strtod would skip leading blanks; a token with them is not a number.
  if (number[0] == ' ' || number[0] == '\t') return false;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size()) return false;
  // Hexadecimal floats are strtod syntax but not something an operator means.
  if (number.find_first_of("xX") != std::string::npos) return false;
  // Overflow gives inf (refused later as non-finite); underflow to a tiny value is fine.
  *value = degrees ? parsed * (M_PI / 180.0) : parsed;
  return true;
}

double ParseNumber(const std::string& token, const std::string& what, bool allow_deg) {
  double value = 0;
  if (!ParseNumberToken(token, allow_deg, &value) || !std::isfinite(value)) {
    throw std::invalid_argument(fmt::format("{} must be a number (got '{}')", what, token));
  }
  return value;
}

double ParseNumberIn(const std::string& token, const std::string& what, double lo, double hi) {
  double value = 0;
  if (!ParseNumberToken(token, false, &value) || !std::isfinite(value) || value < lo ||
      value > hi) {
    // fmt's shortest form: "[0.1, 1000]" where %g's shortest would say "1e+03".
    throw std::invalid_argument(
        fmt::format("{} must be a number in [{}, {}] (got '{}')", what, lo, hi, token));
  }
  return value;
}

long long ParseInteger(const std::string& token, const std::string& what) {
  const std::string trimmed = token;
  bool ok = !trimmed.empty();
  std::size_t i = (ok && (trimmed[0] == '-' || trimmed[0] == '+')) ? 1 : 0;
  if (i == trimmed.size()) ok = false;
  for (; ok && i < trimmed.size(); ++i) ok = trimmed[i] >= '0' && trimmed[i] <= '9';
  long long value = 0;
  if (ok) {
    errno = 0;
    value = std::strtoll(trimmed.c_str(), nullptr, 10);
    ok = errno == 0;
  }
  if (!ok)
    throw std::invalid_argument(fmt::format("{} must be an integer (got '{}')", what, token));
  return value;
}

}  // namespace jig::core
