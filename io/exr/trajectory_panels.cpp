#include "io/exr/trajectory_panels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace footfall::io::trajectory_detail {
namespace {

struct Palette {
  Rgb background{0.07f, 0.075f, 0.09f};
  Rgb plot_background{0.10f, 0.105f, 0.125f};
  Rgb strip_background{0.13f, 0.135f, 0.16f};
  Rgb grid{0.20f, 0.21f, 0.25f};
  Rgb grid_label{0.55f, 0.57f, 0.62f};
  Rgb ground{0.66f, 0.58f, 0.40f};
  Rgb text{0.88f, 0.89f, 0.92f};
  Rgb source[2] = {{0.30f, 0.62f, 1.00f}, {0.62f, 0.46f, 1.00f}};      // left blue, right violet
  Rgb retargeted[2] = {{1.00f, 0.55f, 0.12f}, {1.00f, 0.86f, 0.25f}};  // left orange, right yellow
  Rgb contact{0.35f, 0.95f, 0.45f};
  Rgb distorted{1.00f, 0.16f, 0.16f};
};

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double size() const { return hi - lo; }
  // Pads by a fraction and makes the range at least min_size wide about its centre.
  void pad(double fraction, double min_size) {
    const double extra = size() * fraction;
    lo -= extra;
    hi += extra;
    if (size() < min_size) {
      const double c = 0.5 * (lo + hi);
      lo = c - 0.5 * min_size;
      hi = c + 0.5 * min_size;
    }
  }
};

// Fixed rows of the layout, in pixels.
constexpr int kMarginLeft = 44, kMarginRight = 12;
constexpr int kTitleRows = 26;      // title line
constexpr int kLabelRows = 11;      // a panel's label line above it
constexpr int kStripRows = 5, kStripGap = 2;
constexpr int kAxisLabelRows = 12;  // grid labels under a plot
constexpr int kLegendRows = 18;
// Share of the free rows given to each of the two height plots (the top view takes the rest).
constexpr double kHeightPlotShare = 0.27;

struct TopView {
  Rect area;
  Range u, v;  // metres: along travel (right), across travel (up = the walker's left)
  Eigen::Vector2d dir{1.0, 0.0}, across{0.0, -1.0};
  Eigen::Vector2d to_px(const Eigen::Vector3d& p) const {
    const double along = dir.x() * p.x() + dir.y() * p.z();
    const double side = across.x() * p.x() + across.y() * p.z();
    return {area.x0 + (along - u.lo) / u.size() * area.width(), area.y1 - (side - v.lo) / v.size() * area.height()};
  }
};

TopView top_view(const TrajectoryInput& in, const Rect& area) {
  TopView t;
  t.area = area;
  t.dir = main_travel_direction(in.root_m);
  t.across = {t.dir.y(), -t.dir.x()};  // the walker's left when facing dir (Y x u, Y up)
  for (int version = 0; version < 2; ++version) {
    for (int s = 0; s < 2; ++s) {
      for (const auto& p : (version == 0 ? in.source[s] : in.retargeted[s]).heel_m) {
        t.u.add(t.dir.x() * p.x() + t.dir.y() * p.z());
        t.v.add(t.across.x() * p.x() + t.across.y() * p.z());
      }
    }
  }
  t.u.pad(0.03, 0.2);
  t.v.pad(0.08, 0.2);
  // Equal metres per pixel on both axes, except that a narrow path (a straight walk) may be
  // stretched across by up to kMaxTopStretch so the two feet separate.
  constexpr double kMaxTopStretch = 4.0;
  double mpp_u = t.u.size() / area.width(), mpp_v = t.v.size() / area.height();
  if (mpp_v < mpp_u / kMaxTopStretch) mpp_v = mpp_u / kMaxTopStretch;
  if (mpp_u < mpp_v / kMaxTopStretch) mpp_u = mpp_v / kMaxTopStretch;
  const double cu = 0.5 * (t.u.lo + t.u.hi), cv = 0.5 * (t.v.lo + t.v.hi);
  t.u = {cu - 0.5 * mpp_u * area.width(), cu + 0.5 * mpp_u * area.width()};
  t.v = {cv - 0.5 * mpp_v * area.height(), cv + 0.5 * mpp_v * area.height()};
  return t;
}

int px(double v) { return static_cast<int>(std::lround(v)); }

