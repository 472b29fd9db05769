// A small recording made here, sample by sample, read back as a run's timeline
// and drawn: the picture is checked by its pixels.
#include <gtest/gtest.h>
#include <jig/dds/topics.h>
#include <jig/idl/activityPubSubTypes.h>
#include <jig/idl/executorPubSubTypes.h>
#include <jig/idl/fixturePubSubTypes.h>
#include <jig/idl/planningPubSubTypes.h>
#include <jig/pictures/timeline.h>
#include <jig/recorder/recording.h>
#include <jig/recorder/timeline_analysis.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/png_pixels.h"

namespace jig::recorder {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kS = 1000000000;

class TimelineAnalysisTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("jig-timeline-test-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "known.db").string();
    MakeKnownRecording();
  }
  void TearDown() override { fs::remove_all(dir_); }

  template <typename PubSubType, typename Msg>
  void Add(double t_s, const char* topic, Msg msg) {
    PubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
    ASSERT_TRUE(type.serialize(&msg, &payload));
    RecordedSample s;
    s.time_ns = static_cast<std::int64_t>(t_s * kS);
    s.source_ns = start_ + s.time_ns;
    s.topic = topic;
    s.type = type.getName();
    s.writer = "01";
    s.cdr.assign(payload.data, payload.data + payload.length);
    out_->Add(s);
  }

  void Fixture(double t, const std::string& name, std::uint64_t revision, bool deleted = false) {
    idl::FixtureMsg m;
    m.name(name);
    m.kind("axis");
    m.deleted(deleted);
    m.stamp().generation(1);
    m.stamp().revision(revision);
    m.stamp().author("ana");
    Add<idl::FixtureMsgPubSubType>(t, dds::kFixturesTopic, m);
  }
  void Activity(double t, const std::string& action, const std::string& fixture) {
    idl::ActivityMsg m;
    m.operator_name("ana");
    m.action(action);
    m.fixture(fixture);
    Add<idl::ActivityMsgPubSubType>(t, dds::kActivityTopic, m);
  }
  void Request(double t, const std::string& id) {
    idl::PlanRequestMsg m;
    m.id(id);
    m.operator_name(id.substr(0, 3));
    Add<idl::PlanRequestMsgPubSubType>(t, dds::kPlanRequestsTopic, m);
  }
  void Result(double t, const std::string& id, const std::string& status) {
    idl::PlanResultMsg m;
    m.id(id);
    m.operator_name(id.substr(0, 3));
    m.status(status);
    m.planning_time_s(0.2);
    Add<idl::PlanResultMsgPubSubType>(t, dds::kPlanResultsTopic, m);
  }
  void State(double t, const std::string& mode, double latency_ms) {
    idl::RobotStateMsg m;
    m.robot("chimp");
    m.mode(mode);
    m.tcp_pose().orientation().w(1);
    m.stamp_ns(start_ + static_cast<std::int64_t>((t - latency_ms * 1e-3) * kS));
    Add<idl::RobotStateMsgPubSubType>(t, dds::kRobotStateTopic, m);
  }
  idl::ExecutorEventMsg Event(double t, const std::string& type, double delay_ms = 0) {
    idl::ExecutorEventMsg e;
    e.stamp_ns(start_ + static_cast<std::int64_t>(t * kS));
    e.type(type);
    e.segment("ana-1/0");
    e.delay_ms(delay_ms);
    return e;
  }
  void Status(double t, std::uint64_t count, std::vector<idl::ExecutorEventMsg> events) {
    idl::ExecutorStatusMsg m;
    m.robot("chimp");
    m.event_count(count);
    m.recent_events(std::move(events));
    Add<idl::ExecutorStatusMsgPubSubType>(t, dds::kExecutorStatusTopic, m);
  }

  // Valve lives from 1 s to the end, edited at 3 s by ana, who said she was
  // editing it from 2 s to 4 s; Box lives from 2.5 s to 6 s; two plans; the
  // robot in Trj, then Tel from 8 s; a segment starting at 5.6 s.
  void MakeKnownRecording() {
    out_ = std::make_unique<RecordingWriter>(path_, 5);
    start_ = out_->start_unix_ns();
    State(0.5, "Trj", 4);
    Fixture(1, "Valve", 1);
    Activity(2, "editing", "Valve");
    Fixture(2.5, "Box", 1);
    Fixture(3, "Valve", 2);
    Fixture(3.1, "Valve", 2);  // the same version, heard again
    Activity(4, "idle", "");
    Request(5, "ana-1");
    Result(5.5, "ana-1", "success");
    Status(6, 2, {Event(5.6, "segment_started"), Event(5.7, "command", 12)});
    Fixture(6, "Box", 2, /*deleted=*/true);
    Status(6.5, 3,
           {Event(5.6, "segment_started"), Event(5.7, "command", 12), Event(6.4, "segment_ended")});
    Request(7, "ben-1");
    Result(7.2, "ben-1", "unreachable");
    State(8, "Tel", 6);
    State(9, "Tel", 5);
    out_->Commit();
    out_.reset();
  }

