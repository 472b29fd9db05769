#include <gtest/gtest.h>
#include <jig/teleprog/cause_table.h>
#include <jig/teleprog/command.h>
#include <jig/teleprog/expectation.h>

#include "support/expect_throw_message.h"

namespace jig::teleprog {
namespace {

TEST(CommandTest, ExpectationWithMinAboveMaxIsRefused) {
  Command c;
  c.id = 7;
  c.expect.force[2] = {5, -5};
  EXPECT_THROW_MESSAGE(Validate(c), "command 7: force z bounds [5, -5] has min > max");
  c.expect.force[2] = {};
  c.expect.gripper = {0.04, 0.03};
  EXPECT_THROW_MESSAGE(Validate(c), "command 7: gripper width [0.04, 0.03] has min > max");
  c.expect.gripper = {};
  c.type = CommandType::kGuardedMove;
  c.contact = {0.03, 0.01};
  EXPECT_THROW_MESSAGE(Validate(c), "command 7: contact distance [0.03, 0.01] has min > max");
}

TEST(CommandTest, OtherBadCommandsAreRefusedWithTheValue) {
  Command c;
  c.id = 3;
  c.type = CommandType::kTap;
  c.direction = {0, 0, 0};
  EXPECT_THROW_MESSAGE(Validate(c), "command 3: direction (0 0 0) is not a unit vector");
  c.direction = {0, 0, -1};
  c.frame = LabelRef::Fixture("a_very_long_fixture_name");
  EXPECT_THROW_MESSAGE(Validate(c),
                       "command 3: label name 'a_very_long_fixture_name' is longer than 11 "
                       "characters");
  c.frame = LabelRef::World();
  c.expect.duration_s = -1;
  EXPECT_THROW_MESSAGE(Validate(c), "command 3: duration -1 s must be positive");
  EXPECT_THROW_MESSAGE(ParseCommandType("jump"),
                       "unknown command type 'jump' (known: move_to, move_by, guarded, slide, "
                       "close, open, tool_on, tool_off, tap)");
}

Command GuardedDown() {
  Command c;
  c.type = CommandType::kGuardedMove;
  c.direction = {0, 0, -1};
  c.contact = {0.02, 0.03};
  c.expect.contact = Expectations::Contact::kMake;
  for (auto& r : c.expect.force) r = {-40, 40};
  c.expect.duration_s = 1;
  return c;
}

TEST(ExpectationTest, GuardedMoveMatchesContactInsideItsRange) {
  Sensed s;
  s.contact = true;
  s.force = {0, 0, 6};
  s.travelled = 0.025;
  EXPECT_FALSE(CheckSensed(GuardedDown(), s).detected());
  s.contact = false;
  s.travelled = 0.01;
  EXPECT_FALSE(CheckSensed(GuardedDown(), s).detected());
}

TEST(ExpectationTest, EarlyAndMissingContactAreDetectedAlongTheDirection) {
  Sensed s;
  s.contact = true;
  s.force = {0, 0, 6};
  s.travelled = 0.005;
  Detection d = CheckSensed(GuardedDown(), s);
  EXPECT_EQ(d.kind, ErrorKind::kEarlyContact);
  EXPECT_EQ(d.Text(),
            "contact after 5.0 mm along -Z of the task frame, before the expected 20.0 mm");
  s.contact = false;
  s.travelled = 0.031;
  d = CheckSensed(GuardedDown(), s);
  EXPECT_EQ(d.kind, ErrorKind::kNoContact);
  EXPECT_EQ(d.Text(), "no contact within 30.0 mm along -Z of the task frame");
}

TEST(ExpectationTest, ForceOutsideItsBoundsIsNamedByAxisAndSign) {
  Sensed s;
  s.contact = true;
  s.travelled = 0.025;
  s.force = {0, 0, 41.3};
  Detection d = CheckSensed(GuardedDown(), s);
  EXPECT_EQ(d.kind, ErrorKind::kUnexpectedForce);
  EXPECT_EQ(d.DirectionText(), "+Z");
  EXPECT_EQ(d.Text(), "unexpected force in +Z of the task frame (41.3 N, bound 40.0 N)");
  s.force = {-50, 0, 6};
  d = CheckSensed(GuardedDown(), s);
  EXPECT_EQ(d.DirectionText(), "-X");
}

TEST(ExpectationTest, FreeMotionSlideGripperAndTime) {
  Command free;
  free.expect.contact = Expectations::Contact::kNone;
  Sensed s;
  s.contact = true;
  s.force = {0, 8, 0};
  Detection d = CheckSensed(free, s);
  EXPECT_EQ(d.kind, ErrorKind::kUnexpectedContact);
  EXPECT_EQ(d.DirectionText(), "+Y");

  Command slide;
  slide.type = CommandType::kSlide;
  slide.expect.contact = Expectations::Contact::kKeep;
  s = {};
  EXPECT_EQ(CheckSensed(slide, s).kind, ErrorKind::kLostContact);

  Command close;
  close.type = CommandType::kCloseGripper;
  close.expect.gripper = {0.03, 0.04};
  s = {};
  s.gripper_width = 0.0;
  EXPECT_FALSE(CheckSensed(close, s).detected());  // the fingers are still moving
  s.gripper_settled = true;
  d = CheckSensed(close, s);
  EXPECT_EQ(d.kind, ErrorKind::kGripperWidth);
  s.gripper_width = 0.035;
  EXPECT_FALSE(CheckSensed(close, s).detected());

  Command timed;
  timed.expect.duration_s = 0.5;
  s = {};
  s.elapsed_s = 1.49;
  EXPECT_FALSE(CheckSensed(timed, s).detected());
  s.elapsed_s = 1.51;
  EXPECT_EQ(CheckSensed(timed, s).kind, ErrorKind::kTimeout);
}

TEST(CauseTableTest, GuessesByErrorAndState) {
  const std::uint8_t code = GuessCause(ErrorKind::kEarlyContact, BehaviourState::kInserting);
  EXPECT_EQ(CauseText(code), "missed the hole: the bolt is pushing on the surface");
  // The same error in another state is another guess.
  EXPECT_EQ(CauseText(GuessCause(ErrorKind::kEarlyContact, BehaviourState::kApproach)),
            "something is above the expected surface: a bolt still in the hole, or the box is "
            "higher");
  EXPECT_EQ(CauseText(GuessCause(ErrorKind::kNoContact, BehaviourState::kTapping)),
            "the bolt did not come out: the socket is empty");
  EXPECT_EQ(GuessCause(ErrorKind::kGripperWidth, BehaviourState::kTapping), 0);
  EXPECT_EQ(CauseText(0), "no guess for this error in this state");
  EXPECT_THROW_MESSAGE(CauseText(99), "unknown cause code 99 (known: 0 to 19)");
}

TEST(CauseTableTest, CodesAreTheRowNumbersAndPairsAreUnique) {
  const auto& table = CauseTable();
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(table[i].code, i + 1);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_FALSE(table[i].error == table[j].error && table[i].state == table[j].state) << i;
    }
  }
}

}  // namespace
}  // namespace jig::teleprog
