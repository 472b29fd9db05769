#include <fmt/format.h>
#include <jig/pictures/breakdown.h>
#include <jig/pictures/timeline.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/expect_throw_message.h"
#include "support/png_pixels.h"

namespace jig::pictures {
namespace {

namespace fs = std::filesystem;
using test::Packed;
using test::PngPixels;
using test::SameColour;

class PicturesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("jig-pictures-test-" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::uint32_t Packed(const Rgb& c) { return Packed(c.r, c.g, c.b); }

TimelineModel KnownModel() {
  TimelineModel m;
  m.title = "valve";
  m.end_s = 100;
  m.fixtures = {{"Valve", {20, 60}, {}, {}}, {"Handle", {10, 100}, {50}, {{30, 40}}}};
  m.plans = {{"ana-1", {25, 31}, "success"}, {"ben-1", {70, 72}, "no_solution"}};
  m.rx = {{10, 5}, {50, 8}, {90, 6}};
  m.tx = {{30, 12}};
  m.modes = {{"Trj", {0, 80}}, {"Tel", {80, 100}}};
  m.segment_starts_s = {32, 45};
  m.points = {{60, 1, "lever valve"}};
  return m;
}

// The columns of a fixture's row are in its colour exactly during its lifetime
// (a pixel of anti-aliasing aside at each end), and nowhere else.
TEST_F(PicturesTest, FixtureRowIsColouredExactlyDuringItsLifetime) {
  const TimelineModel m = KnownModel();
  const std::string png = Path("t.png");
  DrawTimeline(m, png);
  const TimelineLayout l(m);
  const PngPixels pixels(png);
  ASSERT_EQ(pixels.width(), l.width());
  ASSERT_EQ(pixels.height(), l.height());
  const int y = static_cast<int>(l.FixtureTop(0) + 2);
  const std::uint32_t colour = Packed(FixtureColour(0));
  int coloured = 0;
  for (int x = static_cast<int>(l.x0()); x <= static_cast<int>(l.x1()); ++x) {
    const bool inside = x > l.X(20) + 1 && x < l.X(60) - 1;
    const bool outside = x < l.X(20) - 1 || x > l.X(60) + 1;
    if (inside) EXPECT_PRED2(SameColour, pixels.At(x, y), colour) << "x=" << x;
    if (outside) EXPECT_FALSE(SameColour(pixels.At(x, y), colour)) << "x=" << x;
    coloured += SameColour(pixels.At(x, y), colour);
  }
  EXPECT_NEAR(coloured, l.X(60) - l.X(20), 2);
}

// Editing is shaded darker on the lower third of the row, an edit is a black
// tick, plans are coloured by status and the mode band by mode.
TEST_F(PicturesTest, EditingPlansAndModesAreDrawnWhereTheyHappened) {
  const TimelineModel m = KnownModel();
  const std::string png = Path("t.png");
  DrawTimeline(m, png);
  const TimelineLayout l(m);
  const PngPixels pixels(png);
  const Rgb handle = FixtureColour(1);
  const int lower = static_cast<int>(l.FixtureBottom(1) - 2);
  const int upper = static_cast<int>(l.FixtureTop(1) + 2);
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(35)), lower),
               Packed(handle.r * 0.55, handle.g * 0.55, handle.b * 0.55));
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(35)), upper), Packed(handle));
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(20)), lower), Packed(handle));
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(50)), upper), 0x000000u);

  const double plan_mid = (l.PlansTop() + l.PlansBottom()) / 2;
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(28)), static_cast<int>(plan_mid)),
               Packed(PlanStatusColour("success")));
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(71)), static_cast<int>(plan_mid)),
               Packed(PlanStatusColour("no_solution")));
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(55)), static_cast<int>(plan_mid)),
               0xFFFFFFu);

  const int mode_y = static_cast<int>(l.ModesTop() + 6);
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(60)), mode_y), Packed(ModeColour("Trj")));
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(90)), mode_y), Packed(ModeColour("Tel")));
  // A segment's tick rises above the band.
  EXPECT_PRED2(SameColour, pixels.At(static_cast<int>(l.X(45)), static_cast<int>(l.ModesTop() - 2)),
               0x000000u);
}