// Vertical grid lines and labels of metres or seconds along a plot's width; the labels go
// under label_y.
void vertical_grid(Canvas& canvas, const Rect& area, double lo, double hi, int label_y, const Palette& pal,
                   bool labels) {
  const double step = nice_step(hi - lo, std::max(2, area.width() / 70));
  for (double u = std::ceil(lo / step) * step; u <= hi; u += step) {
    const int x = px(area.x0 + (u - lo) / (hi - lo) * area.width());
    canvas.fill_rect({x, area.y0, x + 1, area.y1}, pal.grid);
    if (!labels) continue;
    const std::string label = grid_label(u, step);
    canvas.text(std::clamp(x - Canvas::text_width(label, 1) / 2, 0, canvas.width() - Canvas::text_width(label, 1)),
                label_y, label, pal.grid_label);
  }
}

// Horizontal grid lines labelled on the left; row(v) gives the pixel row of a value.
template <typename Row>
void horizontal_grid(Canvas& canvas, const Rect& area, double lo, double hi, Row row, const Palette& pal) {
  const double step = nice_step(hi - lo, std::max(2, area.height() / 30));
  for (double v = std::ceil(lo / step) * step; v <= hi; v += step) {
    const int y = px(row(v));
    if (y < area.y0 || y >= area.y1) continue;
    canvas.fill_rect({area.x0, y, area.x1, y + 1}, pal.grid);
    const std::string label = grid_label(v, step);
    canvas.text(area.x0 - 4 - Canvas::text_width(label, 1), y - 3, label, pal.grid_label);
  }
}

// Per-image buffers; a few allocations per image, none per frame.
struct Scratch {
  std::vector<double> values;
  std::vector<float> lo, hi, flags;
  std::vector<Eigen::Vector2d> points;
};

// One height curve of a foot as column ranges: a band (source) or a line (result), widened
// by half_width_px above and below.
void draw_height_curve(Canvas& canvas, const TrajectoryLayout& layout, int foot,
                       const std::vector<Eigen::Vector3d>& points_m, double ground_y_m, double half_width_px,
                       Rgb c, float alpha, Scratch& s) {
  if (points_m.empty()) return;
  s.values.resize(points_m.size());
  for (size_t f = 0; f < points_m.size(); ++f) s.values[f] = points_m[f].y() - ground_y_m;
  column_envelope(s.values, layout.time, &s.lo, &s.hi);
  const Rect& area = layout.height_plot[foot];
  for (int col = 0; col < layout.time.columns; ++col) {
    const double top = layout.row_of_height(foot, s.hi[static_cast<size_t>(col)]) - half_width_px;
    const double bottom = layout.row_of_height(foot, s.lo[static_cast<size_t>(col)]) + half_width_px;
    canvas.column_span(area.x0 + col, top, bottom, c, alpha);
  }
}

// Column strengths as a strip of colour c over the columns of area's rows.
void draw_flag_columns(Canvas& canvas, const Rect& area, const std::vector<float>& strength, Rgb c, float alpha) {
  for (size_t i = 0; i < strength.size(); ++i) {
    if (strength[i] <= 0.0f) continue;
    const int x = area.x0 + static_cast<int>(i);
    canvas.fill_rect({x, area.y0, x + 1, area.y1}, c, alpha * strength[i]);
  }
}

std::string seconds_label(int frames, double frame_time_s) {
  char buf[64];
  if (frame_time_s > 0.0) {
    std::snprintf(buf, sizeof(buf), "%d FRAMES, %.1f S", frames, frames * frame_time_s);
  } else {
    std::snprintf(buf, sizeof(buf), "%d FRAMES", frames);
  }
  return buf;
}

