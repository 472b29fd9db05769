#pragma once

#include <jig/mission/timeline.h>

#include <string>
#include <vector>

namespace jig::pictures {

/** One run's bar of a breakdown picture. */
struct BreakdownBar {
  std::string label;  ///< under the bar ("valve", a file name)
  mission::Breakdown breakdown;
};

/** Where the bars are, in pixels (PNG) or points (SVG). */
class BreakdownLayout {
 public:
  explicit BreakdownLayout(const std::vector<BreakdownBar>& bars);
  int width() const { return width_; }
  int height() const { return height_; }
  /** The left and right edge of bar `i`. */
  double BarLeft(int i) const;
  double BarRight(int i) const;
  /** The top and bottom of activity `a`'s part of bar `i` (each bar is 100 % of its task). */
  double PartTop(const std::vector<BreakdownBar>& bars, int i, mission::Activity a) const;
  double PartBottom(const std::vector<BreakdownBar>& bars, int i, mission::Activity a) const;

  static constexpr double kBarWidth = 70;
  static constexpr double kGap = 40;
  static constexpr double kTop = 50;
  static constexpr double kBarHeight = 400;

 private:
  int width_ = 0, height_ = 0;
  double left_ = 70;
};

/** The colour of an activity in breakdown bars (0..1 each). */
struct ActivityRgb {
  double r, g, b;
};
ActivityRgb ActivityColour(mission::Activity a);

/** Draws the paper's Fig. 12: one stacked bar per run, the share of its task time spent in
 * trajectory execution, teleoperation, driving, planning, comms, fixturing and other, with the
 * task time above each bar and a legend. PNG for ".png", SVG for ".svg".
 * @throws std::invalid_argument "PATH: the picture must be .png or .svg", or "no runs to draw"
 *         for an empty `bars`; std::runtime_error naming Cairo's reason when it cannot write. */
void DrawBreakdown(const std::vector<BreakdownBar>& bars, const std::string& path);

}  // namespace jig::pictures
