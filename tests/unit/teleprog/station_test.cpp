#include <gtest/gtest.h>
#include <jig/teleprog/bolts_task.h>
#include <jig/teleprog/remote_site.h>
#include <jig/teleprog/station.h>

#include "support/expect_throw_message.h"

namespace jig::teleprog {
namespace {

// A station fed by a hand that works on Hole1: down onto its bolt, the wrench, up.
class StationTest : public ::testing::Test {
 protected:
  StationTest() : station_(MakeLabels(), MakeOptions()) {
    s_.position = {0.85, -0.15, 0.35};
    s_.facts = {"Hole1_has_bolt"};
    station_.Start(s_);
  }
  static LabelTable MakeLabels() {
    LabelTable labels;
    labels.SetFixture("Hole1", Eigen::Isometry3d(Eigen::Translation3d(0.85, -0.15, 0.3)));
    return labels;
  }
  static StationOptions MakeOptions() { return {}; }
  void Move(const Eigen::Vector3d& to, bool contact_at_end) {
    const Eigen::Vector3d from = s_.position;
    for (int i = 1; i <= 40; ++i) {
      s_.position = from + (to - from) * (i / 40.0);
      s_.contact = contact_at_end && i == 40;
      Feed();
    }
  }
  void Hold(int samples) {
    for (int i = 0; i < samples; ++i) Feed();
  }
  void Feed() {
    s_.t_s += 0.01;
    for (const Command& c : station_.Record(s_)) sent_.push_back(c);
  }
  void Unscrew() {
    Move({0.85, -0.15, 0.3}, true);
    s_.tool_on = true;
    Hold(170);
    s_.tool_on = false;
    s_.facts = {"socket_has_bolt"};
    Feed();
    s_.contact = false;
    Move({0.85, -0.15, 0.4}, false);
    Hold(5);
  }
  Ack Executed(std::uint32_t id) {
    Ack a;
    a.id = id;
    a.status = Ack::Status::kExecuted;
    return a;
  }

