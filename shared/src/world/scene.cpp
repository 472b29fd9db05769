#include <fmt/format.h>
#include <jig/core/fixture_kind.h>
#include <jig/core/frame_ref.h>
#include <jig/core/text.h>
#include <jig/core/words.h>
#include <jig/world/scene.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace jig::world {
namespace {

using core::ParamType;
using core::ParamValue;

// Checks of a parameter's typed value beyond its type.
enum class Check {
  kPositive,        // a number > 0
  kNonNegative,     // a number >= 0
  kPositiveVector,  // 3 numbers > 0
  kChoice,          // one of `choices`
  kAngleRange,      // 2 angles, lower < upper
  kLatchAngle,      // an angle in (0, 90deg]
  kPolygon,         // >= 3 points "x y z; ..."
};

// One parameter of an object type: core's typed schema (name, type, default)
// and the scene's own check of the value.
struct SceneParam {
  core::ParamSpec spec;
  bool required = false;
  Check check = Check::kPositive;
  std::vector<std::string> choices = {};
};

// The angle `degrees` as "90deg" reads it.
double Degrees(double degrees) { return degrees * (M_PI / 180.0); }

SceneParam Required(const char* name, ParamType type, Check check,
                    std::vector<std::string> choices = {}) {
  return SceneParam{core::ParamSpec{name, type, std::nullopt, ""}, true, check, std::move(choices)};
}

// An optional parameter; without `fallback` it is absent when not given.
SceneParam Optional(const char* name, ParamType type, Check check,
                    std::optional<ParamValue> fallback = std::nullopt,
                    std::vector<std::string> choices = {}) {
  return SceneParam{core::ParamSpec{name, type, std::move(fallback), ""}, false, check,
                    std::move(choices)};
}

SceneParam Length(const char* name, std::optional<double> fallback = std::nullopt) {
  return Optional(name, ParamType::kNumber, Check::kPositive,
                  fallback ? std::optional<ParamValue>(*fallback) : std::nullopt);
}

struct TypeSpec {
  const char* type;
  std::vector<SceneParam> params;
};

const std::vector<TypeSpec>& Types() {
  const auto size = Required("size", ParamType::kVector, Check::kPositiveVector);
  const auto non_negative = [](const char* name, double fallback) {
    return Optional(name, ParamType::kNumber, Check::kNonNegative, fallback);
  };
  static const std::vector<TypeSpec> types = {
      {"box", {size}},
      {"cylinder",
       {Required("radius", ParamType::kNumber, Check::kPositive),
        Required("length", ParamType::kNumber, Check::kPositive)}},
      {"sphere", {Required("radius", ParamType::kNumber, Check::kPositive)}},
      {"wall", {size, Optional("cut", ParamType::kPoints, Check::kPolygon)}},
      {"valve",
       {Required("kind", ParamType::kText, Check::kChoice, {"lever", "wheel"}), Length("radius"),
        Length("handle_length"), Length("handle_radius", 0.015), Length("stem_length", 0.1),
        Optional("body", ParamType::kVector, Check::kPositiveVector,
                 Eigen::Vector3d(0.15, 0.15, 0.1)),
        non_negative("friction_coulomb", 2), non_negative("friction_viscous", 0.5),
        Optional("stops", ParamType::kNumbers, Check::kAngleRange)}},
      {"door",
       {size, Required("hinge", ParamType::kText, Check::kChoice, {"left", "right"}),
        Length("handle_height", 0.95), Length("handle_length", 0.12),
        Length("handle_radius", 0.012), non_negative("spring", 0), non_negative("damping", 2),
        Optional("latch_turn", ParamType::kNumber, Check::kLatchAngle, Degrees(45)),
        Optional("opens", ParamType::kText, Check::kChoice, std::string("pull"),
                 {"pull", "push"})}},
      {"debris", {size, Length("mass", 2)}},
      {"drill",
       {size, Length("handle_radius", 0.02), Length("handle_length", 0.12), Length("mass", 1.5),
        non_negative("bit_length", 0.05)}},
      {"hose",
       {Length("radius", 0.02), Length("coupling_radius", 0.055), Length("coupling_length", 0.04),
        Length("nozzle_length", 0.16), Length("mass", 1.5), Length("pitch", 0.0034),
        Length("thread_length", 0.02), non_negative("friction_coulomb", 1),
        non_negative("friction_viscous", 0.3)}},
      {"wye",
       {Length("inlet_radius", 0.025), Length("inlet_length", 0.08),
        Optional("body", ParamType::kVector, Check::kPositiveVector,
                 Eigen::Vector3d(0.12, 0.2, 0.12)),
        Length("seat_tolerance", 0.01),
        Optional("seat_angle", ParamType::kNumber, Check::kLatchAngle, Degrees(8))}},
      {"drop_zone", {size}},
      {"doorway", {size}},
      {"marker", {size}},
  };
  return types;
}

std::string Quote(const std::string& text) { return "\"" + text + "\""; }

using core::Join;

// What is wrong with a text or typed value of `param`, "NAME must be ... (got "TEXT")".
std::string Problem(const SceneParam& param, const std::string& text) {
  const std::string& name = param.spec.name;
  const std::string got = " (got " + Quote(text) + ")";
  switch (param.check) {
    case Check::kPositive:
      return name + " must be a positive number" + got;
    case Check::kNonNegative:
      return name + " must be a number >= 0" + got;
    case Check::kPositiveVector:
      return name + " must have 3 positive numbers" + got;
    case Check::kChoice:
      return name + " must be " + Join(param.choices, " or ") + got;
    case Check::kAngleRange:
      return name + " must be 2 angles, lower < upper, e.g. \"0 90deg\"" + got;
    case Check::kLatchAngle:
      return name + " must be an angle in (0, 90deg]" + got;
    case Check::kPolygon:
      return name + " must be at least 3 points \"x y z; x y z; ...\"" + got;
  }
  return name + " is not valid" + got;
}

bool Passes(const SceneParam& param, const ParamValue& value) {
  switch (param.check) {
    case Check::kPositive:
      return std::get<double>(value) > 0;
    case Check::kNonNegative:
      return std::get<double>(value) >= 0;
    case Check::kPositiveVector:
      return std::get<Eigen::Vector3d>(value).minCoeff() > 0;
    case Check::kChoice:
      for (const std::string& c : param.choices) {
        if (std::get<std::string>(value) == c) return true;
      }
      return false;
    case Check::kAngleRange: {
      const auto& v = std::get<std::vector<double>>(value);
      return v.size() == 2 && v[0] < v[1];
    }
    case Check::kLatchAngle: {
      const double v = std::get<double>(value);
      return v > 0 && v <= Degrees(90);
    }
    case Check::kPolygon:
      return std::get<core::Points>(value).size() >= 3;
  }
  return false;
}

// The typed value of `text` for `param`; nullopt when it does not parse or fails
// the check.
std::optional<ParamValue> ReadValue(const SceneParam& param, const std::string& text) {
  ParamValue value;
  try {
    value = core::ParseParam(param.spec.name, param.spec.type, text);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  if (!Passes(param, value)) return std::nullopt;
  return value;
}

const TypeSpec* FindType(const std::string& type) {
  for (const TypeSpec& t : Types()) {
    if (type == t.type) return &t;
  }
  return nullptr;
}

std::vector<std::string> ParamNames(const TypeSpec& spec) {
  std::vector<std::string> names = {"pose"};
  for (const SceneParam& p : spec.params) names.push_back(p.spec.name);
  return names;
}

template <typename T>
const T& Get(const SceneObject& object, const std::string& key) {
  const auto it = object.params.find(key);
  if (it == object.params.end() || !std::holds_alternative<T>(it->second)) {
    throw std::invalid_argument(
        fmt::format("{} '{}': no {} parameter '{}'", object.type, object.name,
                    core::ParamTypeName(core::TypeOf(ParamValue(T{}))), key));
  }
  return std::get<T>(it->second);
}

// Rules between parameters of one type, after each passed its own check.
std::string CheckObject(const SceneObject& object) {
  const auto has = [&](const char* key) { return object.Has(key); };
  if (object.type == "valve") {
    const bool lever = object.Text("kind") == "lever";
    if (lever && !has("handle_length")) return "kind=lever needs handle_length";
    if (!lever && !has("radius")) return "kind=wheel needs radius";
    if (lever && has("radius")) return "radius is for kind=wheel (a lever has handle_length)";
    if (!lever && has("handle_length")) {
      return "handle_length is for kind=lever (a wheel has radius)";
    }
    if (!lever && object.Number("handle_radius") >= object.Number("radius")) {
      return "handle_radius must be smaller than radius";
    }
  } else if (object.type == "hose") {
    if (object.Number("coupling_radius") <= object.Number("radius")) {
      return "coupling_radius must be larger than radius (the hose)";
    }
  } else if (object.type == "wye") {
    if (object.Number("inlet_radius") >= object.Vector("body").y() / 2) {
      return "inlet_radius must be smaller than half the body's width";
    }
  } else if (object.type == "door") {
    const Eigen::Vector3d& size = object.Vector("size");
    const double h = object.Number("handle_height");
    if (h >= size.z()) {
      return fmt::format("handle_height ({}) must be below the panel height ({:g})",
                         core::FormatNumber(h), size.z());
    }
    if (object.Number("handle_length") >= size.y()) {
      return "handle_length must be shorter than the panel width";
    }
  }
  return "";
}

}  // namespace

double SceneObject::Number(const std::string& key) const { return Get<double>(*this, key); }

const std::vector<double>& SceneObject::Numbers(const std::string& key) const {
  return Get<std::vector<double>>(*this, key);
}

const Eigen::Vector3d& SceneObject::Vector(const std::string& key) const {
  return Get<Eigen::Vector3d>(*this, key);
}

const core::Points& SceneObject::PointList(const std::string& key) const {
  return Get<core::Points>(*this, key);
}

const std::string& SceneObject::Text(const std::string& key) const {
  return Get<std::string>(*this, key);
}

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
      // The conventions of jig's command line.
      words = core::SplitWords(line);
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
      if (!core::ParseNumberToken(words[1], false, &r) || !std::isfinite(r) || r <= 0) {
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
    object.line = line_number;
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
      const SceneParam* param = nullptr;
      for (const SceneParam& p : spec->params) {
        if (key == p.spec.name) param = &p;
      }
      if (param == nullptr) {
        fail_object("unknown parameter '" + key + "' (" + object.type + " takes " +
                    Join(ParamNames(*spec), ", ") + ")");
      }
      if (object.params.count(key) > 0) fail_object(key + " is given twice");
      std::optional<ParamValue> typed = ReadValue(*param, value);
      if (!typed) fail_object(Problem(*param, value));
      object.params[key] = std::move(*typed);
    }
    for (const SceneParam& p : spec->params) {
      if (object.Has(p.spec.name)) continue;
      if (p.required) fail_object("missing " + p.spec.name);
      if (p.spec.default_value) object.params[p.spec.name] = *p.spec.default_value;
    }
    // A lever turns between stops; a wheel turns freely unless stops are given.
    if (object.type == "valve" && object.Text("kind") == "lever" && !object.Has("stops")) {
      object.params["stops"] = std::vector<double>{0.0, Degrees(90)};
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