void draw_time_panels(Canvas& canvas, const TrajectoryLayout& layout, const TrajectoryInput& in, const Palette& pal,
                      Scratch& s) {
  const bool seconds = in.frame_time_s > 0.0;
  const double duration = seconds ? layout.time.frames * in.frame_time_s : layout.time.frames;
  column_flags(in.distorted, layout.time, &s.flags);
  const std::vector<float> distorted = s.flags;
  const char* names[2] = {"LEFT FOOT", "RIGHT FOOT"};
  for (int foot = 0; foot < 2; ++foot) {
    const Rect& area = layout.height_plot[foot];
    const std::string label = std::string(names[foot]) + ": HEEL AND TOE HEIGHT ABOVE GROUND (M) OVER TIME (" +
                              (seconds ? "S" : "FRAMES") + ")";
    canvas.text(area.x0, area.y0 - kLabelRows + 1, label, pal.text);
    canvas.fill_rect(area, pal.plot_background);
    draw_flag_columns(canvas, area, distorted, pal.distorted, 0.22f);
    vertical_grid(canvas, area, 0.0, duration, 0, pal, false);
    auto row = [&](double h) { return layout.row_of_height(foot, h); };
    horizontal_grid(canvas, area, layout.height_lo_m, layout.height_hi_m, row, pal);
    const int ground = px(row(0.0));
    if (ground >= area.y0 && ground < area.y1) canvas.fill_rect({area.x0, ground, area.x1, ground + 1}, pal.ground);
    canvas.set_clip(area);
    const FootTrajectory& src = in.source[foot];
    const FootTrajectory& res = in.retargeted[foot];
    // Source as translucent bands, result as lines on top, so both show where they agree.
    draw_height_curve(canvas, layout, foot, src.toe_m, in.ground_y_m, 1.5, pal.source[foot], 0.45f, s);
    draw_height_curve(canvas, layout, foot, src.heel_m, in.ground_y_m, 2.5, pal.source[foot], 0.6f, s);
    draw_height_curve(canvas, layout, foot, res.toe_m, in.ground_y_m, 0.5, pal.retargeted[foot], 0.8f, s);
    draw_height_curve(canvas, layout, foot, res.heel_m, in.ground_y_m, 0.8, pal.retargeted[foot], 1.0f, s);
    canvas.reset_clip();
    canvas.fill_rect(layout.contact_strip[foot], pal.strip_background);
    column_flags(in.contact[foot], layout.time, &s.flags);
    draw_flag_columns(canvas, layout.contact_strip[foot], s.flags, pal.contact, 1.0f);
  }
  canvas.fill_rect(layout.distorted_strip, pal.strip_background);
  draw_flag_columns(canvas, layout.distorted_strip, distorted, pal.distorted, 1.0f);
  // The time axis, labelled under the distorted strip.
  const Rect& axis = layout.distorted_strip;
  vertical_grid(canvas, {axis.x0, axis.y1, axis.x1, axis.y1 + 2}, 0.0, duration, axis.y1 + 3, pal, true);
  // Strip names in the left margin.
  auto name = [&](const Rect& strip, const char* text, Rgb c) {
    canvas.text(std::max(1, strip.x0 - 4 - Canvas::text_width(text, 1)), strip.y0 - 1, text, c);
  };
  name(layout.contact_strip[0], "CONTACT", pal.contact);
  name(layout.contact_strip[1], "CONTACT", pal.contact);
  name(layout.distorted_strip, "DIST.", pal.distorted);
}