  Station station_;
  HandSample s_;
  std::vector<Command> sent_;
};

TEST_F(StationTest, HistoryRecordsSentAckedExecutedAndPositions) {
  Unscrew();
  ASSERT_GE(sent_.size(), 3u);
  EXPECT_EQ(sent_[0].type, CommandType::kGuardedMove);
  EXPECT_EQ(sent_[1].type, CommandType::kToolOn);
  for (std::size_t i = 0; i < sent_.size(); ++i) EXPECT_EQ(sent_[i].seq, i + 1);
  station_.MarkSent(1, 1.0);
  Ack received;
  received.id = 1;
  received.status = Ack::Status::kReceived;
  station_.OnAck(received, 6.0);
  Ack done = Executed(1);
  done.actual = {0.85, -0.15, 0.301};
  station_.OnAck(done, 7.0);
  const HistoryEntry& e = station_.Find(1);
  EXPECT_EQ(e.status, HistoryEntry::Status::kExecuted);
  EXPECT_DOUBLE_EQ(e.sent_s, 1.0);
  EXPECT_DOUBLE_EQ(e.received_s, 6.0);
  EXPECT_DOUBLE_EQ(e.done_s, 7.0);
  EXPECT_NEAR((e.commanded - Eigen::Vector3d(0.85, -0.15, 0.3)).norm(), 0, 1e-9);
  ASSERT_TRUE(e.actual.has_value());
  EXPECT_NEAR(e.actual->z(), 0.301, 1e-12);
  EXPECT_EQ(station_.in_flight(), 0u);
}

TEST_F(StationTest, FailureWindsBackTheModelAndWithdrawsWhatFollowed) {
  Unscrew();
  const std::size_t made = sent_.size();
  for (const Command& c : sent_) station_.MarkSent(c.id, 1.0);
  station_.OnAck(Executed(1), 6.0);
  // The wrench (command 2) fails at the remote site: the socket slipped off.
  Ack fail;
  fail.id = 2;
  fail.status = Ack::Status::kFailed;
  fail.detection.kind = ErrorKind::kLostContact;
  fail.state = BehaviourState::kUnscrewing;
  fail.after = {0.85, -0.15, 0.31};
  EXPECT_TRUE(station_.OnAck(fail, 9.0));
  EXPECT_TRUE(station_.recovering());
  EXPECT_EQ(*station_.failed(), 2u);
  EXPECT_EQ(station_.Find(2).status, HistoryEntry::Status::kFailed);
  for (std::size_t id = 3; id <= made; ++id) {
    EXPECT_EQ(station_.Find(static_cast<std::uint32_t>(id)).status,
              HistoryEntry::Status::kWithdrawn);
  }
  // The model is back to just before the wrench: the bolt in its hole, the socket empty.
  EXPECT_TRUE(station_.model().Holds("Hole1_has_bolt"));
  EXPECT_FALSE(station_.model().Holds(kSocketHasBolt));
  EXPECT_NEAR((station_.model().tool - Eigen::Vector3d(0.85, -0.15, 0.3)).norm(), 0, 1e-9);
  EXPECT_EQ(station_.cursor(), 1u);
  // The hand moves the model while recovering, but makes no commands.
  Move({0.85, -0.15, 0.45}, false);
  EXPECT_EQ(sent_.size(), made);
  // Stepping shows commanded against actual, clamped at the ends.
  EXPECT_EQ(station_.Step(-1).command.id, 1u);
  EXPECT_EQ(station_.Step(-5).command.id, 1u);
  EXPECT_EQ(station_.Step(1).command.id, 2u);
  ASSERT_TRUE(station_.Step(0).actual.has_value());
  EXPECT_NEAR(station_.Step(0).actual->z(), 0.31, 1e-12);
  // Resuming: the remote site accepts from the next sequence number on.
  EXPECT_EQ(station_.Resume(20.0), made + 1);
  EXPECT_FALSE(station_.recovering());
  Move({0.85, -0.15, 0.35}, false);
  Hold(5);
  ASSERT_GT(sent_.size(), made);
  EXPECT_EQ(sent_[made].seq, made + 1);
}

TEST_F(StationTest, RewindIsRefusedPastCommandsThatRan) {
  Unscrew();
  station_.OnAck(Executed(1), 6.0);
  station_.OnAck(Executed(2), 8.0);
  EXPECT_THROW_MESSAGE(station_.Rewind(1),
                       "cannot wind back to command 1: command 2 after it already ran on the "
                       "robot");
  EXPECT_FALSE(station_.recovering());
  EXPECT_THROW_MESSAGE(station_.Rewind(99), "no command 99 in the history (commands 1 to 3)");
}

TEST_F(StationTest, OverrideUpdatesTheFactsThatActivateFixtures) {
  Unscrew();
  station_.OnAck(Executed(1), 6.0);
  station_.OnAck(Executed(2), 8.0);
  EXPECT_TRUE(station_.model().Holds(kSocketHasBolt));
  EXPECT_FALSE(station_.model().Holds("Hole1_has_bolt"));
  // "The bolt did not come out."
  station_.Override(2, false);
  EXPECT_TRUE(station_.model().Holds("Hole1_has_bolt"));
  EXPECT_FALSE(station_.model().Holds(kSocketHasBolt));
  EXPECT_EQ(station_.Find(2).status, HistoryEntry::Status::kFailed);
  EXPECT_TRUE(station_.Find(2).overridden);
  station_.Override(2, true);
  EXPECT_TRUE(station_.model().Holds(kSocketHasBolt));
  EXPECT_FALSE(station_.model().Holds("Hole1_has_bolt"));
  EXPECT_EQ(station_.Find(2).status, HistoryEntry::Status::kExecuted);
}

TEST_F(StationTest, OverrideOfAnUnknownCommandIsRefusedAndChangesNothing) {
  Unscrew();
  const ModelState before = station_.model();
  EXPECT_THROW_MESSAGE(station_.Override(42, true),
                       "no command 42 in the history (commands 1 to 3)");
  EXPECT_EQ(station_.model().facts, before.facts);
}

TEST_F(StationTest, CommandRelativeToAMissingLabelIsRefusedAndChangesNothing) {
  Command c;
  c.type = CommandType::kMoveTo;
  c.frame = LabelRef::Contact(17);
  EXPECT_THROW_MESSAGE(station_.Add(c, 1.0),
                       "command 1: no label 'contact:17' (known: world, fixture:Hole1)");
  c.frame = LabelRef::Fixture("Hole9");
  EXPECT_THROW_MESSAGE(station_.Add(c, 1.0),
                       "command 1: no label 'fixture:Hole9' (known: world, fixture:Hole1)");
  c.frame = LabelRef::Fixture("Hole1");
  c.expect.force[0] = {10, -10};
  EXPECT_THROW_MESSAGE(station_.Add(c, 1.0), "command 1: force x bounds [10, -10] has min > max");
  EXPECT_TRUE(station_.history().empty());
  c.expect.force[0] = {-10, 10};
  const Command added = station_.Add(c, 1.0);
  EXPECT_EQ(added.id, 1u);
  EXPECT_EQ(added.seq, 1u);
  EXPECT_EQ(station_.history().size(), 1u);
}

TEST(StationConservativenessTest, TapsAreInsertedByLevel) {
  for (int level = 0; level <= 2; ++level) {
    LabelTable labels;
    labels.SetFixture("Hole1", Eigen::Isometry3d(Eigen::Translation3d(0.85, -0.15, 0.3)));
    StationOptions options;
    options.conservativeness = level;
    Station station(labels, options);
    HandSample s;
    s.position = {0.85, -0.15, 0.35};
    s.facts = {"Hole1_has_bolt"};
    station.Start(s);
    std::vector<Command> sent;
    auto feed = [&] {
      s.t_s += 0.01;
      for (const Command& c : station.Record(s)) sent.push_back(c);
    };
    auto move = [&](double z, bool contact) {
      const double from = s.position.z();
      for (int i = 1; i <= 40; ++i) {
        s.position.z() = from + (z - from) * i / 40.0;
        s.contact = contact && i == 40;
        feed();
      }
      for (int i = 0; i < 5; ++i) feed();
    };
    auto wrench = [&](std::vector<std::string> facts_after) {
      s.tool_on = true;
      for (int i = 0; i < 150; ++i) feed();
      s.tool_on = false;
      s.facts = std::move(facts_after);
      feed();
      s.contact = false;
    };
    move(0.3, true);
    wrench({"socket_has_bolt"});  // unscrew
    move(0.4, false);
    move(0.32, true);
    wrench({"Hole1_has_bolt"});  // screw back in
    move(0.4, false);
    int taps = 0;
    for (std::size_t i = 0; i < sent.size(); ++i) {
      if (sent[i].type != CommandType::kTap) continue;
      ++taps;
      EXPECT_TRUE(sent[i].verification);
      EXPECT_EQ(sent[i].frame, LabelRef::Fixture("Hole1"));
      // Right after the lift off the hole.
      ASSERT_GT(i, 0u);
      EXPECT_EQ(sent[i - 1].type, CommandType::kMoveTo);
      EXPECT_EQ(sent[i].expect.contact, Expectations::Contact::kMake);
    }
    EXPECT_EQ(taps, level) << "level " << level;
    if (level >= 1) {
      // After the unscrew a bolt is in the socket: it touches 4 cm sooner.
      const auto first = std::find_if(sent.begin(), sent.end(),
                                      [](const Command& c) { return c.type == CommandType::kTap; });
      EXPECT_NEAR(first->contact.min, 0.06 - 0.03 - 0.008, 1e-12);
    }
  }
  Station station(LabelTable{});
  EXPECT_THROW_MESSAGE(station.SetConservativeness(3),
                       "conservativeness must be 0, 1 or 2 (got 3)");
  EXPECT_EQ(station.conservativeness(), 0);
}

// The recovery of the missed hole: the station's search taps around Hole3 run on the
// true site (Hole3 8 mm from the model); the tap over the hole fails deeper than the
// box top, and the site's report says where the hole is.
TEST(StationSearchTest, TapsFindTheMissedHoleFromWhatTheSiteReports) {
  const BoltsLayout layout = DefaultBoltsLayout();
  StationOptions options;
  options.bolt_length_m = layout.site.bolt_length;
  Station station(layout.Labels(), options);
  HandSample s;
  s.position = {0.95, 0, 0.36};
  s.facts = {kSocketHasBolt};
  station.Start(s);
  const std::size_t before = station.history().size();
  EXPECT_THROW_MESSAGE(station.Search("Hole3", {}, 1.0),
                       "search: nothing to recover from (no failure was reported)");
  // The insertion fails: the bolt stands on the box top.
  Command insert;
  insert.type = CommandType::kGuardedMove;
  insert.frame = LabelRef::Fixture("Hole3");
  insert.target = {0, 0, 0.06};
  insert.direction = {0, 0, -1};
  insert.contact = {0.034, 0.046};
  insert.expect.contact = Expectations::Contact::kMake;
  insert = station.Add(insert, 1.0);
  Ack fail;
  fail.id = insert.id;
  fail.status = Ack::Status::kFailed;
  fail.detection.kind = ErrorKind::kEarlyContact;
  fail.state = BehaviourState::kInserting;
  ASSERT_TRUE(station.OnAck(fail, 11.0));
  const std::size_t with_insert = station.history().size();
  EXPECT_EQ(with_insert, before + 1);
  EXPECT_THROW_MESSAGE(station.Search("Hole9", {}, 12.0),
                       "search: no fixture 'Hole9' (known: world, fixture:Hole1, fixture:Hole2, "
                       "fixture:Hole3)");
  SearchOptions wide;
  wide.step_m = 0.02;
  EXPECT_THROW_MESSAGE(station.Search("Hole3", wide, 12.0),
                       "search: radius 0.01 m and step 0.02 m must be positive, the step at most "
                       "the radius");
  EXPECT_EQ(station.history().size(), with_insert);  // nothing changed

  const std::vector<Command> taps = station.Search("Hole3", {}, 12.0);
  // Every 4 mm within 10 mm, the feature itself left out: 4 at 4 mm, 4 at 5.7, 4 at 8, 8 at 8.9.
  ASSERT_EQ(taps.size(), 20u);
  EXPECT_EQ(taps.front().seq, insert.seq + 1);
  EXPECT_NEAR(taps.front().target.head<2>().norm(), 0.004, 1e-12);
  EXPECT_NEAR(taps.back().target.head<2>().norm(), std::hypot(0.008, 0.004), 1e-12);
  EXPECT_TRUE(station.recovering());
  EXPECT_TRUE(station.history().back().search);

  // The taps on the true site, the bolt carried above where the model has Hole3.
  BoltsSite site(layout.TrueHoles(), layout.site);
  site.Place({0.95, 0, 0.36}, true);
  RemoteExecutor remote(&site);
  for (const auto& h : layout.holes) {
    remote.SetFeature(h.name, Eigen::Isometry3d(Eigen::Translation3d(h.position)));
  }
  remote.Resume(taps.front().seq);  // as the station's session does before the taps
  for (const Command& c : taps) remote.Submit(c);
  std::vector<Ack> acks;
  for (int i = 0; i < 60000 && !remote.paused() && !remote.idle(); ++i) {
    remote.Step();
    for (const Ack& a : remote.TakeAcks()) acks.push_back(a);
  }
  ASSERT_TRUE(remote.paused());
  ASSERT_FALSE(acks.empty());
  // Ten taps up to the one over the hole, each from a centimetre above the box top: the
  // site found it in under 10 s (from 2 cm, each tap a second down, it took 25 s).
  EXPECT_LT(site.time_s(), 10.0);
  const Ack& found = acks.back();
  ASSERT_EQ(found.status, Ack::Status::kFailed);
  EXPECT_EQ(found.detection.kind, ErrorKind::kNoContact);
  // The tap 8 mm along +x: where the hole truly is.
  const Command& tap = station.Find(found.id).command;
  EXPECT_NEAR(tap.target.x(), 0.008, 1e-12);
  EXPECT_NEAR(tap.target.y(), 0, 1e-12);
  // Where the tool stopped is the hole, well within its capture of a bolt (3 mm): each tap
  // goes down only once the tool is at its point.
  EXPECT_NEAR(found.after.x(), layout.TrueHoles()[2].position.x(), 0.001);
  EXPECT_NEAR(found.after.y(), layout.TrueHoles()[2].position.y(), 0.001);
  for (std::size_t i = 0; i + 1 < acks.size(); ++i) {
    EXPECT_EQ(acks[i].status, Ack::Status::kExecuted) << acks[i].id;
    station.OnAck(acks[i], 20.0);
  }
  EXPECT_TRUE(station.OnAck(found, 21.0));
  EXPECT_EQ(*station.failed(), found.id);
  EXPECT_EQ(station.history().back().status, HistoryEntry::Status::kWithdrawn);
}

}  // namespace
}  // namespace jig::teleprog
