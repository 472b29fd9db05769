#include <jig/core/text.h>
#include <jig/core/words.h>
#include <jig/mission/scenario.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace jig::mission {

namespace {

std::string DirOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string Resolve(const std::string& base_dir, const std::string& path) {
  return !path.empty() && path[0] == '/' ? path : base_dir + "/" + path;
}

bool Readable(const std::string& path) { return std::ifstream(path).good(); }

// "85deg" or "1.48" (rad); "0.01" for lengths.
double Number(const std::string& where, const std::string& key, const std::string& text,
              bool angle) {
  double v = 0;
  if (!core::ParseNumberToken(text, angle, &v) || !std::isfinite(v)) {
    throw std::invalid_argument(where + ": " + key + " must be a number" +
                                (angle ? " (rad, or degrees as 90deg)" : "") + " (got '" + text +
                                "')");
  }
  return v;
}

int Integer(const std::string& where, const std::string& key, const std::string& text, int lo) {
  long long v = -1;
  try {
    v = core::ParseInteger(text, key);
  } catch (const std::invalid_argument&) {
    v = lo - 1;
  }
  if (v < lo || v > 1000000) {
    throw std::invalid_argument(where + ": " + key + " must be a whole number >= " +
                                std::to_string(lo) + " (got '" + text + "')");
  }
  return static_cast<int>(v);
}

ScoreRule ParseScore(const std::string& where, const std::vector<std::string>& w) {
  const std::string usage =
      "score \"LABEL\" OBJECT angle|in_zone|cut_edge|through|past|touch|threaded key=value ... "
      "(see docs/scenarios.md)";
  if (w.size() < 4) throw std::invalid_argument(where + ": " + usage);
  ScoreRule r;
  r.label = w[1];
  r.object = w[2];
  const std::string& kind = w[3];
  std::set<std::string> allowed = {"points"};
  if (kind == "angle") {
    r.kind = ScoreRule::Kind::kAngle;
    allowed.insert({"joint", "min", "at"});
  } else if (kind == "in_zone") {
    r.kind = ScoreRule::Kind::kInZone;
    allowed.insert({"zone", "count"});
    r.objects = core::Split(r.object, ',');
    for (const std::string& o : r.objects) {
      if (o.empty())
        throw std::invalid_argument(where + ": empty object name in '" + r.object + "'");
    }
  } else if (kind == "cut_edge") {
    r.kind = ScoreRule::Kind::kCutEdge;
    allowed.insert({"edge", "tolerance"});
  } else if (kind == "through") {
    r.kind = ScoreRule::Kind::kThrough;
    allowed.insert({"doorway", "min"});
    if (r.object != "robot") {
      throw std::invalid_argument(where + ": a through score is the robot's (got '" + r.object +
                                  "')");
    }
  } else if (kind == "past") {
    r.kind = ScoreRule::Kind::kPast;
    allowed.insert("marker");
  } else if (kind == "touch") {
    r.kind = ScoreRule::Kind::kTouch;
    allowed.insert({"wye", "tolerance"});
  } else if (kind == "threaded") {
    r.kind = ScoreRule::Kind::kThreaded;
    allowed.insert({"wye", "min"});
  } else {
    throw std::invalid_argument(where + ": unknown score kind '" + kind +
                                "' (angle, in_zone, cut_edge, through, past, touch or threaded)");
  }
  bool has_min = false;
  for (std::size_t i = 4; i < w.size(); ++i) {
    const auto eq = w[i].find('=');
    const std::string key = w[i].substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : w[i].substr(eq + 1);
    if (eq == std::string::npos || !allowed.count(key)) {
      throw std::invalid_argument(where + ": '" + w[i] + "' is not an option of a " + kind +
                                  " score");
    }
    if (key == "points") r.points = Integer(where, key, value, 1);
    if (key == "joint") r.joint = Integer(where, key, value, 0);
    if (key == "edge") r.edge = Integer(where, key, value, 0);
    if (key == "count") r.count = Integer(where, key, value, 1);
    if (key == "doorway") r.doorway = value;
    if (key == "marker" || key == "wye") r.target = value;
    if (key == "min") {
      r.min = Number(where, key, value, true);
      has_min = true;
    }
    if (key == "tolerance") {
      r.tolerance = Number(where, key, value, false);
      if (r.tolerance <= 0)
        throw std::invalid_argument(where + ": tolerance must be > 0 (got '" + value + "')");
    }
    if (key == "zone") r.zone = value;
    if (key == "at") {
      if (value != "end" && value != "max") {
        throw std::invalid_argument(where + ": at must be end or max (got '" + value + "')");
      }
      r.at_max = value == "max";
    }
  }
  if (r.kind == ScoreRule::Kind::kAngle && !has_min)
    throw std::invalid_argument(where + ": an angle score needs min=");
  if (r.kind == ScoreRule::Kind::kInZone && r.zone.empty()) {
    throw std::invalid_argument(where + ": an in_zone score needs zone=");
  }
  if (r.kind == ScoreRule::Kind::kInZone && r.count > static_cast<int>(r.objects.size())) {
    throw std::invalid_argument(where + ": count=" + std::to_string(r.count) + " but " +
                                std::to_string(r.objects.size()) + " objects are listed");
  }
  if (r.kind == ScoreRule::Kind::kThrough && r.doorway.empty()) {
    throw std::invalid_argument(where + ": a through score needs doorway=");
  }
  if (r.kind == ScoreRule::Kind::kPast && r.target.empty()) {
    throw std::invalid_argument(where + ": a past score needs marker=");
  }
  if ((r.kind == ScoreRule::Kind::kTouch || r.kind == ScoreRule::Kind::kThreaded) &&
      r.target.empty()) {
    throw std::invalid_argument(where + ": a " + kind + " score needs wye=");
  }
  if (r.kind == ScoreRule::Kind::kThreaded && !has_min) {
    throw std::invalid_argument(where + ": a threaded score needs min=");
  }
  return r;
}

}  // namespace

