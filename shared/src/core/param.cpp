#include <jig/core/frame_ref.h>
#include <jig/core/param.h>
#include <jig/core/text.h>

#include <cmath>
#include <stdexcept>

namespace jig::core {
namespace {

std::string Prefix(const std::string& param_name) { return "parameter " + param_name + ": "; }

// One number token; `where` names the token inside a larger text ("" for a lone number).
double ParseOneNumber(const std::string& param_name, const std::string& token, bool allow_deg,
                      const std::string& where) {
  double value = 0;
  if (!ParseNumberToken(token, allow_deg, &value)) {
    throw std::invalid_argument(Prefix(param_name) + "\"" + token + "\" is not a number" + where);
  }
  if (!std::isfinite(value)) {
    throw std::invalid_argument(Prefix(param_name) + "\"" + token + "\" is not a finite number" +
                                where);
  }
  return value;
}

bool ParseThree(const std::string& param_name, const std::string& text, const std::string& where,
                Eigen::Vector3d* out) {
  const std::vector<std::string> tokens = SplitWhitespace(text);
  if (tokens.size() != 3) return false;
  for (int i = 0; i < 3; ++i) (*out)[i] = ParseOneNumber(param_name, tokens[i], false, where);
  return true;
}

}  // namespace

const char* ParamTypeName(ParamType type) {
  switch (type) {
    case ParamType::kNumber:
      return "number";
    case ParamType::kText:
      return "text";
    case ParamType::kVector:
      return "vector";
    case ParamType::kPoints:
      return "points";
    case ParamType::kLabels:
      return "labels";
    case ParamType::kNumbers:
      return "numbers";
  }
  return "unknown";
}

ParamType TypeOf(const ParamValue& value) {
  // The variant's alternatives are in ParamType order.
  return static_cast<ParamType>(value.index());
}

ParamValue ParseParam(const std::string& param_name, ParamType type, const std::string& text) {
  switch (type) {
    case ParamType::kNumber: {
      const std::string token = Trim(text);
      return ParseOneNumber(param_name, token, true, "");
    }
    case ParamType::kText:
      // Kept verbatim so that FormatParam reads back the same string.
      return text;
    case ParamType::kVector: {
      Eigen::Vector3d v;
      if (!ParseThree(param_name, text, " (in \"" + text + "\")", &v)) {
        throw std::invalid_argument(Prefix(param_name) + "expected 3 numbers \"x y z\", got \"" +
                                    text + "\"");
      }
      return v;
    }
    case ParamType::kPoints: {
      Points points;
      if (Trim(text).empty()) return points;
      std::vector<std::string> pieces = Split(text, ';');
      // A trailing ';' is a harmless typo.
      if (pieces.size() > 1 && Trim(pieces.back()).empty()) pieces.pop_back();
      for (size_t i = 0; i < pieces.size(); ++i) {
        Eigen::Vector3d p;
        if (!ParseThree(param_name, pieces[i], " (in \"" + text + "\")", &p)) {
          throw std::invalid_argument(Prefix(param_name) + "point " + std::to_string(i) + " \"" +
                                      Trim(pieces[i]) + "\" is not 3 numbers \"x y z\" (in \"" +
                                      text + "\")");
        }
        points.push_back(p);
      }
      return points;
    }
    case ParamType::kLabels: {
      Labels labels;
      for (const std::string& token : SplitWhitespace(text)) {
        const auto colon = token.find(':');
        if (colon == std::string::npos) {
          throw std::invalid_argument(Prefix(param_name) + "\"" + token +
                                      "\" is not \"label:value\"");
        }
        const std::string label = token.substr(0, colon);
        if (!IsValidName(label)) {
          throw std::invalid_argument(Prefix(param_name) + "label '" + label + "' in \"" + token +
                                      "\" is not a valid name");
        }
        if (labels.count(label) > 0) {
          throw std::invalid_argument(Prefix(param_name) + "label '" + label +
                                      "' appears twice in \"" + text + "\"");
        }
        labels[label] =
            ParseOneNumber(param_name, token.substr(colon + 1), true, " (label '" + label + "')");
      }
      return labels;
    }
    case ParamType::kNumbers: {
      std::vector<double> numbers;
      for (const std::string& token : SplitWhitespace(text)) {
        numbers.push_back(ParseOneNumber(param_name, token, true, " (in \"" + text + "\")"));
      }
      return numbers;
    }
  }
  throw std::invalid_argument(Prefix(param_name) + "unknown parameter type");
}

std::string FormatParam(const ParamValue& value) {
  switch (TypeOf(value)) {
    case ParamType::kNumber:
      return FormatNumber(std::get<double>(value));
    case ParamType::kText:
      return std::get<std::string>(value);
    case ParamType::kVector:
      return FormatVector(std::get<Eigen::Vector3d>(value));
    case ParamType::kPoints: {
      std::vector<std::string> pieces;
      for (const auto& p : std::get<Points>(value)) pieces.push_back(FormatVector(p));
      return Join(pieces, "; ");
    }
    case ParamType::kLabels: {
      std::vector<std::string> pieces;
      for (const auto& [label, number] : std::get<Labels>(value)) {
        pieces.push_back(label + ":" + FormatNumber(number));
      }
      return Join(pieces, " ");
    }
    case ParamType::kNumbers: {
      std::vector<std::string> pieces;
      for (double number : std::get<std::vector<double>>(value)) {
        pieces.push_back(FormatNumber(number));
      }
      return Join(pieces, " ");
    }
  }
  return "";
}

bool ParamEquals(const ParamValue& a, const ParamValue& b) {
  if (a.index() != b.index()) return false;
  switch (TypeOf(a)) {
    case ParamType::kNumber:
      return std::get<double>(a) == std::get<double>(b);
    case ParamType::kText:
      return std::get<std::string>(a) == std::get<std::string>(b);
    case ParamType::kVector:
      return std::get<Eigen::Vector3d>(a) == std::get<Eigen::Vector3d>(b);
    case ParamType::kPoints: {
      const Points& pa = std::get<Points>(a);
      const Points& pb = std::get<Points>(b);
      if (pa.size() != pb.size()) return false;
      for (size_t i = 0; i < pa.size(); ++i) {
        if (pa[i] != pb[i]) return false;
      }
      return true;
    }
    case ParamType::kLabels:
      return std::get<Labels>(a) == std::get<Labels>(b);
    case ParamType::kNumbers:
      return std::get<std::vector<double>>(a) == std::get<std::vector<double>>(b);
  }
  return false;
}

}  // namespace jig::core
