#pragma once

#include <jig/core/pose.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace jig::mission {

/** How one subtask is judged against the simulator's truth. */
struct ScoreRule {
  enum class Kind {
    kAngle,     ///< a joint of a task object turned to at least `min` (valve turned, door open)
    kInZone,    ///< a free body's true position inside a drop zone's footprint
    kCutEdge,   ///< edge `edge` of a wall's cut polygon cut (within `tolerance`, no damage beside
                ///< it)
    kThrough,   ///< the robot's base drove through a doorway's opening
    kPast,      ///< an object carried past a marker: its true position crossed the marker's plane
    kTouch,     ///< a hose end's coupling touched a wye's inlet (within `tolerance`) at some time
    kThreaded,  ///< a hose end's coupling seated on a wye and turned at least `min` onto it
  };
  std::string label;   ///< "lever valve turned 90 deg"
  std::string object;  ///< the scene's task object (as written: a list for kInZone, "robot")
  /** kInZone: the objects of `object` (a comma-separated list), and how many of them
   * must be in the zone (0: all). */
  std::vector<std::string> objects;
  int count = 0;
  /** kThrough: a doorway or a door of the scene; for a door, `min` is how far
   * (rad) its hinge must be open when the base crosses its plane (0: any). */
  std::string doorway;
  /** kPast: a marker of the scene; kTouch, kThreaded: a wye. */
  std::string target;
  Kind kind = Kind::kAngle;
  int joint = 0;
  double min = 0;           ///< rad (kAngle, kThreaded; kThrough through a door: open at least)
  bool at_max = false;      ///< kAngle: the largest angle seen during the run, not the final one
  std::string zone;         ///< kInZone: a drop_zone object of the scene
  int edge = 0;             ///< kCutEdge: from vertex `edge` to the next one
  double tolerance = 0.01;  ///< m (kCutEdge, kTouch)
  int points = 1;
};

/** A DRC task as the mission runs it: the scene, where the robot starts, the
 * model error between the scene (what the operators see) and the simulator's
 * truth, the scoring rules and the operators' playbook.
 *
 * File format (one directive per line, `#` comments, double quotes group words):
 *
 *     description "three valves on a wall"
 *     scene valves.scene                      # in config/scenes/, or a path
 *     base "0 -0.55 0 0 0 0"
 *     model_error lever_valve "0.006 0.004 0 0 0 2deg"
 *     score "lever valve turned" lever_valve angle joint=0 min=85deg [at=end|max] [points=1]
 *     score "board1 dropped" board1 in_zone zone=drop
 *     score "five pieces cleared" board1,board2,...,board10 in_zone zone=drop count=5
 *     score "drove through the doorway" robot through doorway=exit
 *     score "through the spring door" robot through doorway=door min=40deg
 *     score "edge 1 cut" drywall cut_edge edge=0 tolerance=0.01
 *     score "hose past the marker" hose past marker=line
 *     score "nozzle touched to the wye" hose touch wye=wye [tolerance=0.01]
 *     score "coupling threaded" hose threaded wye=wye min=355deg
 *     playbook playbook.jig                   # relative to the scenario file */
struct Scenario {
  std::string name;  ///< the scenario directory's name
  std::string description;
  std::string scene_path;  ///< resolved
  std::string playbook_path;
  core::Pose base;
  std::vector<std::pair<std::string, core::Pose>> model_errors;
  std::vector<ScoreRule> scores;

  int max_points() const;

  /** @param config_dir where `scene NAME` files are looked up (NAME in config_dir/scenes/).
   * @throws std::invalid_argument "FILE:LINE: ..." naming the bad directive or value,
   *         std::runtime_error if the file cannot be read. */
  static Scenario FromFile(const std::string& path, const std::string& config_dir);
  /** The scenario file's text as FromFile reads it: `path` names it in error messages and
   * is where relative paths are resolved (the scenario's directory is its name).
   * @throws std::invalid_argument as FromFile. */
  static Scenario FromString(const std::string& text, const std::string& path,
                             const std::string& config_dir);
};

/** The operators' playbook: a jig script whose lines are tagged with the role
 * that runs them (`fix:`, `sup:`, `tel:`, `fix2:`). */
struct Playbook {
  struct Line {
    std::string role;
    std::string command;
    int line_number = 0;
  };
  std::vector<Line> lines;

  /** @throws std::invalid_argument "FILE:LINE: ..." for an untagged line or an unknown role. */
  static Playbook FromFile(const std::string& path);
  /** A playbook's text; `source` names it in error messages.
   * @throws std::invalid_argument as FromFile. */
  static Playbook FromString(const std::string& text, const std::string& source);
  /** The script of the operator that plays `roles`, in playbook order. */
  std::string ScriptFor(const std::vector<std::string>& roles) const;
};

/** The roles and their operators for a team of `operators` (2 to 4):
 * ana places fixtures (fix, and fix2 unless there are 4), ben plans and
 * supervises (sup, and tel when there are 2), cat teleoperates (tel), dan
 * places the second set of fixtures (fix2) when there are 4.
 * @throws std::invalid_argument "--operators must be 2, 3 or 4 (got N)". */
std::map<std::string, std::vector<std::string>> AssignRoles(int operators);

}  // namespace jig::mission
