#pragma once

#include <jig/teleprog/command.h>
#include <jig/teleprog/expectation.h>
#include <jig/teleprog/labels.h>
#include <jig/teleprog/report.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <set>
#include <string>
#include <vector>

namespace jig::teleprog {

/** A bolt hole of the box, as it truly is. */
struct BoltHole {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, world: the hole's centre on the top
  bool has_bolt = false;
  bool stuck = false;   ///< the bolt will not turn the first time (an injected fault)
  double bolt_out = 0;  ///< m the bolt has been backed out
};

/** The subsea bolting site's truth and the tool's contact with it (Sayers 3.4.5):
 * a box whose top face has bolt holes, some holding bolts, and the impact wrench
 * on the end-effector, its socket able to carry one bolt.
 *
 * The tool point is the socket's bottom. A screwed-in bolt's head sits on the box
 * top; the socket swallows a head within `socket_capture` (its bottom then rests
 * at the head's base, raised by how far the bolt is backed out) and rests on the
 * head's top when it is off by more. A carried bolt's tip enters an empty hole
 * within `hole_capture` and rests `thread` out of it until the wrench drives it
 * in; anywhere else on the box top it stands on its tip. Contact is a stiff
 * spring (and centring springs once captured); the tool follows its reference
 * under impedance control. */
struct BoltsSiteOptions {
  Eigen::Vector3d box_center{0.9, 0, 0.3};  ///< m, world: centre of the top face
  Eigen::Vector2d box_half{0.2, 0.3};       ///< m, half size of the top face (x, y)
  double bolt_length = 0.04;        ///< m of shank below the head (and the socket when carried)
  double thread = 0.02;             ///< m of thread: a loose bolt rests this far out of its hole
  double head_height = 0.01;        ///< m of bolt head above the top (bolt screwed in)
  double head_radius = 0.012;       ///< m
  double socket_capture = 0.005;    ///< m: the socket centres on a head within this
  double hole_capture = 0.003;      ///< m: a carried bolt's chamfer finds a hole within this
  double env_stiffness = 20000;     ///< N/m of the box and bolts
  double lateral_stiffness = 3000;  ///< N/m centring a captured socket or bolt
  double contact_threshold_n = 3;   ///< |force| above this is contact
  double unscrew_s = 1.5;           ///< the wrench backs a bolt out (or in) in this long
  double head_width = 0.035;        ///< m: the gripper's opening on a carried bolt's head
  double open_width = 0.08;         ///< m
  double finger_speed = 0.1;        ///< m/s the opening changes
};

/** The tool's compliant control (Cartesian impedance of the end-effector, the
 * robot's natural compliance of section 5: small model errors are absorbed). */
struct ComplianceOptions {
  double mass = 2.0;         ///< kg, effective at the tool
  double stiffness = 1500;   ///< N/m towards the reference
  double damping = 110;      ///< N s/m
  double speed = 0.06;       ///< m/s of a guarded approach
  double preload_m = 0.006;  ///< m the reference is kept past a contact (about 9 N)
  double dt = 1e-3;          ///< s
  double settle_s = 0.5;     ///< s past its duration a motion may take to arrive
  double arrive_m = 0.002;   ///< m from its goal a motion counts as arrived
};

/** The simulated site: truth, tool dynamics and contact. */
class BoltsSite {
 public:
  explicit BoltsSite(std::vector<BoltHole> holes, BoltsSiteOptions options = {},
                     ComplianceOptions compliance = {});
  /** One step of `compliance.dt` towards reference `p_ref` moving at `v_ref`. */
  void Step(const Eigen::Vector3d& p_ref, const Eigen::Vector3d& v_ref);
  /** The wrench starts: it drives a carried bolt in, else backs out the one under the socket. */
  void StartWrench();
  /** The wrench runs for one step: backs out or drives in the bolt under the socket. */
  void RunWrench(double dt);
  void SetGripper(bool closed) { gripper_closed_ = closed; }

