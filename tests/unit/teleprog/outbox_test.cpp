#include <gtest/gtest.h>
#include <jig/teleprog/outbox.h>

namespace jig::teleprog {
namespace {

Command Move(std::uint32_t id) {
  Command c;
  c.id = id;
  c.seq = static_cast<std::uint16_t>(id);
  c.target = {0, 0, 0.01 * id};
  return c;
}

std::vector<std::uint32_t> Ids(const std::vector<Command>& commands) {
  std::vector<std::uint32_t> ids;
  for (const auto& c : commands) ids.push_back(c.id);
  return ids;
}

Ack Executed(std::uint32_t id) {
  Ack a;
  a.id = id;
  a.status = Ack::Status::kExecuted;
  return a;
}

OutboxOptions Acoustic() {
  OutboxOptions o;
  o.hold_s = 3;
  o.batch = 3;
  o.resend_s = 16;
  o.done_resend_s = 48;
  o.rtt_s = 10;
  return o;
}

TEST(OutboxTest, CommandsWaitToShareASampleUntilTheBatchIsFullOrTheOldestHeldLongEnough) {
  Outbox box(Acoustic());
  box.Add(Move(1), 0.0);
  box.Add(Move(2), 0.5);
  EXPECT_TRUE(box.Due(1.0).empty());
  EXPECT_EQ(box.held(), 2u);
  EXPECT_EQ(Ids(box.Due(3.0)), (std::vector<std::uint32_t>{1, 2}));  // 1 waited 3 s
  box.Add(Move(3), 4.0);
  box.Add(Move(4), 4.5);
  box.Add(Move(5), 5.0);
  EXPECT_EQ(Ids(box.Due(5.0)), (std::vector<std::uint32_t>{3, 4, 5}));  // a full batch
  box.Add(Move(6), 6.0);
  EXPECT_EQ(Ids(box.Due(6.0, /*flush=*/true)), (std::vector<std::uint32_t>{6}));
  EXPECT_EQ(box.resends(), 0u);
  EXPECT_EQ(box.pending(), 6u);
}

TEST(OutboxTest, ALostCommandIsSentAgainAndOneThatArrivedIsNot) {
  Outbox box(Acoustic());
  box.Add(Move(1), 0.0);
  box.Add(Move(2), 0.0);
  ASSERT_EQ(box.Due(0.0, true).size(), 2u);
  // The site's report says 2 arrived: 1 was lost on the way.
  SiteReport report;
  report.MarkReceived(2);
  EXPECT_EQ(box.OnReport(report, 12.0), (std::vector<std::uint32_t>{2}));
  EXPECT_TRUE(box.Due(15.9).empty());
  EXPECT_EQ(Ids(box.Due(16.0)), (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(box.resends(), 1u);
  // Once it ended, nothing more of it goes.
  EXPECT_TRUE(box.OnAck(Executed(1), 28.0));
  EXPECT_TRUE(box.OnAck(Executed(2), 28.0));
  EXPECT_TRUE(box.Due(100.0).empty());
  EXPECT_EQ(box.pending(), 0u);
  // A second copy of an end (a failure report comes twice) is not news.
  EXPECT_FALSE(box.OnAck(Executed(2), 29.0));
}

TEST(OutboxTest, ACommandWhoseEndRecordWasLostIsSentAgainOnceALaterOneEnded) {
  Outbox box(Acoustic());
  for (std::uint32_t id = 1; id <= 3; ++id) box.Add(Move(id), 0.0);
  ASSERT_EQ(box.Due(0.0, true).size(), 3u);
  SiteReport report;
  for (std::uint32_t id = 1; id <= 3; ++id) report.MarkReceived(id);
  EXPECT_EQ(box.OnReport(report, 12.0).size(), 3u);
  // 2's end came, 1's did not: the site runs in sequence order, so 1's record was lost.
  EXPECT_TRUE(box.OnAck(Executed(2), 13.0));
  EXPECT_EQ(Ids(box.Due(13.0)), (std::vector<std::uint32_t>{1}));
  // 3 arrived and is still running or queued: it waits for its end.
  EXPECT_TRUE(box.Due(47.9).empty());
  EXPECT_EQ(Ids(box.Due(48.0)), (std::vector<std::uint32_t>{3}));
}

TEST(OutboxTest, ACommandSentAgainForALostRecordWaitsARoundTripForItsAnswer) {
  Outbox box(Acoustic());
  for (std::uint32_t id = 1; id <= 4; ++id) box.Add(Move(id), 0.0);
  ASSERT_EQ(box.Due(0.0, true).size(), 4u);
  SiteReport report;
  for (std::uint32_t id = 1; id <= 4; ++id) report.MarkReceived(id);
  ASSERT_EQ(box.OnReport(report, 7.0).size(), 4u);
  EXPECT_TRUE(box.OnAck(Executed(2), 12.0));
  EXPECT_EQ(Ids(box.Due(12.0)), (std::vector<std::uint32_t>{1}));
  // The next report's end of 3 left the site before the copy of 1 could get there.
  EXPECT_TRUE(box.OnAck(Executed(3), 13.8));
  EXPECT_TRUE(box.Due(13.8).empty());
  // A round trip after the copy, still no end of 1: it is sent again.
  EXPECT_TRUE(box.OnAck(Executed(4), 22.0));
  EXPECT_EQ(Ids(box.Due(22.0)), (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(box.resends(), 2u);
}

TEST(OutboxTest, ACommandSentBeforeOneThatArrivedWasLostAndGoesAgainAtOnce) {
  Outbox box(Acoustic());
  box.Add(Move(1), 0.0);
  ASSERT_EQ(Ids(box.Due(0.0, true)), (std::vector<std::uint32_t>{1}));
  box.Add(Move(2), 1.0);
  ASSERT_EQ(Ids(box.Due(1.0, true)), (std::vector<std::uint32_t>{2}));
  // 2 arrived, 1 did not: the link delivers in order, so 1 was lost. It goes again now,
  // not 16 s after it was sent.
  SiteReport report;
  report.MarkReceived(2);
  EXPECT_EQ(box.OnReport(report, 7.0), (std::vector<std::uint32_t>{2}));
  EXPECT_EQ(Ids(box.Due(7.0)), (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(box.resends(), 1u);
  // The next report left before the copy could arrive: it says nothing new of 1.
  EXPECT_TRUE(box.OnReport(report, 8.8).empty());
  EXPECT_TRUE(box.Due(8.8).empty());
  EXPECT_EQ(box.resends(), 1u);
}

TEST(OutboxTest, NoLossIsInferredFromTheSameSamplesCopyOrBeyondTheMasksReach) {
  Outbox box(Acoustic());
  // 1 and 2 went together: 2's arrival says nothing of 1 (it is still on its way, or the
  // report's receipt of it was lost with it).
  box.Add(Move(1), 0.0);
  box.Add(Move(2), 0.0);
  ASSERT_EQ(box.Due(0.0, true).size(), 2u);
  SiteReport report;
  report.MarkReceived(2);
  box.OnReport(report, 7.0);
  EXPECT_TRUE(box.Due(7.0).empty());
  // 3 sent after them, 20 to 36 later still: the report's mask reaches 16 below 36, not 3.
  box.Add(Move(3), 1.0);
  ASSERT_EQ(box.Due(1.0, true).size(), 1u);
  for (std::uint32_t id = 20; id <= 36; ++id) box.Add(Move(id), 2.0);
  ASSERT_EQ(box.Due(2.0, true).size(), 17u);
  for (std::uint32_t id = 20; id <= 36; ++id) report.MarkReceived(id);
  EXPECT_EQ(box.OnReport(report, 8.0).size(), 17u);
  EXPECT_TRUE(box.Due(8.0).empty());
  // 37 went at 9 and again at 26, 38 at 11: 37's arrival may be its first copy's, which
  // says nothing of 38.
  box.Add(Move(37), 9.0);
  ASSERT_EQ(box.Due(9.0, true).size(), 1u);
  box.Add(Move(38), 11.0);
  ASSERT_EQ(box.Due(11.0, true).size(), 1u);
  EXPECT_EQ(Ids(box.Due(26.0)), (std::vector<std::uint32_t>{1, 3, 37}));  // 16 s unheard of
  report.MarkReceived(37);
  EXPECT_EQ(box.OnReport(report, 26.5), (std::vector<std::uint32_t>{37}));
  EXPECT_TRUE(box.Due(26.5).empty());
  EXPECT_EQ(Ids(box.Due(27.0)), (std::vector<std::uint32_t>{38}));  // its own 16 s
}

// The last sample of a task is lost: nothing sent after it can show the gap. The first
// report made after it must have arrived (sent + half the round trip + the margin), with
// receipts or without, sends it again.
TEST(OutboxTest, ALostLastSampleGoesAgainAtTheFirstReportMadeAfterItShouldHaveArrived) {
  OutboxOptions o = Acoustic();
  o.arrival_margin_s = 2;
  Outbox box(o);
  box.Add(Move(1), 0.0);
  ASSERT_EQ(Ids(box.Due(0.0, true)), (std::vector<std::uint32_t>{1}));
  box.Add(Move(2), 1.0);
  ASSERT_EQ(Ids(box.Due(1.0, true)), (std::vector<std::uint32_t>{2}));
  SiteReport with_receipts;
  with_receipts.MarkReceived(1);
  // Made at 6.9: 2 may still be on its way (due there by 8).
  EXPECT_EQ(box.OnReport(with_receipts, 11.9), (std::vector<std::uint32_t>{1}));
  EXPECT_TRUE(box.Due(11.9).empty());
  // Made at 8.2, and still only 1: 2 was lost. It goes now, not at 17.
  EXPECT_TRUE(box.OnReport(with_receipts, 13.2).empty());
  EXPECT_EQ(Ids(box.Due(13.2)), (std::vector<std::uint32_t>{2}));
  EXPECT_EQ(box.resends(), 1u);
  // Reports without receipts: nothing arrived in their last two periods. The copy, sent
  // at 13.2, is not taken for lost before a report made at 20.2.
  SiteReport quiet;
  EXPECT_TRUE(box.OnReport(quiet, 25.0).empty());
  EXPECT_TRUE(box.Due(25.0).empty());
  EXPECT_TRUE(box.OnReport(quiet, 25.3).empty());
  EXPECT_EQ(Ids(box.Due(25.3)), (std::vector<std::uint32_t>{2}));
  EXPECT_EQ(box.resends(), 2u);
  // Without the margin (the default) the same reports infer nothing: the timer decides.
  Outbox timers(Acoustic());
  timers.Add(Move(2), 1.0);
  ASSERT_EQ(timers.Due(1.0, true).size(), 1u);
  timers.OnReport(quiet, 13.2);
  EXPECT_TRUE(timers.Due(13.2).empty());
  EXPECT_EQ(Ids(timers.Due(17.0)), (std::vector<std::uint32_t>{2}));
}

TEST(OutboxTest, AForgottenCommandIsNeverSent) {
  Outbox box(Acoustic());
  box.Add(Move(1), 0.0);
  box.Add(Move(2), 0.0);
  box.Forget(2);
  EXPECT_EQ(Ids(box.Due(0.0, true)), (std::vector<std::uint32_t>{1}));
  Ack withdrawn;
  withdrawn.id = 2;
  withdrawn.status = Ack::Status::kWithdrawn;
  EXPECT_FALSE(box.OnAck(withdrawn, 12.0));  // not the outbox's any more
}

}  // namespace
}  // namespace jig::teleprog
