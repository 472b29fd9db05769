#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace jig::teleprog {

/** How a mismatch between sensed and expected was detected. */
enum class ErrorKind : std::uint8_t {
  kNone = 0,
  kUnexpectedForce = 1,    ///< a force component outside its bounds (`axis`, `sign`)
  kUnexpectedContact = 2,  ///< contact where none was expected
  kEarlyContact = 3,       ///< contact before the expected distance range
  kNoContact = 4,          ///< no contact within the expected distance range
  kLostContact = 5,        ///< contact lost where it had to be kept
  kGripperWidth = 6,       ///< the gripper closed outside the expected width range
  kTimeout = 7,            ///< the command took more than 3 times its expected duration
  kUnknownLabel = 8,       ///< the command's label is unknown at the remote site
};

/** "unexpected_force", "unexpected_contact", ... */
const char* ErrorKindName(ErrorKind kind);

/** What the remote robot was doing (the behavioural state of the cause table). */
enum class BehaviourState : std::uint8_t {
  kFreeMotion = 0,  ///< moving with nothing in the socket
  kCarrying = 1,    ///< moving with a bolt in the socket
  kApproach = 2,    ///< guarded move towards a surface or a bolt head, socket empty
  kInserting = 3,   ///< guarded move with a bolt in the socket (into a hole)
  kSliding = 4,     ///< moving along a surface in contact
  kGrasping = 5,    ///< closing the gripper
  kUnscrewing = 6,  ///< the wrench running on a bolt head with the socket empty
  kScrewing = 7,    ///< the wrench running with a bolt in the socket
  kTapping = 8,     ///< a verification tap
};

/** "free_motion", "carrying", ... */
const char* BehaviourStateName(BehaviourState state);

/** How a mismatch was detected: what, along which axis of the task frame, and the
 * value sensed against the one expected. */
struct Detection {
  ErrorKind kind = ErrorKind::kNone;
  int axis = 2;         ///< 0, 1, 2: x, y, z of the task frame (force, contact distance)
  int sign = 1;         ///< +1 or -1: the direction along `axis`
  double value = 0;     ///< the sensed value (N, m, s)
  double expected = 0;  ///< the bound it crossed
  bool detected() const { return kind != ErrorKind::kNone; }
  /** "unexpected force in +Z of the task frame (41.3 N, bound 20 N)". */
  std::string Text() const;
  /** "+Z", "-X", ... */
  std::string DirectionText() const;
};

/** What the remote site tells the station about a command. */
struct Ack {
  enum class Status : std::uint8_t {
    kReceived = 1,   ///< queued (or a duplicate of one queued or done)
    kExecuted = 2,   ///< ran with every expectation met
    kFailed = 3,     ///< a mismatch paused the robot: see `detection`
    kWithdrawn = 4,  ///< dropped unrun: sent before the station had heard of an error
  };
  std::uint32_t id = 0;
  Status status = Status::kReceived;
  /** m, world: the tool's actual position at the end (kExecuted, kFailed). */
  Eigen::Vector3d actual = Eigen::Vector3d::Zero();
  /** kExecuted after a contact (guarded, tap, slide): where the contact was, world. */
  bool has_contact = false;
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();
  /** kFailed: how it was detected, the state, the guessed cause (a cause-table code)
   * and the tool's positions just before the command and just after the detection. */
  Detection detection;
  BehaviourState state = BehaviourState::kFreeMotion;
  std::uint8_t cause = 0;
  Eigen::Vector3d before = Eigen::Vector3d::Zero();
  Eigen::Vector3d after = Eigen::Vector3d::Zero();
  double remote_time_s = 0;  ///< the remote site's clock when it was sent
};

const char* AckStatusName(Ack::Status status);

/** The tool's actual state, streamed back at the rate the link carries. */
struct ActualSample {
  std::uint32_t command = 0;                           ///< the command running (0: none)
  double time_s = 0;                                   ///< remote clock, s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, world
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     ///< N, world, on the tool
  bool paused = false;
};

/** What the remote site streams back: the actual sample, and with it (when `has_acks`)
 * which commands arrived (cumulative: the highest id and the 16 below it) and the
 * acknowledgements since the last report: executed, failed, withdrawn, and the last
 * status of a command delivered again. Each record is sent once; a lost one is made good
 * by the station sending its command again (the site answers a duplicate with its last
 * status). */
struct SiteReport {
  ActualSample sample;
  bool has_acks = false;
  std::uint32_t received_top = 0;   ///< the highest command id received (0: none)
  std::uint16_t received_mask = 0;  ///< bit i: command received_top - 1 - i received
  std::vector<Ack> acks;
  /** Whether the report says command `id` arrived. */
  bool Received(std::uint32_t id) const;
  /** Adds `id` to what arrived (sets has_acks). */
  void MarkReceived(std::uint32_t id);
};

}  // namespace jig::teleprog
