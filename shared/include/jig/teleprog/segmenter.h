#pragma once

#include <jig/teleprog/command.h>
#include <jig/teleprog/labels.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace jig::teleprog {

/** One sample of the guided hand in the station's model of the remote site. */
struct HandSample {
  double t_s = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the commanded tool (world, m)
  bool contact = false;                                ///< the model's tool touches a surface
  bool gripper_closed = false;
  double gripper_width = 0.08;     ///< m, the model's opening
  bool tool_on = false;            ///< the impact wrench runs (a command fixture fired it)
  std::vector<std::string> facts;  ///< the world-model facts that hold, sorted
};

struct SegmenterOptions {
  double segment_s = 0.5;              ///< a free or sliding motion is cut every this long
  double min_motion_m = 0.002;         ///< a segment that moved less than this is no command
  double label_radius_m = 0.12;        ///< motions near a label are given relative to it
  double contact_tolerance_m = 0.006;  ///< +- around the model's contact distance
  double free_force_n = 20;            ///< |force| bound per axis in free motion
  double contact_force_n = 80;         ///< bound per axis in contact (guarded, slide, tool)
  double width_tolerance_m = 0.005;    ///< +- around the model's gripper width
  double duration_margin = 1.0;        ///< expected duration = the hand's time times this
};

/** A command made from the hand, with the facts it changed in the model. */
struct Segment {
  Command command;
  HandSample start;
  HandSample end;
  std::vector<std::pair<std::string, bool>> changes;  ///< fact, holds afterwards
};

/** Turns the recorded motion of the guided hand into symbolic commands, on line:
 * free motions cut every ~500 ms into move_to commands, the last stretch before
 * a contact into a guarded move (the contact distance of the model, within a
 * tolerance) whose contact becomes a label, motion in contact into slides,
 * gripper and tool changes into their commands. A free move is held back one
 * segment (or until the hand rests): if the motion runs on straight into a
 * contact, the guarded move starts where that move started. Each position is given relative
 * to the nearest label within `label_radius_m` (the latest contact first, then
 * fixture features), else the world. */
class Segmenter {
 public:
  /** @pre labels outlives the segmenter; ids come from `next_id` (called once per command). */
  Segmenter(LabelTable* labels, std::function<std::uint32_t()> next_id,
            SegmenterOptions options = {});

  /** Starts over at `first` (no command for it). */
  void Start(const HandSample& first);
  /** Feeds the next sample (t non-decreasing); returns the commands it completed. */
  std::vector<Segment> Add(const HandSample& sample);
  /** Completes the motion in progress, if it moved. */
  std::vector<Segment> Flush();
  /** The label the next motion would be relative to. */
  LabelRef LabelNear(const Eigen::Vector3d& position) const;
  const SegmenterOptions& options() const { return options_; }
  bool started() const { return started_; }

 private:
  Segment Make(CommandType type, const HandSample& start, const HandSample& end);
  void EmitMotion(std::vector<Segment>* out, const HandSample& end, bool ends_in_contact);
  void Release(std::vector<Segment>* out);
  std::uint32_t ContactLabel() const;
  void Issue(Segment segment, std::vector<Segment>* out);

  LabelTable* labels_;
  std::function<std::uint32_t()> next_id_;
  SegmenterOptions options_;
  bool started_ = false;
  HandSample start_;  // where the motion in progress began
  HandSample last_;
  std::uint32_t last_contact_ = 0;  // command id of the latest contact label, 0: none
  Segment pending_;                 // the last free move, held back one segment
  bool has_pending_ = false;
};

}  // namespace jig::teleprog
