#pragma once

#include <string>
#include <vector>

namespace jig::pictures {

/** A span of time, seconds from the start of a run. */
struct Span {
  double begin_s = 0;
  double end_s = 0;
};

/** One fixture's row: from its first version to its deletion (or the end). */
struct FixtureLifetime {
  std::string name;
  Span life;
  std::vector<double> edits_s;  ///< when a new version of it was written (the first excluded)
  std::vector<Span> editing;    ///< when an operator said it was editing it
};

/** A plan from its request to its result (end_s == begin_s until it came). */
struct PlanSpan {
  std::string id;
  Span span;
  std::string status;  ///< "success", "no_solution", ...; "" when no result came
};

/** One latency figure of the link. */
struct LatencySample {
  double t_s = 0;
  double ms = 0;
};

/** The executor in one mode (Trj, Tel, Drv) over a span. */
struct ModeSpan {
  std::string mode;
  Span span;
};

/** Points awarded at a moment. */
struct PointAward {
  double t_s = 0;
  int points = 0;  ///< points of this award
  std::string label;
};

/** Everything a run's timeline picture shows (the CHIMP paper's Figs. 6 to 10), on one time
 * axis in seconds from the start of the run. */
struct TimelineModel {
  std::string title;
  double end_s = 0;  ///< the axis runs from 0 to end_s
  std::vector<FixtureLifetime> fixtures;
  std::vector<PlanSpan> plans;
  std::vector<LatencySample> rx;  ///< robot to operators, ms
  std::vector<LatencySample> tx;  ///< operators to robot, ms
  std::string latency_source;     ///< how the figures were measured, for the legend
  std::vector<ModeSpan> modes;
  std::vector<double> segment_starts_s;  ///< a tick per segment
  std::vector<PointAward> points;
};

/** Colours, 0..1 each. */
struct Rgb {
  double r = 0, g = 0, b = 0;
};

/** The colour of a plan's status: success green, a failure red, no result grey. */
Rgb PlanStatusColour(const std::string& status);
/** The colour of an executor mode: Trj blue, Tel orange, Drv purple, others grey. */
Rgb ModeColour(const std::string& mode);
/** The colour of fixture row `index` (a small palette, repeated). */
Rgb FixtureColour(int index);

/** Where things are in a timeline picture, in pixels (PNG) or points (SVG). */
class TimelineLayout {
 public:
  explicit TimelineLayout(const TimelineModel& model);

  int width() const { return width_; }
  int height() const { return height_; }
  /** The x of time `t_s` (clamped to the axis). */
  double X(double t_s) const;
  /** The first and last x of the axis. */
  double x0() const { return x0_; }
  double x1() const { return x1_; }
  /** The top and bottom of fixture row `i`'s bar. @pre i < fixtures. */
  double FixtureTop(int i) const;
  double FixtureBottom(int i) const;
  /** The band of the plans, of the latency plot, of the modes and of the points. */
  double PlansTop() const { return plans_top_; }
  double PlansBottom() const { return plans_top_ + kPlanBand; }
  double LatencyTop() const { return latency_top_; }
  double LatencyBottom() const { return latency_top_ + kLatencyBand; }
  double ModesTop() const { return modes_top_; }
  double ModesBottom() const { return modes_top_ + kModeBand; }
  double PointsTop() const { return points_top_; }
  double PointsBottom() const { return points_top_ + kPointsBand; }
  /** The row of a plan's bar among `plan_rows()` rows in the plans band. */
  int PlanRow(int plan_index) const { return plan_rows_.at(plan_index); }
  int plan_rows() const { return plan_row_count_; }

  static constexpr double kRowHeight = 18;
  static constexpr double kBarInset = 3;
  static constexpr double kPlanBand = 60;
  static constexpr double kLatencyBand = 90;
  static constexpr double kModeBand = 26;
  static constexpr double kPointsBand = 30;

 private:
  int width_ = 1200, height_ = 0;
  double x0_ = 150, x1_ = 1170;
  double end_s_ = 1;
  double fixtures_top_ = 40;
  double plans_top_ = 0, latency_top_ = 0, modes_top_ = 0, points_top_ = 0;
  std::vector<int> plan_rows_;
  int plan_row_count_ = 1;
};

/** Draws the timeline of `model` to `path`: PNG for ".png", SVG for ".svg". Rows, top to bottom:
 * one per fixture (its lifetime as a bar, the time an operator edited it shaded darker, a tick
 * per new version), the plans from request to result coloured by status, the link latency
 * (Rx and Tx, ms), the executor's mode with a tick per segment, and the points when awarded.
 * @throws std::invalid_argument "PATH: the picture must be .png or .svg" for another name;
 *         std::runtime_error naming Cairo's reason when the file cannot be written. */
void DrawTimeline(const TimelineModel& model, const std::string& path);

}  // namespace jig::pictures