void draw_top_view(Canvas& canvas, const TrajectoryLayout& layout, const TrajectoryInput& in, const Palette& pal,
                   Scratch& s) {
  const TopView top = top_view(in, layout.top_plot);
  const double stretch = (top.u.size() / top.area.width()) / (top.v.size() / top.area.height());
  std::string label = "TOP: HEEL PATHS, ACROSS OVER ALONG TRAVEL (M), LEFT UP";
  if (stretch >= 1.05) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), ", ACROSS X%.*f", stretch < 10.0 ? 1 : 0, stretch);
    label += buf;
  }
  label += ", DOTS: STANCES";
  canvas.text(top.area.x0, top.area.y0 - kLabelRows + 1, label, pal.text);
  canvas.fill_rect(top.area, pal.plot_background);
  vertical_grid(canvas, top.area, top.u.lo, top.u.hi, top.area.y1 + 3, pal, true);
  auto row = [&](double v) { return top.area.y1 - (v - top.v.lo) / top.v.size() * top.area.height(); };
  horizontal_grid(canvas, top.area, top.v.lo, top.v.hi, row, pal);
  canvas.set_clip(top.area);
  const size_t n = in.root_m.size();
  auto project = [&](const std::vector<Eigen::Vector3d>& pts) {
    s.points.resize(pts.size());
    for (size_t f = 0; f < pts.size(); ++f) s.points[f] = top.to_px(pts[f]);
  };
  // Right foot first, so the left lies on top. Heels only: the toes would double the lines.
  for (int foot = 1; foot >= 0; --foot) {
    project(in.source[foot].heel_m);
    canvas.stroke(s.points, 4.0, pal.source[foot], 0.6f);
  }
  for (int foot = 1; foot >= 0; --foot) {
    project(in.retargeted[foot].heel_m);
    canvas.stroke(s.points, 1.4, pal.retargeted[foot], 1.0f);
    if (!in.distorted.empty()) {
      // The result's path over distorted frames, in red; other frames break the line.
      const Eigen::Vector2d gap(std::nan(""), std::nan(""));
      for (size_t f = 0; f < n; ++f) {
        if (!in.distorted[f]) s.points[f] = gap;
      }
      canvas.stroke(s.points, 2.4, pal.distorted, 1.0f);
    }
  }
  // A dot per stance (run of contact frames) where the result's heel stood on average.
  for (int foot = 0; foot < 2; ++foot) {
    const std::vector<bool>& contact = in.contact[foot];
    size_t f = 0;
    while (f < contact.size()) {
      if (!contact[f]) {
        ++f;
        continue;
      }
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      size_t count = 0;
      for (; f < contact.size() && contact[f]; ++f, ++count) sum += in.retargeted[foot].heel_m[f];
      canvas.disk(top.to_px(sum / static_cast<double>(count)), 2.0, pal.contact, 0.9f);
    }
  }
  canvas.reset_clip();
}

void draw_legend(Canvas& canvas, int y, const Palette& pal) {
  int x = 12;
  auto swatch = [&](Rgb c, int rows, float alpha) {
    canvas.fill_rect({x, y + 4 - rows / 2, x + 16, y + 4 - rows / 2 + rows}, c, alpha);
    x += 20;
  };
  auto label = [&](const char* s) { x = canvas.text(x, y + 1, s, pal.text) + 14; };
  swatch(pal.source[0], 5, 0.6f);
  swatch(pal.source[1], 5, 0.6f);
  label("SOURCE (SCALED) L, R");
  swatch(pal.retargeted[0], 2, 1.0f);
  swatch(pal.retargeted[1], 2, 1.0f);
  label("RETARGETED L, R");
  swatch(pal.grid_label, 3, 1.0f);
  label("HEEL");
  swatch(pal.grid_label, 1, 1.0f);
  label("TOE");
  swatch(pal.contact, 5, 1.0f);
  label("CONTACT");
  swatch(pal.distorted, 5, 1.0f);
  label("DISTORTED");
}

}  // namespace

double TrajectoryLayout::row_of_height(int foot, double height_m) const {
  const Rect& a = height_plot[foot];
  return a.y1 - (height_m - height_lo_m) / (height_hi_m - height_lo_m) * a.height();
}

int TrajectoryLayout::first_column_of_frame(int frame) const {
  return height_plot[0].x0 + static_cast<int>(std::floor(frame / time.frames_per_column()));
}

int TrajectoryLayout::end_column_of_frame(int frame) const {
  return height_plot[0].x0 + static_cast<int>(std::ceil((frame + 1) / time.frames_per_column()));
}

TrajectoryLayout trajectory_layout(const TrajectoryInput& in, const TrajectoryImageOptions& options) {
  TrajectoryLayout l;
  l.width = options.width;
  l.height = options.height;
  const int x0 = kMarginLeft, x1 = options.width - kMarginRight;
  const int strips = 3 * (kStripRows + kStripGap);
  const int fixed = kTitleRows + 3 * kLabelRows + strips + 2 * kAxisLabelRows + kLegendRows;
  const int free_rows = std::max(0, options.height - fixed);
  const int plot_rows = std::max(8, static_cast<int>(free_rows * kHeightPlotShare));
  int y = kTitleRows + kLabelRows;
  for (int foot = 0; foot < 2; ++foot) {
    l.height_plot[foot] = {x0, y, x1, y + plot_rows};
    y += plot_rows + kStripGap;
    l.contact_strip[foot] = {x0, y, x1, y + kStripRows};
    y += kStripRows + (foot == 0 ? kLabelRows : kStripGap);
  }
  l.distorted_strip = {x0, y, x1, y + kStripRows};
  y += kStripRows + kAxisLabelRows + kLabelRows;
  l.top_plot = {x0, y, x1, std::max(y + 8, options.height - kAxisLabelRows - kLegendRows)};
  Range h;
  h.add(0.0);  // the ground is always in view
  for (int version = 0; version < 2; ++version) {
    for (int s = 0; s < 2; ++s) {
      const FootTrajectory& t = version == 0 ? in.source[s] : in.retargeted[s];
      for (const auto* pts : {&t.heel_m, &t.toe_m}) {
        for (const auto& p : *pts) h.add(p.y() - in.ground_y_m);
      }
    }
  }
  h.pad(0.06, 0.1);
  l.height_lo_m = h.lo;
  l.height_hi_m = h.hi;
  l.time = {static_cast<int>(in.root_m.size()), x1 - x0};
  return l;
}

