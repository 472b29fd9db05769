#include <fmt/format.h>
#include <jig/pictures/breakdown.h>

#include <algorithm>
#include <stdexcept>

#include "canvas.h"

namespace jig::pictures {
namespace {

using internal::Text;
using internal::TextCentred;
using mission::Activity;
using mission::kActivities;

constexpr const char* kLabels[kActivities] = {
    "trajectory execution", "teleoperation", "driving", "planning", "comms", "fixturing", "other"};

double ShareBefore(const mission::Breakdown& b, Activity a) {
  double share = 0;
  for (int i = 0; i < static_cast<int>(a); ++i) share += b.share(static_cast<Activity>(i));
  return share;
}

}  // namespace

ActivityRgb ActivityColour(Activity a) {
  static const ActivityRgb kColours[kActivities] = {
      {0.12, 0.47, 0.71}, {1.0, 0.50, 0.05},  {0.58, 0.40, 0.74}, {0.84, 0.15, 0.16},
      {0.55, 0.34, 0.29}, {0.17, 0.63, 0.17}, {0.78, 0.78, 0.78}};
  return kColours[static_cast<int>(a)];
}

BreakdownLayout::BreakdownLayout(const std::vector<BreakdownBar>& bars) {
  const int n = static_cast<int>(bars.size());
  width_ = static_cast<int>(left_ + n * kBarWidth + std::max(n - 1, 0) * kGap + 220);
  height_ = static_cast<int>(kTop + kBarHeight + 60);
}

double BreakdownLayout::BarLeft(int i) const { return left_ + i * (kBarWidth + kGap); }
double BreakdownLayout::BarRight(int i) const { return BarLeft(i) + kBarWidth; }

// Activities stack from the bottom in the order of the paper's legend.
double BreakdownLayout::PartBottom(const std::vector<BreakdownBar>& bars, int i, Activity a) const {
  return kTop + kBarHeight * (1 - ShareBefore(bars.at(i).breakdown, a));
}

double BreakdownLayout::PartTop(const std::vector<BreakdownBar>& bars, int i, Activity a) const {
  const auto& b = bars.at(i).breakdown;
  return kTop + kBarHeight * (1 - ShareBefore(b, a) - b.share(a));
}

void DrawBreakdown(const std::vector<BreakdownBar>& bars, const std::string& path) {
  if (bars.empty()) throw std::invalid_argument("no runs to draw");
  const BreakdownLayout l(bars);
  internal::Canvas canvas(path, l.width(), l.height());
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, 8, 20, "time on the critical path, share of each task", 13);
  // The share axis.
  for (int pct = 0; pct <= 100; pct += 25) {
    const double y = BreakdownLayout::kTop + BreakdownLayout::kBarHeight * (1 - pct / 100.0);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_rectangle(cr, 50, y, l.BarRight(static_cast<int>(bars.size()) - 1) - 50, 1);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, 12, y + 4, fmt::format("{}%", pct), 10);
  }
  for (int i = 0; i < static_cast<int>(bars.size()); ++i) {
    for (int a = 0; a < kActivities; ++a) {
      const auto act = static_cast<Activity>(a);
      const double top = l.PartTop(bars, i, act), bottom = l.PartBottom(bars, i, act);
      if (bottom - top <= 0) continue;
      const ActivityRgb c = ActivityColour(act);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_rectangle(cr, l.BarLeft(i), top, BreakdownLayout::kBarWidth, bottom - top);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    const double centre = (l.BarLeft(i) + l.BarRight(i)) / 2;
    TextCentred(cr, centre, BreakdownLayout::kTop - 6,
                fmt::format("{:.0f} s", bars[i].breakdown.task_s), 10);
    TextCentred(cr, centre, BreakdownLayout::kTop + BreakdownLayout::kBarHeight + 18, bars[i].label,
                10);
  }
  // The legend, top to bottom as the parts stack bottom to top.
  const double lx = l.BarRight(static_cast<int>(bars.size()) - 1) + 30;
  for (int a = kActivities - 1, row = 0; a >= 0; --a, ++row) {
    const ActivityRgb c = ActivityColour(static_cast<Activity>(a));
    const double y = BreakdownLayout::kTop + row * 20;
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, lx, y, 14, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, lx + 20, y + 11, kLabels[a], 11);
  }
  canvas.Finish();
}

}  // namespace jig::pictures