TEST_F(PicturesTest, OverlappingPlansGoOnRowsOfTheirOwn) {
  TimelineModel m = KnownModel();
  m.plans = {{"a", {10, 30}, "success"}, {"b", {20, 40}, "success"}, {"c", {35, 50}, "success"}};
  const TimelineLayout l(m);
  EXPECT_EQ(l.plan_rows(), 2);
  EXPECT_EQ(l.PlanRow(0), 0);
  EXPECT_EQ(l.PlanRow(1), 1);
  EXPECT_EQ(l.PlanRow(2), 0);
}

TEST_F(PicturesTest, SvgHoldsTheSameShapes) {
  const std::string svg = Path("t.svg");
  DrawTimeline(KnownModel(), svg);
  std::ifstream in(svg);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  EXPECT_NE(s.find("<svg"), std::string::npos);
  // Cairo writes fills as percentages: the success green of the plans is there.
  const Rgb g = PlanStatusColour("success");
  EXPECT_NE(s.find(fmt::format("rgb({:g}%,{:g}%,{:g}%)", std::round(g.r * 1000) / 10,
                               std::round(g.g * 1000) / 10, std::round(g.b * 1000) / 10)),
            std::string::npos)
      << s.substr(0, 2000);
}

TEST_F(PicturesTest, OtherFileNamesAreRefused) {
  EXPECT_THROW_MESSAGE(DrawTimeline(KnownModel(), Path("t.jpg")),
                       Path("t.jpg") + ": the picture must be .png or .svg");
  EXPECT_FALSE(fs::exists(Path("t.jpg")));
  EXPECT_THROW_MESSAGE(DrawBreakdown({}, Path("b.png")), "no runs to draw");
}

// Each bar is its task's 100 %, stacked bottom up in the paper's order.
TEST_F(PicturesTest, BreakdownBarsStackEachActivitysShare) {
  std::vector<BreakdownBar> bars(2);
  bars[0].label = "valve";
  bars[0].breakdown.task_s = 100;
  bars[0].breakdown.seconds[static_cast<int>(mission::Activity::kTrajExec)] = 50;
  bars[0].breakdown.seconds[static_cast<int>(mission::Activity::kPlanning)] = 25;
  bars[0].breakdown.seconds[static_cast<int>(mission::Activity::kOther)] = 25;
  bars[1].label = "door";
  bars[1].breakdown.task_s = 40;
  bars[1].breakdown.seconds[static_cast<int>(mission::Activity::kFixturing)] = 40;
  const std::string png = Path("b.png");
  DrawBreakdown(bars, png);
  const BreakdownLayout l(bars);
  const PngPixels pixels(png);
  using mission::Activity;
  EXPECT_DOUBLE_EQ(l.PartBottom(bars, 0, Activity::kTrajExec),
                   BreakdownLayout::kTop + BreakdownLayout::kBarHeight);
  EXPECT_DOUBLE_EQ(l.PartTop(bars, 0, Activity::kTrajExec),
                   BreakdownLayout::kTop + BreakdownLayout::kBarHeight / 2);
  const auto colour_at = [&](int bar, double share_from_bottom) {
    const int x = static_cast<int>((l.BarLeft(bar) + l.BarRight(bar)) / 2);
    const double y = BreakdownLayout::kTop + BreakdownLayout::kBarHeight * (1 - share_from_bottom);
    return pixels.At(x, static_cast<int>(y));
  };
  const auto packed = [](Activity a) {
    const ActivityRgb c = ActivityColour(a);
    return Packed(c.r, c.g, c.b);
  };
  EXPECT_PRED2(SameColour, colour_at(0, 0.25), packed(Activity::kTrajExec));
  EXPECT_PRED2(SameColour, colour_at(0, 0.6), packed(Activity::kPlanning));
  EXPECT_PRED2(SameColour, colour_at(0, 0.9), packed(Activity::kOther));
  EXPECT_PRED2(SameColour, colour_at(1, 0.1), packed(Activity::kFixturing));
  EXPECT_PRED2(SameColour, colour_at(1, 0.9), packed(Activity::kFixturing));
}

}  // namespace
}  // namespace jig::pictures
