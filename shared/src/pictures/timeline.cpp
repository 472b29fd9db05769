#include <fmt/format.h>
#include <jig/pictures/timeline.h>

#include <algorithm>
#include <cmath>

#include "canvas.h"

namespace jig::pictures {
namespace {

using internal::Text;
using internal::TextCentred;
using internal::TextRight;

constexpr double kGap = 22;
constexpr int kMaxPlanRows = 4;

void SetColour(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

Rgb Darker(const Rgb& c) { return {c.r * 0.55, c.g * 0.55, c.b * 0.55}; }

// A round step (1, 2 or 5 times a power of ten) giving about `ticks` ticks over `range`.
double NiceStep(double range, int ticks) {
  const double raw = std::max(range, 1e-9) / ticks;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

void Rectangle(cairo_t* cr, double x0, double y0, double x1, double y1) {
  cairo_rectangle(cr, x0, y0, std::max(x1 - x0, 1.0), y1 - y0);
  cairo_fill(cr);
}

void Line(cairo_t* cr, double x0, double y0, double x1, double y1, double width = 1) {
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
}

// The text, cut with a "~" to fit `width`.
std::string Fit(cairo_t* cr, const std::string& text, double width, double size) {
  cairo_set_font_size(cr, size);
  const auto advance = [cr](const std::string& t) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, t.c_str(), &e);
    return e.x_advance;
  };
  if (advance(text) <= width) return text;
  std::string cut = text;
  while (cut.size() > 1 && advance(cut + "~") > width) cut.pop_back();
  return cut + "~";
}

void DrawLatency(cairo_t* cr, const TimelineLayout& l, const std::vector<LatencySample>& samples,
                 double max_ms, const Rgb& colour, bool dots) {
  if (samples.empty()) return;
  const auto y = [&](double ms) {
    return l.LatencyBottom() - std::min(ms, max_ms) / max_ms * TimelineLayout::kLatencyBand;
  };
  SetColour(cr, colour);
  if (dots) {
    for (const auto& s : samples) {
      cairo_arc(cr, l.X(s.t_s), y(s.ms), 2.2, 0, 2 * M_PI);
      cairo_fill(cr);
    }
    return;
  }
  cairo_set_line_width(cr, 1.2);
  cairo_move_to(cr, l.X(samples.front().t_s), y(samples.front().ms));
  for (const auto& s : samples) cairo_line_to(cr, l.X(s.t_s), y(s.ms));
  cairo_stroke(cr);
}

}  // namespace

Rgb PlanStatusColour(const std::string& status) {
  if (status == "success") return {0.20, 0.63, 0.17};
  if (status.empty()) return {0.6, 0.6, 0.6};
  return {0.85, 0.15, 0.15};
}

Rgb ModeColour(const std::string& mode) {
  if (mode == "Trj") return {0.12, 0.47, 0.71};
  if (mode == "Tel") return {1.0, 0.50, 0.05};
  if (mode == "Drv") return {0.58, 0.40, 0.74};
  return {0.75, 0.75, 0.75};
}

Rgb FixtureColour(int index) {
  static const Rgb kPalette[] = {{0.45, 0.62, 0.81}, {0.55, 0.79, 0.47}, {0.98, 0.69, 0.38},
                                 {0.80, 0.60, 0.85}, {0.95, 0.55, 0.55}, {0.50, 0.80, 0.80}};
  return kPalette[index % 6];
}

TimelineLayout::TimelineLayout(const TimelineModel& model) : end_s_(std::max(model.end_s, 1e-3)) {
  // Overlapping plans go on rows of their own, up to kMaxPlanRows.
  std::vector<int> order(model.plans.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return model.plans[a].span.begin_s < model.plans[b].span.begin_s;
  });
  std::vector<double> row_end;
  plan_rows_.assign(model.plans.size(), 0);
  for (const int i : order) {
    const Span& s = model.plans[i].span;
    int row = -1;
    for (std::size_t r = 0; r < row_end.size(); ++r) {
      if (row_end[r] <= s.begin_s) {
        row = static_cast<int>(r);
        break;
      }
    }
    if (row < 0 && static_cast<int>(row_end.size()) < kMaxPlanRows) {
      row = static_cast<int>(row_end.size());
      row_end.push_back(0);
    }
    if (row < 0)
      row = static_cast<int>(std::min_element(row_end.begin(), row_end.end()) - row_end.begin());
    row_end[row] = std::max(s.end_s, s.begin_s + end_s_ * 0.002);
    plan_rows_[i] = row;
  }
  plan_row_count_ = std::max<int>(1, static_cast<int>(row_end.size()));
  const double fixtures_bottom =
      fixtures_top_ + kRowHeight * std::max<std::size_t>(model.fixtures.size(), 1);
  plans_top_ = fixtures_bottom + kGap;
  latency_top_ = PlansBottom() + kGap;
  modes_top_ = LatencyBottom() + kGap;
  points_top_ = ModesBottom() + kGap;
  height_ = static_cast<int>(PointsBottom() + 70);
}