void column_envelope(const std::vector<double>& values, const TimeColumns& t, std::vector<float>* lo,
                     std::vector<float>* hi) {
  const int n = static_cast<int>(values.size());
  lo->assign(static_cast<size_t>(t.columns), 0.0f);
  hi->assign(static_cast<size_t>(t.columns), 0.0f);
  if (n == 0) return;
  const double k = t.frames_per_column();
  auto at = [&](double u) {  // the curve at frame time u
    const double x = u - 0.5;
    if (x <= 0.0) return values.front();
    if (x >= n - 1) return values.back();
    const int i = static_cast<int>(x);
    return values[static_cast<size_t>(i)] + (x - i) * (values[static_cast<size_t>(i) + 1] - values[static_cast<size_t>(i)]);
  };
  int f = 0;  // the next frame whose centre has not been visited
  for (int c = 0; c < t.columns; ++c) {
    const double a = c * k, b = (c + 1) * k;
    double l = std::min(at(a), at(b)), h = std::max(at(a), at(b));
    for (; f < n && f + 0.5 < b; ++f) {
      if (f + 0.5 < a) continue;
      l = std::min(l, values[static_cast<size_t>(f)]);
      h = std::max(h, values[static_cast<size_t>(f)]);
    }
    (*lo)[static_cast<size_t>(c)] = static_cast<float>(l);
    (*hi)[static_cast<size_t>(c)] = static_cast<float>(h);
  }
}

void column_flags(const std::vector<bool>& flags, const TimeColumns& t, std::vector<float>* strength) {
  strength->assign(static_cast<size_t>(t.columns), 0.0f);
  if (flags.empty()) return;
  const double per_frame = static_cast<double>(t.columns) / t.frames;  // columns per frame
  const double gain = std::max(1.0, t.frames_per_column());
  for (int f = 0; f < t.frames; ++f) {
    if (!flags[static_cast<size_t>(f)]) continue;
    // The frame covers columns [a, b); add its overlap with each.
    const double a = f * per_frame, b = (f + 1) * per_frame;
    const int c1 = std::min(t.columns, static_cast<int>(std::ceil(b)));
    for (int c = static_cast<int>(std::floor(a)); c < c1; ++c) {
      const double overlap = std::min(b, c + 1.0) - std::max(a, static_cast<double>(c));
      if (overlap > 1e-9) (*strength)[static_cast<size_t>(c)] += static_cast<float>(overlap * gain);
    }
  }
  for (float& v : *strength) v = std::min(v, 1.0f);
}

void draw_trajectory(Canvas& canvas, const TrajectoryInput& in, const TrajectoryImageOptions& options) {
  const Palette pal;
  canvas.reset(options.width, options.height, pal.background);
  const TrajectoryLayout layout = trajectory_layout(in, options);
  thread_local Scratch scratch;
  const std::string title = in.title.empty() ? std::string("TRAJECTORIES") : in.title;
  const std::string length = seconds_label(layout.time.frames, in.frame_time_s);
  const int room = options.width - 24 - Canvas::text_width(length, 1) - 12;
  canvas.text(12, 6, title, pal.text, Canvas::text_width(title, 2) <= room ? 2 : 1);
  canvas.text(options.width - 12 - Canvas::text_width(length, 1), 10, length, pal.grid_label);
  draw_time_panels(canvas, layout, in, pal, scratch);
  draw_top_view(canvas, layout, in, pal, scratch);
  draw_legend(canvas, options.height - kLegendRows + 4, pal);
}

}  // namespace footfall::io::trajectory_detail