int Scenario::max_points() const {
  int n = 0;
  for (const ScoreRule& r : scores) n += r.points;
  return n;
}

Scenario Scenario::FromFile(const std::string& path, const std::string& config_dir) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read the scenario file '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return FromString(text.str(), path, config_dir);
}

Scenario Scenario::FromString(const std::string& text, const std::string& path,
                              const std::string& config_dir) {
  std::istringstream in(text);
  Scenario s;
  const std::string dir = DirOf(path);
  s.name = dir.substr(dir.find_last_of('/') == std::string::npos ? 0 : dir.find_last_of('/') + 1);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = path + ":" + std::to_string(number);
    std::vector<std::string> w;
    try {
      w = core::SplitWords(line);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    if (w.empty()) continue;
    const std::string& key = w[0];
    auto expect = [&](std::size_t n, const char* usage) {
      if (w.size() != n) throw std::invalid_argument(where + ": usage: " + usage);
    };
    try {
      if (key == "description") {
        expect(2, "description \"TEXT\"");
        s.description = w[1];
      } else if (key == "scene") {
        expect(2, "scene FILE");
        const std::string in_config = config_dir + "/scenes/" + w[1];
        s.scene_path = Readable(in_config) ? in_config : Resolve(dir, w[1]);
        if (!Readable(s.scene_path))
          throw std::invalid_argument(where + ": no scene file '" + w[1] + "'");
      } else if (key == "base") {
        expect(2, "base \"x y z roll pitch yaw\"");
        s.base = core::Pose::Parse(w[1]);
      } else if (key == "model_error") {
        expect(3, "model_error OBJECT \"x y z roll pitch yaw\"");
        s.model_errors.emplace_back(w[1], core::Pose::Parse(w[2]));
      } else if (key == "score") {
        s.scores.push_back(ParseScore(where, w));
      } else if (key == "playbook") {
        expect(2, "playbook FILE");
        s.playbook_path = Resolve(dir, w[1]);
        if (!Readable(s.playbook_path))
          throw std::invalid_argument(where + ": no playbook file '" + w[1] + "'");
      } else {
        throw std::invalid_argument(where + ": unknown directive '" + key +
                                    "' (description, scene, base, model_error, score, playbook)");
      }
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.rfind(path, 0) == 0) throw;
      throw std::invalid_argument(where + ": " + what);
    }
  }
  if (s.scene_path.empty()) throw std::invalid_argument(path + ": no `scene` directive");
  if (s.playbook_path.empty()) throw std::invalid_argument(path + ": no `playbook` directive");
  if (s.scores.empty())
    throw std::invalid_argument(path + ": no `score` directive: nothing to judge");
  return s;
}

Playbook Playbook::FromFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read the playbook '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return FromString(text.str(), path);
}

Playbook Playbook::FromString(const std::string& text, const std::string& path) {
  static const std::set<std::string> kRoles = {"fix", "fix2", "sup", "tel"};
  std::istringstream in(text);
  Playbook p;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto colon = line.find(':', first);
    const std::string role = colon == std::string::npos ? "" : line.substr(first, colon - first);
    if (!kRoles.count(role)) {
      throw std::invalid_argument(
          path + ":" + std::to_string(number) +
          ": a playbook line starts with its role (fix:, fix2:, sup: or tel:), got '" +
          line.substr(first) + "'");
    }
    const auto start = line.find_first_not_of(" \t", colon + 1);
    if (start == std::string::npos) continue;
    p.lines.push_back({role, line.substr(start), number});
  }
  if (p.lines.empty()) throw std::invalid_argument(path + ": the playbook has no commands");
  return p;
}

std::string Playbook::ScriptFor(const std::vector<std::string>& roles) const {
  std::ostringstream out;
  for (const Line& l : lines) {
    for (const std::string& r : roles) {
      if (l.role == r) {
        out << l.command << '\n';
        break;
      }
    }
  }
  return out.str();
}

std::map<std::string, std::vector<std::string>> AssignRoles(int operators) {
  switch (operators) {
    case 2:
      return {{"ana", {"fix", "fix2"}}, {"ben", {"sup", "tel"}}};
    case 3:
      return {{"ana", {"fix", "fix2"}}, {"ben", {"sup"}}, {"cat", {"tel"}}};
    case 4:
      return {{"ana", {"fix"}}, {"ben", {"sup"}}, {"cat", {"tel"}}, {"dan", {"fix2"}}};
    default:
      throw std::invalid_argument("--operators must be 2, 3 or 4 (got " +
                                  std::to_string(operators) + ")");
  }
}

}  // namespace jig::mission
