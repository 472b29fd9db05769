#pragma once

#include <jig/core/pose.h>
#include <jig/mission/scenario.h>
#include <jig/world/scene.h>

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace jig::mission {

/** The truth about one task object, as the simulator reports it. */
struct ObjectTruth {
  std::string name;
  std::string kind;
  core::Pose pose;                     ///< world (free bodies: the body)
  std::vector<double> angles;          ///< rad, per joint
  std::vector<Eigen::Vector3d> trace;  ///< world points cut into a wall
};

struct SubtaskScore {
  std::string label;
  int points = 0;
  int max_points = 0;
  std::string detail;  ///< what was measured, "turned 89.4 deg (needs 85.0)"
};

struct ScoreSheet {
  std::vector<SubtaskScore> subtasks;
  int points = 0;
  int max_points = 0;
};

/** Scores a run the way DARPA's judges did: against what really happened to the
 * objects (the simulator's truth), not against what the operators' fixtures say. */
class Judge {
 public:
  /** @throws std::invalid_argument if a rule names an object, zone, marker or wye
   *         the scene lacks (or a hose rule an object that is not a hose), or a cut
   *         edge the wall's `cut=` polygon does not have. */
  Judge(const Scenario& scenario, const world::Scene& scene);

  /** Feeds one observation of the truth (for `at=max` rules, `past` and `touch`
   * rules, and the robot's base for `through` rules: the object named "robot",
   * with a door's hinge angle from the same observation). */
  void Observe(const std::vector<ObjectTruth>& objects);
  /** Scores the final truth. An object missing from `final` scores 0 with a reason. */
  ScoreSheet Score(const std::vector<ObjectTruth>& final) const;

 private:
  struct Zone {
    core::Pose pose;
    Eigen::Vector3d size;
    std::string door;  ///< the door whose opening this is ("" for a doorway)
  };
  SubtaskScore ScoreOne(const ScoreRule& rule, const ObjectTruth* truth) const;
  SubtaskScore Count(const ScoreRule& rule, const std::vector<ObjectTruth>& final) const;
  SubtaskScore Through(const ScoreRule& rule) const;
  bool InZone(const ScoreRule& rule, const ObjectTruth& truth) const;

  std::vector<ScoreRule> rules_;
  std::map<std::string, Zone> zones_;
  /** Cut polygons in the wall's frame, and the wall's TRUE pose. */
  std::map<std::string, std::vector<Eigen::Vector3d>> polygons_;
  std::map<std::string, core::Pose> wall_poses_;
  std::map<std::string, std::vector<double>> max_angles_;
  /** Doorways by name, and the rules' labels whose doorway the robot has driven through. */
  std::map<std::string, Zone> doorways_;
  std::map<std::string, bool> driven_through_;
  /** Through a door: the largest hinge angle seen at a crossing, per rule label. */
  std::map<std::string, double> open_at_crossing_;
  std::optional<Eigen::Vector3d> last_robot_;
  /** Markers by name; wyes' TRUE poses (the inlet's face, z into the wye); a hose
   * end's coupling half length (its face is at z = +this of its pose). */
  std::map<std::string, Zone> markers_;
  std::map<std::string, core::Pose> wyes_;
  std::map<std::string, double> coupling_half_lengths_;
  /** Past a marker, per rule label; each object's last position seen. */
  std::map<std::string, bool> carried_past_;
  std::map<std::string, Eigen::Vector3d> last_positions_;
  /** Touch: the closest the coupling's face came to the wye's inlet, per rule label (m). */
  std::map<std::string, double> closest_;
  /** How far the centre of the coupling's face is from being on the inlet: from
   * its axis, and in front of its face or more than a coupling's length past it. */
  double FaceDistance(const ScoreRule& rule, const ObjectTruth& hose) const;
};

}  // namespace jig::mission
