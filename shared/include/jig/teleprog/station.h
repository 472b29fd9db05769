#pragma once

#include <jig/teleprog/command.h>
#include <jig/teleprog/labels.h>
#include <jig/teleprog/report.h>
#include <jig/teleprog/segmenter.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace jig::teleprog {

/** The fact the station's model keeps for "a bolt is in the socket"; a tool_on
 * that sets it unscrewed a bolt, one that clears it screwed one in. */
constexpr const char* kSocketHasBolt = "socket_has_bolt";

/** The station's model of the remote site at one moment. */
struct ModelState {
  Eigen::Vector3d tool = Eigen::Vector3d::Zero();  ///< m, world
  bool gripper_closed = false;
  bool tool_on = false;
  std::vector<std::string> facts;  ///< sorted
  bool Holds(const std::string& fact) const;
};

/** One command in the station's history. Times are the station's clock (s), NaN
 * until they happen. */
struct HistoryEntry {
  enum class Status { kGenerated, kSent, kReceived, kExecuted, kFailed, kWithdrawn };
  Command command;
  Status status = Status::kGenerated;
  double generated_s = 0;
  double sent_s, received_s, done_s;
  /** m, world: where the station's model put the tool at the end. */
  Eigen::Vector3d commanded = Eigen::Vector3d::Zero();
  /** m, world: where the robot's tool was at the end, as reported. */
  std::optional<Eigen::Vector3d> actual;
  ModelState before, after;
  std::vector<std::pair<std::string, bool>> changes;  ///< facts it changed, holds afterwards
  bool overridden = false;
  bool search = false;         ///< a tap of Station::Search (its failure is a find)
  std::optional<Ack> failure;  ///< the remote site's report
  HistoryEntry();
};

const char* StatusName(HistoryEntry::Status status);

struct StationOptions {
  SegmenterOptions segmenter;
  /** 0: the hand's commands only; 1: a tap after every unscrew (the bolt is in the
   * socket); 2: also a tap after every bolt screwed in (the bolt stayed). The tap
   * follows the first free move after the wrench (the lift off the hole). */
  int conservativeness = 0;
  /** Where a tap starts, in the frame of the hole's fixture (m): beside the hole,
   * above the box top. */
  Eigen::Vector3d tap_offset{0.05, 0, 0.06};
  double bolt_length_m = 0.03;  ///< what a bolt in the socket adds to a tap's reach
  double tap_tolerance_m = 0.008;
  double tap_s = 1.0;
};

/** A search for a hole with the carried bolt (Station::Search): taps on a square grid
 * around where the model has the hole, nearest first. */
struct SearchOptions {
  double radius_m = 0.01;  ///< how far from the model's position
  /** Grid pitch: at most the site's capture of a bolt by a hole (3 mm) times sqrt(2), so
   * that no hole within the radius falls between the taps. */
  double step_m = 0.004;
  /** Each tap starts this far above the feature: the carried bolt's tip 1 cm above the
   * box top, clear of it while the tool moves to the next point. */
  double height_m = 0.05;
  double tolerance_m = 0.006;  ///< on the box top's depth
  /** s of a tap's way down (and of the move to its start): a centimetre at the site's
   * guarded speed. */
  double tap_s = 0.3;
};

/** The master station's side of teleprogramming: the guided hand becomes
 * commands (Segmenter) that the station keeps in a history while its model runs
 * ahead of the robot; the remote site's acknowledgements and reports fill in
 * what really happened. On a reported failure the station winds back time to
 * the failing command: the model is put back to just before it and every
 * command generated since is withdrawn. The operator steps through the history,
 * overrides what the system thinks succeeded or failed (which sets the facts
 * that activate fixtures), and resumes. */
class Station {
 public:
  explicit Station(LabelTable labels, StationOptions options = {});

  /** Starts teleprogramming with the hand at `first` (the model's state). */
  void Start(const HandSample& first);
  bool started() const { return segmenter_.started(); }
  /** Feeds the hand; returns the new commands to send (verification commands of
   * the conservativeness level included), in order. While recovering, the hand
   * moves the model but makes no commands.
   * @throws std::invalid_argument if a command made does not validate. */
  std::vector<Command> Record(const HandSample& sample);
  /** Completes the motion in progress. */
  std::vector<Command> Flush(double t_s);

