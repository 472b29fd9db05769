#include "jig/world/scene.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "jig/core/frame_ref.h"
#include "jig/core/param.h"
#include "scene_internal.h"
#include "jig/core/words.h"

namespace jig::world {
namespace internal {

namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

std::vector<std::string> SplitSceneWords(const std::string& line) {
  // The conventions of jig's command line.
  return core::SplitWords(line);
}

bool ParsePlainNumber(const std::string& text, double* value) {
  std::string t = text;
  while (!t.empty() && IsSpace(t.front())) t.erase(t.begin());
  while (!t.empty() && IsSpace(t.back())) t.pop_back();
  if (t.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParsePlainNumbers(const std::string& text, std::vector<double>* values) {
  values->clear();
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    double v = 0;
    if (!ParsePlainNumber(token, &v)) return false;
    values->push_back(v);
  }
  return true;
}

double NumberParam(const SceneObject& object, const std::string& key) {
  double v = 0;
  ParsePlainNumber(object.params.at(key), &v);
  return v;
}

Eigen::Vector3d VectorParam(const SceneObject& object, const std::string& key) {
  std::vector<double> v;
  ParsePlainNumbers(object.params.at(key), &v);
  return Eigen::Vector3d(v.at(0), v.at(1), v.at(2));
}

}  // namespace internal

namespace {

using internal::ParsePlainNumber;
using internal::ParsePlainNumbers;

enum class Check {
  kPositive,        // a number > 0
  kNonNegative,     // a number >= 0
  kPositiveVector,  // 3 numbers > 0
  kChoice,          // one of `choices`
  kDegreeRange,     // 2 numbers (degrees), lower < upper
  kPolygon,         // >= 3 points "x y z; ..."
};

struct ParamSpec {
  const char* name;
  Check check;
  const char* fallback;  // nullptr: required; "": optional without default
  std::vector<std::string> choices = {};
};

struct TypeSpec {
  const char* type;
  std::vector<ParamSpec> params;
};

const std::vector<TypeSpec>& Types() {
  static const std::vector<TypeSpec> types = {
      {"box", {{"size", Check::kPositiveVector, nullptr}}},
      {"cylinder", {{"radius", Check::kPositive, nullptr}, {"length", Check::kPositive, nullptr}}},
      {"sphere", {{"radius", Check::kPositive, nullptr}}},
      {"wall", {{"size", Check::kPositiveVector, nullptr}, {"cut", Check::kPolygon, ""}}},
      {"valve",
       {{"kind", Check::kChoice, nullptr, {"lever", "wheel"}},
        {"radius", Check::kPositive, ""},
        {"handle_length", Check::kPositive, ""},
        {"handle_radius", Check::kPositive, "0.015"},
        {"stem_length", Check::kPositive, "0.1"},
        {"body", Check::kPositiveVector, "0.15 0.15 0.1"},
        {"friction_coulomb", Check::kNonNegative, "2"},
        {"friction_viscous", Check::kNonNegative, "0.5"},
        {"stops", Check::kDegreeRange, ""}}},
      {"door",
       {{"size", Check::kPositiveVector, nullptr},
        {"hinge", Check::kChoice, nullptr, {"left", "right"}},
        {"handle_height", Check::kPositive, "0.95"},
        {"handle_length", Check::kPositive, "0.12"},
        {"handle_radius", Check::kPositive, "0.012"},
        {"spring", Check::kNonNegative, "0"},
        {"latch_turn", Check::kPositive, "45"},
        {"opens", Check::kChoice, "pull", {"pull", "push"}}}},
      {"debris", {{"size", Check::kPositiveVector, nullptr}, {"mass", Check::kPositive, "2"}}},
      {"drill",
       {{"size", Check::kPositiveVector, nullptr},
        {"handle_radius", Check::kPositive, "0.02"},
        {"handle_length", Check::kPositive, "0.12"},
        {"mass", Check::kPositive, "1.5"},
        {"bit_length", Check::kNonNegative, "0.05"}}},
      {"drop_zone", {{"size", Check::kPositiveVector, nullptr}}},
  };
  return types;
}

std::string Quote(const std::string& text) { return "\"" + text + "\""; }

std::string Join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

// The problem with `value` of `spec`, or "" when it is fine.
std::string CheckValue(const ParamSpec& spec, const std::string& value) {
  const std::string name = spec.name;
  const std::string got = " (got " + Quote(value) + ")";
  switch (spec.check) {
    case Check::kPositive: {
      double v = 0;
      if (!ParsePlainNumber(value, &v) || v <= 0) return name + " must be a positive number" + got;
      return "";
    }
    case Check::kNonNegative: {
      double v = 0;
      if (!ParsePlainNumber(value, &v) || v < 0) return name + " must be a number >= 0" + got;
      return "";
    }
    case Check::kPositiveVector: {
      std::vector<double> v;
      bool ok = ParsePlainNumbers(value, &v) && v.size() == 3;
      for (double x : v) ok = ok && x > 0;
      if (!ok) return name + " must have 3 positive numbers" + got;
      return "";
    }
    case Check::kChoice: {
      for (const std::string& c : spec.choices) {
        if (value == c) return "";
      }
      return name + " must be " + Join(spec.choices, " or ") + got;
    }
    case Check::kDegreeRange: {
      std::vector<double> v;
      if (!ParsePlainNumbers(value, &v) || v.size() != 2 || !(v[0] < v[1])) {
        return name + " must be 2 numbers in degrees, lower < upper" + got;
      }
      return "";
    }
    case Check::kPolygon: {
      try {
        const core::ParamValue p = core::ParseParam(name, core::ParamType::kPoints, value);
        if (std::get<core::Points>(p).size() >= 3) return "";
      } catch (const std::invalid_argument&) {
      }
      return name + " must be at least 3 points \"x y z; x y z; ...\"" + got;
    }
  }
  return "";
}

const TypeSpec* FindType(const std::string& type) {
  for (const TypeSpec& t : Types()) {
    if (type == t.type) return &t;
  }
  return nullptr;
}

std::vector<std::string> ParamNames(const TypeSpec& spec) {
  std::vector<std::string> names = {"pose"};
  for (const ParamSpec& p : spec.params) names.push_back(p.name);
  return names;
}

// Rules between parameters of one type, after each passed its own check.
std::string CheckObject(const SceneObject& object) {
  const auto has = [&](const char* key) { return object.params.count(key) > 0; };
  if (object.type == "valve") {
    const bool lever = object.params.at("kind") == "lever";
    if (lever && !has("handle_length")) return "kind=lever needs handle_length";
    if (!lever && !has("radius")) return "kind=wheel needs radius";
    if (lever && has("radius")) return "radius is for kind=wheel (a lever has handle_length)";
    if (!lever && has("handle_length")) {
      return "handle_length is for kind=lever (a wheel has radius)";
    }
    if (!lever && internal::NumberParam(object, "handle_radius") >=
                      internal::NumberParam(object, "radius")) {
      return "handle_radius must be smaller than radius";
    }
  } else if (object.type == "door") {
    const Eigen::Vector3d size = internal::VectorParam(object, "size");
    const double h = internal::NumberParam(object, "handle_height");
    if (h >= size.z()) {
      return "handle_height (" + object.params.at("handle_height") +
             ") must be below the panel height (" + internal::FormatCompact(size.z()) + ")";
    }
    if (internal::NumberParam(object, "handle_length") >= size.y()) {
      return "handle_length must be shorter than the panel width";
    }
  }
  return "";
}

}  // namespace

namespace internal {

std::string FormatCompact(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string FormatExact(double value) {
  char buffer[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

}  // namespace internal

const std::vector<std::string>& ObjectTypes() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const TypeSpec& t : Types()) n.push_back(t.type);
    return n;
  }();
  return names;
}

Scene Scene::FromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read scene file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument("cannot read scene file '" + path + "'");
  return FromString(text.str(), path);
}

Scene Scene::FromString(const std::string& text, const std::string& source) {
  Scene scene;
  scene.source = source;
  std::map<std::string, int> name_lines;
  int resolution_line = 0;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = source + ":" + std::to_string(line_number) + ": ";
    const auto fail = [&](const std::string& what) { throw std::invalid_argument(where + what); };
    std::vector<std::string> words;
    try {
      words = internal::SplitSceneWords(line);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    if (words.empty()) continue;

    if (words[0] == "resolution") {
      if (words.size() != 2) fail("resolution takes one value, e.g. 'resolution 0.02'");
      if (resolution_line > 0) {
        fail("resolution is given twice (first on line " + std::to_string(resolution_line) + ")");
      }
      double r = 0;
      if (!ParsePlainNumber(words[1], &r) || r <= 0) {
        fail("resolution must be a positive number (got " + Quote(words[1]) + ")");
      }
      if (r < 0.001) fail("resolution must be at least 0.001 m (got " + Quote(words[1]) + ")");
      scene.resolution = r;
      resolution_line = line_number;
      continue;
    }

    const TypeSpec* spec = FindType(words[0]);
    if (spec == nullptr) {
      fail("unknown object type '" + words[0] + "' (known: resolution, " +
           Join(ObjectTypes(), ", ") + ")");
    }
    if (words.size() < 2 || words[1].find('=') != std::string::npos) {
      fail(words[0] + " needs a name: " + words[0] + " NAME key=value ...");
    }
    SceneObject object;
    object.type = words[0];
    object.name = words[1];
    if (!core::IsValidName(object.name)) {
      fail(object.type + " '" + object.name +
           "': not a valid name (letters, digits, '_' and '-', starting with a letter, at most "
           "64 characters)");
    }
    const std::string what = where + object.type + " '" + object.name + "': ";
    const auto fail_object = [&](const std::string& problem) {
      throw std::invalid_argument(what + problem);
    };
    if (auto it = name_lines.find(object.name); it != name_lines.end()) {
      fail_object("duplicate name (first on line " + std::to_string(it->second) + ")");
    }

    bool has_pose = false;
    for (size_t i = 2; i < words.size(); ++i) {
      const std::string& word = words[i];
      const auto eq = word.find('=');
      if (eq == std::string::npos || eq == 0) fail_object("expected key=value, got '" + word + "'");
      const std::string key = word.substr(0, eq);
      const std::string value = word.substr(eq + 1);
      if (key == "pose") {
        if (has_pose) fail_object("pose is given twice");
        has_pose = true;
        try {
          object.pose = core::Pose::Parse(value);
        } catch (const std::invalid_argument& e) {
          fail_object(std::string("pose: ") + e.what());
        }
        continue;
      }
      const ParamSpec* param = nullptr;
      for (const ParamSpec& p : spec->params) {
        if (key == p.name) param = &p;
      }
      if (param == nullptr) {
        fail_object("unknown parameter '" + key + "' (" + object.type + " takes " +
                    Join(ParamNames(*spec), ", ") + ")");
      }
      if (object.params.count(key) > 0) fail_object(key + " is given twice");
      const std::string problem = CheckValue(*param, value);
      if (!problem.empty()) fail_object(problem);
      object.params[key] = value;
    }
    for (const ParamSpec& p : spec->params) {
      if (object.params.count(p.name) > 0) continue;
      if (p.fallback == nullptr) fail_object(std::string("missing ") + p.name);
      if (*p.fallback != '\0') object.params[p.name] = p.fallback;
    }
    // A lever turns between stops; a wheel turns freely unless stops are given.
    if (object.type == "valve" && object.params.at("kind") == "lever" &&
        object.params.count("stops") == 0) {
      object.params["stops"] = "0 90";
    }
    const std::string problem = CheckObject(object);
    if (!problem.empty()) fail_object(problem);
    name_lines[object.name] = line_number;
    scene.objects.push_back(std::move(object));
  }
  return scene;
}

const SceneObject* Scene::Find(const std::string& name) const {
  for (const SceneObject& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

}  // namespace jig::world