  fs::path dir_;
  std::string path_;
  std::unique_ptr<RecordingWriter> out_;
  std::int64_t start_ = 0;
};

TEST_F(TimelineAnalysisTest, KnownRecordingGivesItsTimeline) {
  const RecordingReader recording(path_);
  const RunAnalysis run = AnalyzeRecording(recording);
  const pictures::TimelineModel& m = run.timeline;
  EXPECT_DOUBLE_EQ(m.end_s, 9);
  ASSERT_EQ(m.fixtures.size(), 2u);
  EXPECT_EQ(m.fixtures[0].name, "Valve");
  EXPECT_DOUBLE_EQ(m.fixtures[0].life.begin_s, 1);
  EXPECT_DOUBLE_EQ(m.fixtures[0].life.end_s, 9);
  EXPECT_EQ(m.fixtures[0].edits_s, std::vector<double>{3});
  ASSERT_EQ(m.fixtures[0].editing.size(), 1u);
  EXPECT_DOUBLE_EQ(m.fixtures[0].editing[0].begin_s, 2);
  EXPECT_DOUBLE_EQ(m.fixtures[0].editing[0].end_s, 4);
  EXPECT_EQ(m.fixtures[1].name, "Box");
  EXPECT_DOUBLE_EQ(m.fixtures[1].life.begin_s, 2.5);
  EXPECT_DOUBLE_EQ(m.fixtures[1].life.end_s, 6);
  EXPECT_TRUE(m.fixtures[1].edits_s.empty());

  ASSERT_EQ(m.plans.size(), 2u);
  EXPECT_EQ(m.plans[0].id, "ana-1");
  EXPECT_DOUBLE_EQ(m.plans[0].span.begin_s, 5);
  EXPECT_DOUBLE_EQ(m.plans[0].span.end_s, 5.5);
  EXPECT_EQ(m.plans[0].status, "success");
  EXPECT_EQ(m.plans[1].status, "unreachable");

  ASSERT_EQ(m.rx.size(), 3u);
  EXPECT_NEAR(m.rx[0].ms, 4, 1e-6);
  EXPECT_NEAR(m.rx[1].ms, 6, 1e-6);
  ASSERT_EQ(m.tx.size(), 1u);
  EXPECT_NEAR(m.tx[0].t_s, 5.7, 1e-9);
  EXPECT_DOUBLE_EQ(m.tx[0].ms, 12);

  ASSERT_EQ(m.modes.size(), 2u);
  EXPECT_EQ(m.modes[0].mode, "Trj");
  EXPECT_DOUBLE_EQ(m.modes[0].span.begin_s, 0.5);
  EXPECT_DOUBLE_EQ(m.modes[0].span.end_s, 8);
  EXPECT_EQ(m.modes[1].mode, "Tel");
  EXPECT_DOUBLE_EQ(m.modes[1].span.end_s, 9);
  ASSERT_EQ(m.segment_starts_s.size(), 1u);  // the event heard twice counts once
  EXPECT_NEAR(m.segment_starts_s[0], 5.6, 1e-9);
  EXPECT_TRUE(m.points.empty());
  EXPECT_EQ(run.undecoded, 0);

  EXPECT_EQ(run.plans, 2);
  EXPECT_EQ(run.segments, 1);
  // On the critical path: fixturing while ana edited (2 s), the segment (0.8 s), planning.
  using mission::Activity;
  EXPECT_NEAR(run.breakdown.seconds[static_cast<int>(Activity::kFixturing)], 2, 1e-6);
  EXPECT_NEAR(run.breakdown.seconds[static_cast<int>(Activity::kTrajExec)], 0.8, 1e-6);
  EXPECT_NEAR(run.breakdown.seconds[static_cast<int>(Activity::kPlanning)], 0.4, 1e-6);
}

// The check: the pixel columns of Box's row are in its colour exactly
// from 2.5 s to 6 s.
TEST_F(TimelineAnalysisTest, FixtureRowOfTheKnownRecordingIsColouredDuringItsLifetime) {
  const RecordingReader recording(path_);
  const RunAnalysis run = AnalyzeRecording(recording);
  const std::string png = (dir_ / "known.png").string();
  pictures::DrawTimeline(run.timeline, png);
  const pictures::TimelineLayout l(run.timeline);
  const test::PngPixels pixels(png);
  const pictures::Rgb box = pictures::FixtureColour(1);
  const std::uint32_t colour = test::Packed(box.r, box.g, box.b);
  const int y = static_cast<int>(l.FixtureTop(1) + 2);
  for (int x = static_cast<int>(l.x0()); x <= static_cast<int>(l.x1()); ++x) {
    if (x > l.X(2.5) + 1 && x < l.X(6) - 1) {
      EXPECT_PRED2(test::SameColour, pixels.At(x, y), colour) << "x=" << x;
    }
    if (x < l.X(2.5) - 1 || x > l.X(6) + 1) {
      EXPECT_FALSE(test::SameColour(pixels.At(x, y), colour)) << "x=" << x;
    }
  }
}

}  // namespace
}  // namespace jig::recorder