double TimelineLayout::X(double t_s) const {
  return x0_ + (x1_ - x0_) * std::clamp(t_s, 0.0, end_s_) / end_s_;
}

double TimelineLayout::FixtureTop(int i) const {
  return fixtures_top_ + i * kRowHeight + kBarInset;
}

double TimelineLayout::FixtureBottom(int i) const {
  return fixtures_top_ + (i + 1) * kRowHeight - kBarInset;
}

void DrawTimeline(const TimelineModel& model, const std::string& path) {
  const TimelineLayout l(model);
  internal::Canvas canvas(path, l.width(), l.height());
  cairo_t* cr = canvas.cr();
  const Rgb black{0, 0, 0}, grey{0.45, 0.45, 0.45}, light{0.92, 0.92, 0.92};
  const double label_w = l.x0() - 14;

  SetColour(cr, black);
  Text(cr, 8, 22, model.title, 14);

  // Grid lines and the time axis.
  const double step = NiceStep(model.end_s, 12);
  const double axis_y = l.PointsBottom() + 12;
  for (double t = 0; t <= model.end_s + 1e-9; t += step) {
    SetColour(cr, light);
    Line(cr, l.X(t), 34, l.X(t), axis_y);
    SetColour(cr, black);
    Line(cr, l.X(t), axis_y, l.X(t), axis_y + 4);
    TextCentred(cr, l.X(t), axis_y + 16, fmt::format("{:g}", t), 10);
  }
  SetColour(cr, black);
  Line(cr, l.x0(), axis_y, l.x1(), axis_y);
  TextCentred(cr, (l.x0() + l.x1()) / 2, axis_y + 32, "time (s)", 11);

  // Fixtures: a bar per lifetime, editing shaded on the bar's lower third, a tick per edit.
  for (std::size_t i = 0; i < model.fixtures.size(); ++i) {
    const auto& f = model.fixtures[i];
    const int row = static_cast<int>(i);
    const double top = l.FixtureTop(row), bottom = l.FixtureBottom(row);
    SetColour(cr, black);
    Text(cr, 8, bottom - 2, Fit(cr, f.name, label_w, 11), 11);
    const Rgb colour = FixtureColour(row);
    SetColour(cr, colour);
    Rectangle(cr, l.X(f.life.begin_s), top, l.X(f.life.end_s), bottom);
    SetColour(cr, Darker(colour));
    const double third = top + (bottom - top) * 2 / 3;
    for (const Span& e : f.editing) Rectangle(cr, l.X(e.begin_s), third, l.X(e.end_s), bottom);
    SetColour(cr, black);
    for (const double t : f.edits_s) Line(cr, l.X(t) + 0.5, top, l.X(t) + 0.5, bottom);
  }
  if (model.fixtures.empty()) {
    SetColour(cr, grey);
    Text(cr, l.x0(), l.FixtureBottom(0) - 2, "no fixtures in this recording", 11);
  }

  // Plans from request to result.
  SetColour(cr, black);
  Text(cr, 8, l.PlansTop() + 14, "plans", 11);
  const double plan_h = TimelineLayout::kPlanBand / l.plan_rows();
  for (std::size_t i = 0; i < model.plans.size(); ++i) {
    const auto& p = model.plans[i];
    const double top = l.PlansTop() + l.PlanRow(static_cast<int>(i)) * plan_h;
    SetColour(cr, PlanStatusColour(p.status));
    Rectangle(cr, l.X(p.span.begin_s), top + 2, l.X(p.span.end_s), top + plan_h - 2);
  }
  SetColour(cr, grey);
  Text(cr, 8, l.PlansTop() + 28, "green: success", 9);
  Text(cr, 8, l.PlansTop() + 40, "red: failed", 9);

  // Latency: Rx as a line, Tx as dots, on one scale.
  double max_ms = 1;
  for (const auto* v : {&model.rx, &model.tx}) {
    for (const auto& s : *v) max_ms = std::max(max_ms, s.ms);
  }
  max_ms = NiceStep(max_ms, 1) * std::ceil(max_ms / NiceStep(max_ms, 1));
  SetColour(cr, light);
  Rectangle(cr, l.x0(), l.LatencyTop(), l.x1(), l.LatencyTop() + 1);
  SetColour(cr, black);
  Line(cr, l.x0(), l.LatencyBottom(), l.x1(), l.LatencyBottom());
  Text(cr, 8, l.LatencyTop() + 14, "latency (ms)", 11);
  TextRight(cr, l.x0() - 4, l.LatencyTop() + 8, fmt::format("{:g}", max_ms), 9);
  TextRight(cr, l.x0() - 4, l.LatencyBottom(), "0", 9);
  const Rgb rx_colour{0.12, 0.47, 0.71}, tx_colour{0.84, 0.15, 0.16};
  DrawLatency(cr, l, model.rx, max_ms, rx_colour, false);
  DrawLatency(cr, l, model.tx, max_ms, tx_colour, true);
  SetColour(cr, rx_colour);
  Text(cr, 8, l.LatencyTop() + 30, "Rx (robot to us)", 9);
  SetColour(cr, tx_colour);
  Text(cr, 8, l.LatencyTop() + 42, "Tx (us to robot)", 9);
  if (!model.latency_source.empty()) {
    SetColour(cr, grey);
    Text(cr, l.x0() + 4, l.LatencyTop() + 10, model.latency_source, 9);
  }

  // The executor's mode, a tick per segment above it.
  SetColour(cr, black);
  Text(cr, 8, l.ModesBottom() - 8, "mode", 11);
  for (const auto& m : model.modes) {
    SetColour(cr, ModeColour(m.mode));
    Rectangle(cr, l.X(m.span.begin_s), l.ModesTop() + 4, l.X(m.span.end_s), l.ModesBottom());
    if (l.X(m.span.end_s) - l.X(m.span.begin_s) > 28) {
      SetColour(cr, {1, 1, 1});
      Text(cr, l.X(m.span.begin_s) + 3, l.ModesBottom() - 6, m.mode, 10);
    }
  }
  SetColour(cr, black);
  for (const double t : model.segment_starts_s) {
    Line(cr, l.X(t) + 0.5, l.ModesTop() - 4, l.X(t) + 0.5, l.ModesTop() + 4);
  }

  // Points when awarded, with the running total.
  SetColour(cr, black);
  Text(cr, 8, l.PointsBottom() - 10, "points", 11);
  int total = 0;
  for (const auto& p : model.points) {
    total += p.points;
    SetColour(cr, {0.85, 0.65, 0.0});
    cairo_arc(cr, l.X(p.t_s), l.PointsTop() + 10, 6, 0, 2 * M_PI);
    cairo_fill(cr);
    SetColour(cr, black);
    Text(cr, l.X(p.t_s) + 8, l.PointsTop() + 14, fmt::format("{} ({})", total, p.label), 9);
  }
  canvas.Finish();
}

}  // namespace jig::pictures
