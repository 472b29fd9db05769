#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/teleprog/command.h>
#include <jig/teleprog/report.h>

#include <cctype>

namespace jig::teleprog {

const char* ErrorKindName(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kNone:
      return "none";
    case ErrorKind::kUnexpectedForce:
      return "unexpected_force";
    case ErrorKind::kUnexpectedContact:
      return "unexpected_contact";
    case ErrorKind::kEarlyContact:
      return "early_contact";
    case ErrorKind::kNoContact:
      return "no_contact";
    case ErrorKind::kLostContact:
      return "lost_contact";
    case ErrorKind::kGripperWidth:
      return "gripper_width";
    case ErrorKind::kTimeout:
      return "timeout";
    case ErrorKind::kUnknownLabel:
      return "unknown_label";
  }
  return "unknown";
}

const char* BehaviourStateName(BehaviourState state) {
  switch (state) {
    case BehaviourState::kFreeMotion:
      return "free_motion";
    case BehaviourState::kCarrying:
      return "carrying";
    case BehaviourState::kApproach:
      return "approach";
    case BehaviourState::kInserting:
      return "inserting";
    case BehaviourState::kSliding:
      return "sliding";
    case BehaviourState::kGrasping:
      return "grasping";
    case BehaviourState::kUnscrewing:
      return "unscrewing";
    case BehaviourState::kScrewing:
      return "screwing";
    case BehaviourState::kTapping:
      return "tapping";
  }
  return "unknown";
}

const char* AckStatusName(Ack::Status status) {
  switch (status) {
    case Ack::Status::kReceived:
      return "received";
    case Ack::Status::kExecuted:
      return "executed";
    case Ack::Status::kFailed:
      return "failed";
    case Ack::Status::kWithdrawn:
      return "withdrawn";
  }
  return "unknown";
}

std::string Detection::DirectionText() const {
  std::string axis_name = AxisName(axis);
  axis_name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(axis_name[0])));
  return (sign < 0 ? "-" : "+") + axis_name;
}

std::string Detection::Text() const {
  const std::string dir = DirectionText();
  switch (kind) {
    case ErrorKind::kNone:
      return "no error";
    case ErrorKind::kUnexpectedForce:
      return fmt::format("unexpected force in {} of the task frame ({} N, bound {} N)", dir,
                         core::FormatFixed(value, 1), core::FormatFixed(expected, 1));
    case ErrorKind::kUnexpectedContact:
      return fmt::format("unexpected contact, force in {} of the task frame ({} N)", dir,
                         core::FormatFixed(value, 1));
    case ErrorKind::kEarlyContact:
      return fmt::format(
          "contact after {} mm along {} of the task frame, before the expected {} mm",
          core::FormatFixed(value * 1e3, 1), dir, core::FormatFixed(expected * 1e3, 1));
    case ErrorKind::kNoContact:
      return fmt::format("no contact within {} mm along {} of the task frame",
                         core::FormatFixed(expected * 1e3, 1), dir);
    case ErrorKind::kLostContact:
      return fmt::format("contact lost along {} of the task frame", dir);
    case ErrorKind::kGripperWidth:
      return fmt::format("gripper closed to {} mm, outside the expected range (bound {} mm)",
                         core::FormatFixed(value * 1e3, 1), core::FormatFixed(expected * 1e3, 1));
    case ErrorKind::kTimeout:
      return fmt::format("took over {} s (expected {} s)", core::FormatFixed(value, 1),
                         core::FormatFixed(expected, 1));
    case ErrorKind::kUnknownLabel:
      return "the command's label is unknown at the remote site";
  }
  return "unknown error";
}

}  // namespace jig::teleprog
