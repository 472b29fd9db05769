#include <gtest/gtest.h>
#include <jig/teleprog/segmenter.h>

#include <cmath>

namespace jig::teleprog {
namespace {

// A recorded hand: samples every 10 ms along straight pieces.
class Recording {
 public:
  Recording() {
    labels.SetFixture("Hole1", Eigen::Isometry3d(Eigen::Translation3d(0.85, -0.15, 0.3)));
  }
  std::vector<Segment> MoveTo(const Eigen::Vector3d& to, double speed, bool contact = false) {
    std::vector<Segment> out;
    const Eigen::Vector3d from = s.position;
    const int n = static_cast<int>(std::lround((to - from).norm() / speed / dt));
    for (int i = 1; i <= n; ++i) {
      s.position = from + (to - from) * (static_cast<double>(i) / n);
      s.contact = contact && i == n;
      Add(&out);
    }
    return out;
  }
  std::vector<Segment> Hold(double seconds) {
    std::vector<Segment> out;
    for (double t = 0; t < seconds; t += dt) Add(&out);
    return out;
  }
  void Add(std::vector<Segment>* out) {
    s.t_s += dt;
    for (auto& seg : segmenter.Add(s)) out->push_back(seg);
  }
  LabelTable labels;
  std::uint32_t next = 1;
  Segmenter segmenter{&labels, [this] { return next++; }};
  HandSample s;
  double dt = 0.01;
};

TEST(SegmenterTest, FreeMotionIsCutIntoHalfSecondMovesRelativeToTheNearestLabel) {
  Recording r;
  r.s.position = {0.5, 0, 0.6};
  r.segmenter.Start(r.s);
  auto out = r.MoveTo({0.85, -0.15, 0.4}, 0.1);  // about 4 s
  auto rest = r.Hold(0.1);
  out.insert(out.end(), rest.begin(), rest.end());
  ASSERT_GE(out.size(), 7u);
  ASSERT_LE(out.size(), 9u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].command.type, CommandType::kMoveTo);
    EXPECT_EQ(out[i].command.id, i + 1);
    EXPECT_LE(out[i].command.expect.duration_s, 0.51);
    EXPECT_EQ(out[i].command.expect.contact, Expectations::Contact::kNone);
  }
  // The last moves end near Hole1 and are given relative to it.
  const Command& last = out.back().command;
  EXPECT_EQ(last.frame, LabelRef::Fixture("Hole1"));
  EXPECT_NEAR((last.target - Eigen::Vector3d(0, 0, 0.1)).norm(), 0, 1e-9);
  EXPECT_NEAR(last.expect.force[2].max, 20, 1e-12);
  EXPECT_EQ(out.front().command.frame, LabelRef::World());
}

