// The guide: clue forces, activation and its blending, snapping, command
// fixtures, the fixture set swapped while it runs, and bad input.

#include <gtest/gtest.h>
#include <jig/guidance/guide.h>
#include <support/expect_throw_message.h>
#include <support/kind_test_util.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

// Counts the allocations of the thread that asks (to check Tick makes none).
namespace {
thread_local bool g_counting = false;
thread_local long g_allocations = 0;
}  // namespace
void* operator new(std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace jig::guidance {
namespace {

using core::Pose;
using core::test::MakeFixture;

core::Pose At(double x, double y, double z) { return Pose::FromXyzRpy(x, y, z, 0, 0, 0); }

std::shared_ptr<const FieldSet> SetOf(const std::vector<core::Fixture>& fixtures) {
  core::FixtureMap map;
  for (const auto& f : fixtures) map[f.name] = f;
  return FieldSet::Compile(map);
}

TEST(GuideTest, CompilesOnlyTheKindsThatGuide) {
  core::FixtureMap map;
  map["P"] = MakeFixture("Point", "P");
  map["B"] = MakeFixture("Box", "B");
  core::Fixture riding = MakeFixture("Line", "L");
  riding.parent = core::FrameRef::Link("hand");
  map["L"] = riding;
  std::vector<std::string> skipped;
  const auto set = FieldSet::Compile(map, nullptr, &skipped);
  ASSERT_EQ(set->size(), 1u);
  EXPECT_EQ(set->fixtures()[0].name, "P");
  EXPECT_EQ(set->fixtures()[0].pairing, Pairing::kPointPoint);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].rfind("L: ", 0), 0u) << skipped[0];
  EXPECT_EQ(set->Find("P"), 0);
  EXPECT_EQ(set->Find("Q"), -1);
}

TEST(GuideTest, ThePairingsOfEachKind) {
  const auto set =
      SetOf({MakeFixture("Point", "A"), MakeFixture("Line", "B"), MakeFixture("Path", "C"),
             MakeFixture("Surface", "D"), MakeFixture("Surface", "E", {{"mode", "repulsive"}}),
             MakeFixture("ClosestSurface", "F", {{"size_z", "0.1"}})});
  const auto pairing = [&](const char* n) { return set->fixtures()[set->Find(n)].pairing; };
  EXPECT_EQ(pairing("A"), Pairing::kPointPoint);
  EXPECT_EQ(pairing("B"), Pairing::kPointLine);
  EXPECT_EQ(pairing("C"), Pairing::kPointPath);
  EXPECT_EQ(pairing("D"), Pairing::kSurfaceSurface);
  EXPECT_EQ(pairing("E"), Pairing::kPointSurface);
  EXPECT_EQ(pairing("F"), Pairing::kClosestSurfaceSurface);
  EXPECT_STREQ(PairingName(pairing("F")), "closest-surface-surface");
}

TEST(GuideTest, AttractiveClueIsWTimesKTimesTheOffset) {
  Guide guide;
  guide.Publish(SetOf({MakeFixture("Point", "P", {{"k", "100"}}, At(0.1, 0, 0))}));
  guide.Tick(At(0.1, 0, 0.01), 0, 0);  // starts the activation ramp
  const GuideOutput& out = guide.Tick(At(0.1, 0, 0.01), 1, 1.0);
  ASSERT_EQ(out.active_count, 1u);
  EXPECT_EQ(out.nearest, 0);
  EXPECT_NEAR(out.nearest_distance, 0.01, 1e-12);
  // W(0.01) = 0.5, k = 100 N/m, offset 1 cm down: 0.5 N down.
  EXPECT_TRUE(out.force.isApprox(Eigen::Vector3d(0, 0, -0.5), 1e-9)) << out.force.transpose();
  // Beyond the activation distance (5 cm), nothing.
  const GuideOutput& far = guide.Tick(At(0.1, 0, 0.06), 1, 1.001);
  EXPECT_EQ(far.active_count, 0u);
  EXPECT_EQ(far.force.norm(), 0);
}

TEST(GuideTest, SeveralActiveFixturesAreSummed) {
  Guide guide;
  guide.Publish(SetOf(
      {MakeFixture("Point", "A", {}, At(0, 0, 0)), MakeFixture("Point", "B", {}, At(0.02, 0, 0))}));
  guide.Tick(At(0.01, 0, 0.01), 0, 0);
  const GuideOutput& out = guide.Tick(At(0.01, 0, 0.01), 1, 1);
  EXPECT_EQ(out.active_count, 2u);
  const double d = std::sqrt(2e-4);
  const double f = 200 * Weight(d, 1e4, 2);
  EXPECT_TRUE(out.force.isApprox(Eigen::Vector3d(0, 0, -2 * 0.01 * f), 1e-9));
}

// Largest change of the clue between consecutive 1 ms ticks.
struct Steps {
  double max = 0;
  double sum = 0;
};

TEST(GuideTest, TheClueComesInAndOutContinuouslyAcrossTheActivationDistance) {
  for (const char* mode : {"attractive", "repulsive"}) {
    Guide guide;
    guide.Publish(SetOf({MakeFixture("Point", "P", {{"mode", mode}, {"k", "500"}})}));
    // At 5 cm/s from 8 cm out to 1 cm and back: in and out of the 5 cm activation.
    Eigen::Vector3d last = Eigen::Vector3d::Zero();
    double max_step = 0, max_force = 0;
    double t = 0;
    guide.Tick(At(0.08, 0, 0), 0, t);
    for (int i = 0; i < 2800; ++i) {
      t += 1e-3;
      const double x = i < 1400 ? 0.08 - 5e-5 * i : 0.01 + 5e-5 * (i - 1400);
      const GuideOutput& out = guide.Tick(At(x, 0, 0), 0.05, t);
      max_step = std::max(max_step, (out.force - last).norm());
      max_force = std::max(max_force, out.force.norm());
      last = out.force;
    }
    EXPECT_GT(max_force, 0.5) << mode;
    // No step larger than a few times what moving 0.05 mm changes anyway (k * 5e-5 = 0.025 N).
    EXPECT_LT(max_step, 0.03) << mode << ": max step " << max_step;
  }
}

TEST(GuideTest, AToolOrContextConditionRampsTheClueInAndOut) {
  Guide guide;
  guide.Publish(SetOf(
      {MakeFixture("Point", "P", {{"tool", "impact_wrench"}, {"context", "hole_has_bolt"}})}));
  const Pose hand = At(0.01, 0, 0);
  double t = 0;
  EXPECT_EQ(guide.Tick(hand, 0, t).active_count, 0u);
  guide.SetConditions(Conditions::ForTool("impact_wrench"));
  t += 0.5;
  EXPECT_EQ(guide.Tick(hand, 0, t).active_count, 0u) << "the context does not hold yet";
  Conditions c = Conditions::ForTool("impact_wrench");
  c.SetFact("hole_has_bolt", true);
  guide.SetConditions(c);
  // Ramped in over blend_time_s (0.3 s) by a smoothstep: no tick changes it by more than
  // 1.5 ms / 0.3 s of its full value, and the first and last ticks of the ramp by far less.
  const double full = 200 * Weight(0.01, 1e4, 2) * 0.01;
  const double t_blend = guide.options().blend_time_s;
  EXPECT_EQ(t_blend, 0.3);
  double last = 0, max_step = 0, first_step = -1;
  for (int i = 0; i < 600; ++i) {
    t += 1e-3;
    const double f = guide.Tick(hand, 0, t).force.norm();
    if (i == 0) first_step = f;
    max_step = std::max(max_step, std::abs(f - last));
    last = f;
  }
  EXPECT_NEAR(last, full, 1e-9);
  EXPECT_LE(max_step, full * 1.5e-3 / t_blend + 1e-9);
  EXPECT_GT(max_step, full * 1.4e-3 / t_blend);
  EXPECT_LT(first_step, 0.05 * max_step) << "a smoothstep starts flat";
  // The wrong tool: out again, as smoothly.
  guide.SetConditions(Conditions::ForTool("drill"));
  max_step = 0;
  for (int i = 0; i < 600; ++i) {
    t += 1e-3;
    const double f = guide.Tick(hand, 0, t).force.norm();
    max_step = std::max(max_step, std::abs(f - last));
    last = f;
  }
  EXPECT_EQ(last, 0);
  EXPECT_LE(max_step, full * 1.5e-3 / t_blend + 1e-9);
}

TEST(GuideTest, ANegatedContextActsWhileTheFactDoesNotHold) {
  Guide guide;
  guide.Publish(SetOf({MakeFixture("Point", "P", {{"context", "!hole_has_bolt"}})}));
  guide.Tick(At(0.01, 0, 0), 0, 0);
  EXPECT_EQ(guide.Tick(At(0.01, 0, 0), 0, 1).active_count, 1u);
  Conditions c;
  c.SetFact("hole_has_bolt", true);
  guide.SetConditions(c);
  EXPECT_EQ(guide.Tick(At(0.01, 0, 0), 0, 2).active_count, 0u);
}

TEST(GuideTest, SnapsARestingHandAndReleasesItWhenItMovesAway) {
  Guide guide;
  guide.Publish(SetOf({MakeFixture("Point", "P", {}, At(0.5, 0.2, 0.3))}));
  double t = 0;
  guide.Tick(At(0.5, 0.2, 0.33), 0, t);
  t += 1;
  // 3 mm off but moving fast: not yet.
  EXPECT_EQ(guide.Tick(At(0.503, 0.2, 0.3), 0.2, t).snapped, -1);
  // Resting 3 mm off: the command is exactly the point.
  t += 0.001;
  const GuideOutput& snapped = guide.Tick(At(0.503, 0.2, 0.3), 0.001, t);
  EXPECT_EQ(snapped.snapped, 0);
  EXPECT_EQ(snapped.commanded.position, Eigen::Vector3d(0.5, 0.2, 0.3));
  EXPECT_EQ(snapped.hand.position, Eigen::Vector3d(0.503, 0.2, 0.3));
  // Tremor and small drift (up to twice the snap distance) do not flow through.
  for (double dx : {0.001, -0.004, 0.0095}) {
    t += 0.001;
    const GuideOutput& out = guide.Tick(At(0.5 + dx, 0.2, 0.3), 0.05, t);
    EXPECT_EQ(out.snapped, 0) << dx;
    EXPECT_EQ(out.commanded.position, Eigen::Vector3d(0.5, 0.2, 0.3));
  }
  // Deliberately away: released, the command follows the hand again.
  t += 0.001;
  const GuideOutput& released = guide.Tick(At(0.5105, 0.2, 0.3), 0.05, t);
  EXPECT_EQ(released.snapped, -1);
  EXPECT_EQ(released.commanded.position, Eigen::Vector3d(0.5105, 0.2, 0.3));
}

TEST(GuideTest, SnappingOntoASurfaceLaysTheToolFlatOnIt) {
  Guide guide;
  guide.Publish(SetOf({MakeFixture("Surface", "S")}));
  guide.Tick(Pose::FromXyzRpy(0.02, 0.01, 0.004, 0.1, 0, 0), 0, 0);
  const GuideOutput& out = guide.Tick(Pose::FromXyzRpy(0.02, 0.01, 0.004, 0.1, 0, 0), 0, 1);
  EXPECT_EQ(out.snapped, 0);
  EXPECT_TRUE(out.commanded.position.isApprox(Eigen::Vector3d(0.02, 0.01, 0), 1e-12));
  EXPECT_TRUE((out.commanded.orientation * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // The tilted tool felt the orientation clue turning it back.
  EXPECT_LT(out.torque.x(), 0);
}

TEST(GuideTest, ACommandFixtureFiresOncePerPress) {
  Guide guide;
  guide.Publish(SetOf({MakeFixture("Surface", "Button",
                                   {{"mode", "command"},
                                    {"action", "wrench on"},
                                    {"size_x", "0.05"},
                                    {"size_y", "0.05"},
                                    {"travel", "0.01"}})}));
  int fired = 0;
  double t = 0;
  double last_fire = -1;
  double force_at_travel = 0, force_past_detent = 0;
  const auto tick = [&](double z) {
    t += 1e-3;
    const GuideOutput& out = guide.Tick(At(0, 0, z), 0.02, t);
    for (std::size_t i = 0; i < out.fired_count; ++i) {
      ++fired;
      last_fire = out.fired[i].time_s;
      EXPECT_EQ(out.set->fixtures()[out.fired[i].fixture].action, "wrench on");
    }
    return out.force.z();
  };
  tick(0.03);
  for (int i = 0; i < 300; ++i) tick(0.03);  // fully active
  // Press down through the surface with a tremor of 1 mm, and hold 6 mm deep.
  for (int i = 0; i <= 360; ++i) tick(0.03 - 1e-4 * i + 0.001 * std::sin(i * 0.6));
  EXPECT_EQ(fired, 1);
  EXPECT_GT(last_fire, 0);
  for (int i = 0; i < 200; ++i) tick(-0.006 + 0.001 * std::sin(i * 0.6));
  EXPECT_EQ(fired, 1) << "holding the button down fires nothing more";
  force_at_travel = tick(-0.01);
  force_past_detent = tick(-0.012);
  // The button pushes back (k * depth), and the detent below its travel much harder.
  EXPECT_NEAR(force_at_travel, 200 * 0.01, 1e-9);
  EXPECT_NEAR(force_past_detent, 200 * 0.012 + 2000 * 0.002, 1e-9);
  // Lifted above the re-arm height (half the travel) and pressed again: once more.
  for (int i = 0; i < 100; ++i) tick(0.008);
  for (int i = 0; i < 100; ++i) tick(-0.004);
  EXPECT_EQ(fired, 2);
}

TEST(GuideTest, ARepulsiveSurfaceKeepsTheToolOut) {
  Guide guide;
  guide.Publish(SetOf({MakeFixture("ClosestSurface", "BoxTop",
                                   {{"mode", "repulsive"}, {"size_z", "0.2"}, {"k", "300"}})}));
  guide.Tick(At(0, 0, 0.01), 0, 0);
  const GuideOutput& above = guide.Tick(At(0, 0, 0.01), 0, 1);
  EXPECT_TRUE(above.force.isApprox(Eigen::Vector3d(0, 0, 300 * 0.04), 1e-9));
  const GuideOutput& inside = guide.Tick(At(0, 0, -0.01), 0, 1.001);
  EXPECT_TRUE(inside.force.isApprox(Eigen::Vector3d(0, 0, 300 * 0.06), 1e-9));
  EXPECT_EQ(inside.snapped, -1);
}

TEST(GuideTest, ASwappedSetKeepsTheStateOfFixturesItKeeps) {
  Guide guide;
  const auto a = MakeFixture("Point", "B");
  guide.Publish(SetOf({a}));
  guide.Tick(At(0.003, 0, 0), 0, 0);
  EXPECT_EQ(guide.Tick(At(0.003, 0, 0), 0, 1).snapped, 0);
  // A new fixture beside it: B stays fully active and snapped (now index 1).
  guide.Publish(SetOf({a, MakeFixture("Point", "A", {}, At(0.3, 0, 0))}));
  const GuideOutput& out = guide.Tick(At(0.003, 0, 0), 0, 1.001);
  EXPECT_EQ(out.set->size(), 2u);
  EXPECT_EQ(out.snapped, 1);
  EXPECT_EQ(out.set->Find("B"), 1);
  EXPECT_EQ(out.commanded.position, Eigen::Vector3d::Zero());
  EXPECT_EQ(guide.set().get(), out.set);
}

TEST(GuideTest, TickNeitherAllocatesNorFreesAlsoAcrossASwap) {
  Guide guide;
  std::vector<core::Fixture> fixtures;
  for (int i = 0; i < 50; ++i) {
    fixtures.push_back(MakeFixture(
        i % 2 ? "Path" : "ClosestSurface", "F" + std::to_string(i),
        {{"mode", i % 3 == 0 ? "command" : "attractive"}, {"action", "go"}}, At(0.001 * i, 0, 0)));
  }
  guide.Publish(SetOf(fixtures));
  guide.Tick(At(0, 0, 0.01), 0, 0);
  fixtures.pop_back();
  const auto next = SetOf(fixtures);
  g_allocations = 0;
  g_counting = true;
  double t = 0;
  for (int i = 0; i < 2000; ++i) {
    t += 1e-3;
    guide.Tick(At(0.01 * std::sin(i * 0.01), 0, 0.01 * std::cos(i * 0.02)), 0.01, t);
    if (i == 1000) {
      g_counting = false;
      guide.Publish(next);  // allocates, outside the loop's thread budget
      g_counting = true;
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(guide.set()->size(), 49u);
}

TEST(GuideTest, OnAnArcTheToolIsTurnedOntoThePathKindsFrame) {
  // A line, then a half circle, in a tilted fixture frame.
  const Pose pose = Pose::FromXyzRpy(0.05, 0.02, 0.1, 0.3, -0.2, 0.4);
  const core::Fixture f = MakeFixture(
      "Path", "P", {{"points", "0 0 0; 0.1 0 0; 0.2 0.1 0; 0.1 0.2 0"}, {"arcs", "2"}}, pose);
  // The reference: the kind's own constraint on the arc, brute-forced over its angle.
  const auto constraints = core::test::ConstraintsOf(f, pose);
  const core::Tsr* arc = nullptr;
  for (const auto& c : constraints) {
    if (c.name == "on_segment1") arc = &c.tsr;
  }
  ASSERT_NE(arc, nullptr);
  const auto set = SetOf({f});
  const Feature& feature = set->fixtures()[0].feature;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  int on_arc = 0;
  for (int i = 0; i < 200; ++i) {
    // Queries around the arc, some beyond its ends.
    const double angle = -0.5 + (M_PI + 1.0) * i / 200.0;
    const Eigen::Vector3d p =
        pose.ToIsometry() * Eigen::Vector3d(0.1 + 0.1 * std::sin(angle) + u(rng),
                                            0.1 - 0.1 * std::cos(angle) + u(rng), u(rng));
    const Closest c = ClosestOn(feature, p);
    ASSERT_GE(c.piece, 0);
    if (!feature.pieces[static_cast<std::size_t>(c.piece)].arc) continue;
    core::Pose best;
    double best_d = 1e9;
    for (int k = 0; k <= 20000; ++k) {
      Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
      w[5] = arc->bounds(5, 1) * k / 20000.0;
      const core::Pose on = arc->PoseAt(w);
      if ((on.position - p).norm() < best_d) {
        best_d = (on.position - p).norm();
        best = on;
      }
    }
    EXPECT_NEAR(best_d, c.distance, 1e-4) << p.transpose();
    ++on_arc;
    const Eigen::Matrix3d frame =
        ArcFrame(feature.pieces[static_cast<std::size_t>(c.piece)], c.point);
    EXPECT_LT((frame - best.orientation.toRotationMatrix()).norm(), 1e-3) << p.transpose();
    EXPECT_TRUE(arc->Contains(core::Pose{c.point, Eigen::Quaterniond(frame)}, 1e-9));
  }
  EXPECT_GT(on_arc, 100);

  // In the guide: a torque that turns the tool onto the frame, zero on it, and a
  // snap that commands the frame as well as the point.
  Guide guide;
  guide.Publish(set);
  const Eigen::Vector3d on =
      ClosestOn(feature, pose.ToIsometry() * Eigen::Vector3d(0.2, 0.1, 0.0)).point;
  const Eigen::Matrix3d target = ArcFrame(feature.pieces[1], on);
  const Eigen::Matrix3d tilted =
      target * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto hand = [&](const Eigen::Matrix3d& r, double offset) {
    return core::Pose{on + offset * target.col(0), Eigen::Quaterniond(r)};
  };
  guide.Tick(hand(tilted, 0.01), 1, 0);
  const GuideOutput& turned = guide.Tick(hand(tilted, 0.01), 1, 1.0);
  ASSERT_EQ(turned.active_count, 1u);
  // About the tool's x, back by 0.1 rad: along -target.col(0).
  EXPECT_GT(turned.torque.normalized().dot(-target.col(0)), 1 - 1e-9) << turned.torque;
  EXPECT_GT(turned.torque.norm(), 0);
  EXPECT_LT(guide.Tick(hand(target, 0.01), 1, 1.001).torque.norm(), 1e-12);
  const GuideOutput& snapped = guide.Tick(hand(tilted, 0.002), 0, 1.002);
  EXPECT_EQ(snapped.snapped, 0);
  EXPECT_LT((snapped.commanded.position - on).norm(), 1e-12);
  EXPECT_LT((snapped.commanded.orientation.toRotationMatrix() - target).norm(), 1e-12);
}

TEST(GuideTest, RefusesBadInputNamingTheValue) {
  core::FixtureMap map;
  core::Fixture bad = MakeFixture("Point", "P");
  bad.params["k2"] = -2.0;  // as if received from a peer that did not validate
  map["P"] = bad;
  EXPECT_THROW_MESSAGE(FieldSet::Compile(map), "Point 'P': k2 must be > 0 (got -2)");
  bad.params["k2"] = 2.0;
  bad.params["k1"] = -1e4;  // 1 + k1 d^k2 = 0 at d = 1 cm
  map["P"] = bad;
  EXPECT_THROW_MESSAGE(FieldSet::Compile(map), "Point 'P': k1 must be > 0 (got -1e+04)");
  EXPECT_THROW_MESSAGE(Conditions::ForTool("hammer"),
                       "unknown tool 'hammer' (known: gripper, impact_wrench, drill, cutter, "
                       "probe)");
  Conditions c = Conditions::ForTool("drill");
  const Conditions before = c;
  EXPECT_THROW_MESSAGE(c.SetFact("has bolt", true),
                       "a fact name has letters, digits, _ . - only (got \"has bolt\")");
  EXPECT_EQ(c.facts, before.facts);
  EXPECT_EQ(c.tool, before.tool);
}

}  // namespace
}  // namespace jig::guidance