  /** A command made by other means than the hand (a script, the client's
   * `teleprogram send`): it is given the next id and sequence number.
   * @throws std::invalid_argument as Validate, "command 7: no label 'contact:3'
   *         (known: world, fixture:Hole1)" for a label that does not exist, or
   *         while recovering. Nothing changes when it throws. */
  Command Add(Command command, double t_s);

  void MarkSent(std::uint32_t id, double t_s);
  /** A reply from the remote site. A failure winds back to the failing command
   * and returns true (the station is then recovering); anything else false.
   * Acks of unknown ids are ignored (a late duplicate of a withdrawn session). */
  bool OnAck(const Ack& ack, double t_s);

  /** Winds back to command `id`: the model is put back to just before it, the
   * commands after it that have not run are withdrawn (the contacts they
   * labelled forgotten) and the cursor is put on it. Returns how many were
   * withdrawn.
   * @throws std::invalid_argument "no command 42 in the history (commands 1 to
   *         17)" or "cannot wind back to command 5: command 7 after it already
   *         ran on the robot". */
  std::size_t Rewind(std::uint32_t id);
  /** The failed command, or the last one. @throws "no command in the history". */
  std::uint32_t RewindTarget() const;
  /** Moves the cursor by `delta` entries (clamped) and returns that entry.
   * @throws std::invalid_argument "no command in the history". */
  const HistoryEntry& Step(int delta);
  /** Overrides what the system recorded of command `id`: success applies the facts
   * it changes to the model, failure puts back what they were before it.
   * @throws std::invalid_argument "no command 42 in the history (commands 1 to
   *         17)" or "command 12 was withdrawn: it never ran". */
  void Override(std::uint32_t id, bool success);
  /** While recovering: a search for fixture feature `name` (a hole) with the bolt the
   * socket carries: a tap at each point of a grid around the feature, nearest first,
   * each expecting the box top (the bolt's length below the socket). The first tap over
   * the hole goes deeper, fails ("no contact within ...") and pauses the site, which
   * reports where the tool is: the hole. The taps after it are then withdrawn as after
   * any failure. Returns the taps to send; the station stays recovering, and the remote
   * site must accept them (a resume from the first one's sequence number).
   * @throws std::invalid_argument "search: nothing to recover from (no failure was
   *         reported)", "search: no fixture 'X' (known: ...)", or for a radius or step
   *         that is not positive. Nothing changes when it throws. */
  std::vector<Command> Search(const std::string& name, const SearchOptions& options, double t_s);

  /** Leaves recovery; the hand continues from the model's state. Returns the
   * sequence number from which the remote site accepts commands again. */
  std::uint16_t Resume(double t_s);
  /** @throws std::invalid_argument "conservativeness must be 0, 1 or 2 (got 3)". */
  void SetConservativeness(int level);
  int conservativeness() const { return options_.conservativeness; }

  /** Moves fixture feature `name` in the model (an edit of the world model). */
  void MoveFixture(const std::string& name, const Eigen::Isometry3d& frame);

  /** @throws std::invalid_argument "no command 42 in the history (commands 1 to 17)". */
  const HistoryEntry& Find(std::uint32_t id) const;
  const std::vector<HistoryEntry>& history() const { return history_; }
  const ModelState& model() const { return model_; }
  const LabelTable& labels() const { return labels_; }
  bool recovering() const { return recovering_; }
  std::optional<std::uint32_t> failed() const { return failed_; }
  std::size_t cursor() const { return cursor_; }
  /** The commands the robot has not finished (sent or received). */
  std::size_t in_flight() const;
  const StationOptions& options() const { return options_; }

 private:
  HistoryEntry* Lookup(std::uint32_t id);
  void Append(const Segment& segment, std::vector<Command>* out);
  void InsertVerification(const Segment& segment, std::vector<Command>* out);
  static ModelState StateOf(const HandSample& sample);

  LabelTable labels_;
  StationOptions options_;
  std::uint32_t next_id_ = 1;
  std::uint16_t next_seq_ = 1;
  Segmenter segmenter_;
  std::vector<HistoryEntry> history_;
  ModelState model_;
  HandSample last_sample_;
  bool recovering_ = false;
  std::optional<std::uint32_t> failed_;
  std::size_t cursor_ = 0;
  LabelRef last_fixture_;
  int tap_due_ = 0;  // 1: a tap for a bolt in the socket is due, 2: for an empty socket
};

}  // namespace jig::teleprog
