#pragma once

#include <jig/teleprog/labels.h>
#include <jig/teleprog/remote_site.h>
#include <jig/teleprog/segmenter.h>
#include <jig/teleprog/station.h>

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace jig::teleprog {

/** The subsea bolting task (Sayers 3.4.5): the box, its holes as the model has
 * them, and the model error (one hole that truly is elsewhere). */
struct BoltsLayout {
  BoltsSiteOptions site;
  std::vector<BoltHole> holes;                    ///< as the model has them
  std::string off_hole;                           ///< the hole the model has wrong ("" for none)
  Eigen::Vector3d off = Eigen::Vector3d::Zero();  ///< m, world: truth = model + off
  std::string stuck_hole;                         ///< a bolt that will not turn ("" for none)

  /** The holes as they truly are. */
  std::vector<BoltHole> TrueHoles() const;
  /** One fixture label per hole (its frame on the box top, world axes), model poses. */
  LabelTable Labels() const;
  /** "Hole1_has_bolt" for each hole with a bolt, kSocketHasBolt when carrying; sorted. */
  static std::vector<std::string> Facts(const BoltsSite& site);
};

/** Hole1 and Hole2 hold bolts, Hole3 is empty; the model has Hole3 8 mm short in +x. */
BoltsLayout DefaultBoltsLayout();

/** One step of the operator's work in the station's model. */
struct HandStep {
  enum class Kind {
    kMoveTo,   ///< to `point` (world) at the hand's speed
    kDescend,  ///< straight down until the model's tool touches
    kWrench,   ///< press the wrench's button (the command fixture) for `seconds`
    kPause,    ///< look for `seconds`
  };
  Kind kind = Kind::kMoveTo;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::string hole;  ///< the hole the point is relative to (so edits move it)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< m from the hole
  double seconds = 0;
  int phase = 0;  ///< a failure in a phase makes the operator redo it from its start
};

/** The playbook of the task: remove the bolt of Hole1, insert it into Hole3, remove
 * the bolt of Hole2 (and keep it in the socket). Phases: 0 unscrew Hole1, 1 insert
 * into Hole3, 2 unscrew Hole2. */
std::vector<HandStep> BoltsPlaybook();

/** The operator's hand in the station's model: it works through the steps at
 * `speed` (with a short reaction time between steps), its tool a compliant point
 * on a BoltsSite of the model's geometry, so contacts happen where the model
 * has the surfaces. */
class ModelHand {
 public:
  ModelHand(const BoltsLayout& layout, std::vector<HandStep> steps, double speed = 0.1,
            double reaction_s = 0.3);
  /** Advances by `dt` s (a multiple of the site's step); returns the model's sample. */
  HandSample Tick(double t_s, double dt);
  /** Puts the model back to `state` and the steps back to the start of `phase`. */
  void Reset(const ModelState& state, int phase);
  /** Moves hole `name` of the model (an edit of the world model). */
  void MoveHole(const std::string& name, const Eigen::Vector3d& position);
  bool done() const { return step_ >= steps_.size(); }
  /** Whether the current step is finished and the next has not begun (move-and-wait
   * waits here). */
  bool between_steps() const { return between_; }
  void Continue() { between_ = false; }
  /** Whether the hand is between motions: done, in its reaction time after a step, or
   * waiting to go on. */
  bool resting() const { return done() || between_ || wait_s_ > 0; }
  /** Move-and-wait: after every step the hand waits for Continue(). */
  void set_gated(bool gated) { gated_ = gated; }
  int phase() const;
  const BoltsSite& site() const { return model_; }
  std::size_t step() const { return step_; }

 private:
  Eigen::Vector3d PointOf(const HandStep& step) const;
  std::vector<std::string> HoleNames() const;

  BoltsSite model_;
  std::vector<HandStep> steps_;
  double speed_;
  double reaction_s_;
  std::size_t step_ = 0;
  double step_t_ = 0;
  bool step_started_ = false;
  bool between_ = false;
  bool gated_ = false;
  double wait_s_ = 0;
  double contact_t_ = 0;
  Eigen::Vector3d from_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();
  bool tool_on_ = false;
};

/** A link direction as the bench sees it: a rate, a one-way delay and a loss
 * rate with reliable delivery (a lost message is resent after a round trip). */
class LinkModel {
 public:
  LinkModel(double rate_bps, double delay_s, double loss, std::uint64_t seed);
  /** When a message of `bytes` sent at `t_s` arrives (s). */
  double Send(double t_s, std::size_t bytes);
  /** Bytes sent (resends included). */
  std::size_t bytes() const { return bytes_; }
  double rate_bps() const { return rate_bps_; }

 private:
  double rate_bps_, delay_s_, loss_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double busy_until_ = 0;
  std::size_t bytes_ = 0;
};

struct BoltsRunOptions {
  bool move_and_wait = false;  ///< wait for the robot's state after every step
  int conservativeness = 0;
  double rate_bps = 10000;  ///< the acoustic profile
  double delay_s = 5;
  double loss = 0.01;
  std::uint64_t seed = 1;
  /** Bytes every message adds on the wire: RTPS (header 20, INFO_TS 12, DATA 24,
   * encapsulation 4, the octet sequence's length 4), then IP and UDP (28). */
  std::size_t rtps_bytes = 64;
  std::size_t overhead_bytes = 64 + 28;
  double sample_period_s = 2.0;      ///< actual positions streamed back this often
  double operator_reaction_s = 3.0;  ///< reading an error report before acting
  double max_s = 1200;
  BoltsLayout layout = DefaultBoltsLayout();
};

/** A failure the station heard of. */
struct BoltsError {
  std::uint32_t command = 0;
  std::string detection;  ///< Detection::Text()
  std::string state;
  std::string cause;
  double reported_s = 0;
  int commands_after_faulty = 0;  ///< commands the robot finished after the faulty one
};

struct BoltsRunResult {
  bool completed = false;
  double task_s = 0;  ///< simulated seconds from the first motion to the last bolt done
  int points = 0;
  int max_points = 3;
  int errors_injected = 0;
  int errors_detected = 0;
  int commands = 0;  ///< commands sent (verification commands included)
  int withdrawn = 0;
  double bytes_per_command = 0;  ///< mean bytes of a command with its RTPS headers
  int max_command_bytes = 0;
  double link_use = 0;  ///< the busier direction's bytes over its capacity for task_s
  std::vector<BoltsError> errors;
  std::vector<std::string> score;  ///< what was judged, for people
  std::vector<std::string> log;    ///< every command with its status, commanded and actual
};

/** Runs the bolting task in simulated time: the model hand makes commands at the
 * station, they cross the link model to the remote executor on the true site,
 * acknowledgements, reports and actual samples come back across it. On a failure
 * the operator (after `operator_reaction_s`) winds back, moves the wrong hole's
 * fixture to where the report shows it is (the model error), tells the remote
 * site, resumes and redoes the failed phase. Simulated time runs faster than
 * real time; every message takes the link's delay and serialisation time. */
BoltsRunResult RunBolts(const BoltsRunOptions& options);

}  // namespace jig::teleprog
