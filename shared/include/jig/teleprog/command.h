#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace jig::teleprog {

/** What a symbolic command asks of the remote robot. */
enum class CommandType : std::uint8_t {
  kMoveTo = 1,        ///< to `target` in the label's frame
  kMoveBy = 2,        ///< by `target` (the label's axes) from where the tool is
  kGuardedMove = 3,   ///< to `target`, then along `direction` until contact, within `contact`
  kSlide = 4,         ///< to `target` in the label's frame, staying in contact
  kCloseGripper = 5,  ///< close; an object of width within `expect.gripper` expected
  kOpenGripper = 6,
  kToolOn = 7,   ///< run the tool (the impact wrench) for `expect.duration_s`
  kToolOff = 8,  ///< stop the tool
  kTap = 9,      ///< verification: to `target`, along `direction` until contact, back
};

/** "move_to", "move_by", "guarded", "slide", "close", "open", "tool_on", "tool_off", "tap". */
const char* CommandTypeName(CommandType type);
/** @throws std::invalid_argument "unknown command type 'X' (known: move_to, ...)". */
CommandType ParseCommandType(const std::string& name);
/** Whether commands of `type` carry a direction (guarded, tap). */
bool HasDirection(CommandType type);
/** Whether commands of `type` move the tool to a position (move_to, move_by, slide). */
bool HasTarget(CommandType type);

/** What a command's position is relative to (section 5.1 of Sayers and Paul): a
 * place the station labelled symbolically, never an absolute position, so that
 * errors of consecutive moves do not add up. */
struct LabelRef {
  enum class Kind : std::uint8_t {
    kWorld = 0,    ///< the world frame (the first approach, before any contact)
    kFixture = 1,  ///< a fixture feature: `name` is the fixture's name
    kContact = 2,  ///< the contact position of command `contact` (as the robot sensed it)
  };
  Kind kind = Kind::kWorld;
  std::string name;           ///< kFixture: at most kMaxLabelName characters
  std::uint32_t contact = 0;  ///< kContact: the id of the command that made the contact

  static LabelRef World() { return {}; }
  static LabelRef Fixture(std::string fixture) { return {Kind::kFixture, std::move(fixture), 0}; }
  static LabelRef Contact(std::uint32_t id) { return {Kind::kContact, "", id}; }
  /** "world", "fixture:NAME", "contact:ID". */
  std::string ToString() const;
  bool operator==(const LabelRef& other) const {
    return kind == other.kind && name == other.name && contact == other.contact;
  }
};

/** Fixture names longer than this cannot be labels: with the longest, a command and its
 * RTPS headers stay within 128 bytes. */
constexpr std::size_t kMaxLabelName = 11;

/** A closed interval; unbounded sides are +-infinity. */
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool Contains(double v) const { return v >= min && v <= max; }
  bool bounded() const { return min > -kInf || max < kInf; }
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

/** What the remote site must sense while a command runs; a mismatch pauses it. */
struct Expectations {
  enum class Contact : std::uint8_t {
    kAny = 0,   ///< not checked
    kNone = 1,  ///< no contact at any time (free motion)
    kMake = 2,  ///< contact must be made (guarded move, tap)
    kKeep = 3,  ///< contact throughout (slide, tool on a bolt)
  };
  Contact contact = Contact::kAny;
  /** N, per axis of the task frame (the label's frame); unbounded = not checked. */
  Range force[3];
  /** m, the gripper's opening at the end; unbounded = not checked. */
  Range gripper;
  /** s the command should take; the remote site reports a timeout after 3 times this. */
  double duration_s = 0.5;
};

/** One symbolic command of the master station. */
struct Command {
  std::uint32_t id = 0;   ///< unique within a session, never reused (idempotence)
  std::uint16_t seq = 0;  ///< the order of execution (wraps at 65536)
  CommandType type = CommandType::kMoveTo;
  LabelRef frame;
  /** m, in the label's frame: the final position (move_to, slide), the start of
   * the guarded part (guarded, tap) or a displacement (move_by). The tool keeps
   * its orientation. */
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  /** Unit vector in the label's frame (guarded move, tap). */
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();
  /** m along `direction` from the start where contact is expected (guarded, tap). */
  Range contact{0, 0.05};
  Expectations expect;
  /** Inserted by the station's conservativeness, not by the operator's hand. */
  bool verification = false;
};

/** Checks a command before it is sent.
 * @throws std::invalid_argument with the bad value, e.g.
 *   "command 7: force z bounds [5, -5] has min > max",
 *   "command 7: contact distance [0.03, 0.01] has min > max",
 *   "command 7: gripper width [0.04, 0.03] has min > max",
 *   "command 7: direction (0 0 0) is not a unit vector",
 *   "command 7: label name 'a_very_long_fixture_name' is longer than 11 characters",
 *   "command 7: duration -1 s must be positive". */
void Validate(const Command& command);

/** A one-line description for people: "#7 guarded from fixture:Hole2 along (0 0 -1),
 * contact in [0.01, 0.03] m". */
std::string Describe(const Command& command);

/** The task frame axis names, "x", "y", "z". */
const char* AxisName(int axis);

}  // namespace jig::teleprog