  const Eigen::Vector3d& tool() const { return p_; }
  const Eigen::Vector3d& velocity() const { return v_; }
  /** N on the tool, world. */
  const Eigen::Vector3d& force() const { return force_; }
  bool contact() const { return force_.norm() > options_.contact_threshold_n; }
  double gripper_width() const { return width_; }
  bool gripper_settled() const { return settled_; }
  bool carrying() const { return carrying_; }
  const std::vector<BoltHole>& holes() const { return holes_; }
  /** @throws std::invalid_argument "no hole named 'X'". */
  BoltHole& hole(const std::string& name);
  void Place(const Eigen::Vector3d& tool, bool carrying);
  double time_s() const { return t_; }
  const BoltsSiteOptions& options() const { return options_; }
  const ComplianceOptions& compliance() const { return compliance_; }
  /** The hole whose bolt the socket holds, -1 when none is engaged. */
  int engaged() const { return engaged_; }

 private:
  Eigen::Vector3d ContactForce(int* engaged) const;

  std::vector<BoltHole> holes_;
  BoltsSiteOptions options_;
  ComplianceOptions compliance_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
  bool carrying_ = false;
  bool gripper_closed_ = false;
  bool settled_ = true;
  double width_ = 0.08;
  bool screwing_in_ = false;
  bool slipping_ = false;
  int engaged_ = -1;
  double t_ = 0;
};

/** The remote site's executor of symbolic commands: a queue in sequence order,
 * idempotent by id (a duplicate delivery is acknowledged again, never run
 * twice); each command runs under compliant, guarded control with its
 * expectations checked every cycle; on a mismatch it stops at once (holds where
 * it is), reports the command, how it was detected, the behavioural state, the
 * cause-table guess and the positions before and after, and runs nothing until
 * resumed. Commands sent before the station heard of the failure are withdrawn. */
class RemoteExecutor {
 public:
  /** @pre site outlives the executor. */
  explicit RemoteExecutor(BoltsSite* site);

  /** The fixture features as the remote site knows them (the shared world model). */
  void SetFeature(const std::string& name, const Eigen::Isometry3d& frame);
  /** Queues a command; returns the acknowledgement to send (kReceived, or
   * kWithdrawn for one older than the last resume). A duplicate of a queued or
   * finished command is acknowledged with its last status (a finished one with its
   * report as it was) and not queued. */
  Ack Submit(const Command& command);
  /** Accepts commands again from sequence number `seq` on; older queued ones are
   * withdrawn (their acks are in TakeAcks). */
  void Resume(std::uint16_t seq);
  /** One control cycle (ComplianceOptions::dt). */
  void Step();
  /** The acknowledgements produced since the last call (executed, failed, withdrawn). */
  std::vector<Ack> TakeAcks();
  ActualSample Sample() const;

  bool paused() const { return paused_; }
  bool idle() const { return !running_ && queue_.empty(); }
  /** How many commands have started to run (each id at most once). */
  std::size_t started() const { return started_count_; }
  std::size_t queued() const { return queue_.size(); }
  const LabelTable& labels() const { return labels_; }
  BehaviourState state() const { return state_; }

 private:
  void StartNext();
  void Finish(bool ok, const Detection& detection);
  BehaviourState StateFor(const Command& command) const;

  BoltsSite* site_;
  LabelTable labels_;
  std::deque<Command> queue_;
  std::set<std::uint32_t> seen_;
  std::vector<Ack> done_;  // each command's end, as reported
  std::vector<Ack> acks_;
  bool paused_ = false;
  bool resumed_once_ = false;
  std::uint16_t accept_from_ = 0;
  std::uint16_t expected_seq_ = 1;  // the next command to run (the station's first is 1)
  std::size_t started_count_ = 0;
  // The running command.
  bool running_ = false;
  Command current_;
  BehaviourState state_ = BehaviourState::kFreeMotion;
  Eigen::Isometry3d frame_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d before_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();  // world start of the command's main motion
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir_ = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();
  int phase_ = 0;
  double t_ = 0;
  double phase_t_ = 0;
  double move_s_ = 0;
  bool contacted_ = false;
  bool left_contact_ = false;
  Eigen::Vector3d contact_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d back_from_ = Eigen::Vector3d::Zero();
};

}  // namespace jig::teleprog