TEST(SegmenterTest, MotionIntoContactIsOneGuardedMoveWhoseContactBecomesALabel) {
  Recording r;
  r.s.position = {0.85, -0.15, 0.4};
  r.segmenter.Start(r.s);
  // 0.1 m down at 0.1 m/s: a second, longer than a segment, yet one guarded move.
  auto out = r.MoveTo({0.85, -0.15, 0.3}, 0.1, true);
  ASSERT_EQ(out.size(), 1u);
  const Command& g = out[0].command;
  EXPECT_EQ(g.type, CommandType::kGuardedMove);
  EXPECT_EQ(g.frame, LabelRef::Fixture("Hole1"));
  EXPECT_NEAR((g.target - Eigen::Vector3d(0, 0, 0.1)).norm(), 0, 1e-9);
  EXPECT_NEAR((g.direction - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-9);
  EXPECT_NEAR(g.contact.min, 0.1 - 0.006, 1e-9);
  EXPECT_NEAR(g.contact.max, 0.1 + 0.006, 1e-9);
  EXPECT_EQ(g.expect.contact, Expectations::Contact::kMake);
  ASSERT_TRUE(r.labels.Has(LabelRef::Contact(g.id)));
  EXPECT_NEAR((r.labels.contacts().at(g.id) - Eigen::Vector3d(0.85, -0.15, 0.3)).norm(), 0, 1e-9);

  // 2 cm up, then 2 cm more: both relative to the contact, so errors do not add up.
  auto up1 = r.MoveTo({0.85, -0.15, 0.32}, 0.1);
  auto rest1 = r.Hold(0.05);
  auto up2 = r.MoveTo({0.85, -0.15, 0.34}, 0.1);
  auto rest2 = r.Hold(0.05);
  up1.insert(up1.end(), rest1.begin(), rest1.end());
  up2.insert(up2.end(), rest2.begin(), rest2.end());
  ASSERT_EQ(up1.size(), 1u);
  ASSERT_EQ(up2.size(), 1u);
  EXPECT_EQ(up1[0].command.frame, LabelRef::Contact(g.id));
  EXPECT_NEAR((up1[0].command.target - Eigen::Vector3d(0, 0, 0.02)).norm(), 0, 1e-9);
  EXPECT_EQ(up2[0].command.frame, LabelRef::Contact(g.id));
  EXPECT_NEAR((up2[0].command.target - Eigen::Vector3d(0, 0, 0.04)).norm(), 0, 1e-9);
}

TEST(SegmenterTest, ToolRunIsOneCommandWithItsDurationAndFactChanges) {
  Recording r;
  r.s.position = {0.85, -0.15, 0.35};
  r.s.facts = {"Hole1_has_bolt"};
  r.segmenter.Start(r.s);
  auto out = r.MoveTo({0.85, -0.15, 0.3}, 0.1, true);
  ASSERT_EQ(out.size(), 1u);
  auto rest = r.Hold(3.0);  // waiting in contact makes no command
  EXPECT_TRUE(rest.empty());
  r.s.tool_on = true;
  std::vector<Segment> run;
  // The bolt backs out: the tool rises 2 cm while the wrench runs.
  for (double t = 0; t < 1.7; t += r.dt) {
    r.s.position.z() = 0.3 + 0.02 * t / 1.7;
    r.Add(&run);
  }
  EXPECT_TRUE(run.empty());
  r.s.tool_on = false;
  r.s.facts = {"socket_has_bolt"};
  r.Add(&run);
  ASSERT_EQ(run.size(), 1u);
  const Segment& tool = run[0];
  EXPECT_EQ(tool.command.type, CommandType::kToolOn);
  EXPECT_NEAR(tool.command.expect.duration_s, 1.71, 0.011);
  EXPECT_EQ(tool.command.frame, LabelRef::Contact(out[0].command.id));
  EXPECT_EQ(tool.command.expect.contact, Expectations::Contact::kKeep);
  ASSERT_EQ(tool.changes.size(), 2u);
  EXPECT_EQ(tool.changes[0], std::make_pair(std::string("socket_has_bolt"), true));
  EXPECT_EQ(tool.changes[1], std::make_pair(std::string("Hole1_has_bolt"), false));
}

TEST(SegmenterTest, GripperChangesBecomeCommandsWithTheModelsWidth) {
  Recording r;
  r.s.position = {0.85, -0.15, 0.4};
  r.segmenter.Start(r.s);
  r.s.gripper_closed = true;
  r.s.gripper_width = 0.035;
  std::vector<Segment> out;
  r.Add(&out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].command.type, CommandType::kCloseGripper);
  EXPECT_NEAR(out[0].command.expect.gripper.min, 0.03, 1e-12);
  EXPECT_NEAR(out[0].command.expect.gripper.max, 0.04, 1e-12);
}

TEST(SegmenterTest, SlidingInContactKeepsTheContactExpectation) {
  Recording r;
  r.s.position = {0.85, -0.15, 0.32};
  r.segmenter.Start(r.s);
  r.MoveTo({0.85, -0.15, 0.3}, 0.1, true);
  r.s.contact = true;
  std::vector<Segment> out;
  const Eigen::Vector3d from = r.s.position;
  for (double t = r.dt; t <= 1.0 + 1e-9; t += r.dt) {
    r.s.position = from + Eigen::Vector3d(0.05 * t, 0, 0);
    r.Add(&out);
  }
  auto flushed = r.segmenter.Flush();
  out.insert(out.end(), flushed.begin(), flushed.end());
  ASSERT_EQ(out.size(), 2u);  // two half-second slides
  for (const auto& seg : out) {
    EXPECT_EQ(seg.command.type, CommandType::kSlide);
    EXPECT_EQ(seg.command.expect.contact, Expectations::Contact::kKeep);
    EXPECT_EQ(seg.command.frame.kind, LabelRef::Kind::kContact);
  }
  EXPECT_NEAR(out[1].command.target.x(), 0.05, 1e-9);
}

}  // namespace
}  // namespace jig::teleprog
