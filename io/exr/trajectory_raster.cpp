#include "io/exr/trajectory_raster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace footfall::io::trajectory_detail {
namespace {

// A 5x7 pixel font: one byte per row, bit 4 = leftmost column. Lower case draws as upper.
struct Glyph {
  char c;
  unsigned char rows[7];
};
constexpr Glyph kFont[] = {
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1E}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x0A, 0x04, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
};
constexpr int kGlyphAdvance = 6;  // 5 columns and a space

const Glyph* find_glyph(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : kFont) {
    if (g.c == c) return &g;
  }
  return nullptr;
}

// Polyline thinning radius in pixels. A stroke's coverage is a function of the distance to
// the polyline with slope at most 1 per pixel, and the thinned polyline lies within this
// distance of the original (Hausdorff), so no pixel's coverage moves by more than this:
// invisible, while the many points a clip puts in one pixel (stances, long clips) collapse.
constexpr double kThinRadiusPx = 0.1;

// Drops every point within kThinRadiusPx of the last kept point, except the last point
// of a finite run. Non-finite points are kept as line breaks. O(n).
void thin_polyline(const std::vector<Eigen::Vector2d>& in, std::vector<Eigen::Vector2d>& out) {
  out.clear();
  out.reserve(in.size());
  constexpr double kRadius2 = kThinRadiusPx * kThinRadiusPx;
  for (size_t i = 0; i < in.size(); ++i) {
    const bool keep = !in[i].allFinite() || out.empty() || !out.back().allFinite() ||
                      i + 1 == in.size() || !in[i + 1].allFinite() ||
                      (in[i] - out.back()).squaredNorm() > kRadius2;
    if (keep) out.push_back(in[i]);
  }
}

}  // namespace

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

const float* srgb8_to_linear_table() {
  static const auto table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[static_cast<size_t>(i)] = srgb_to_linear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  return table.data();
}

void Canvas::reset(int width, int height, Rgb background) {
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  if (width != width_ || height != height_ || coverage_.size() != n) {
    width_ = width;
    height_ = height;
    rgb_.resize(n * 3);
    coverage_.assign(n, 0.0f);
    span_x0_.assign(static_cast<size_t>(height), width);
    span_x1_.assign(static_cast<size_t>(height), 0);
  }
  // The first row pixel by pixel, then every other row copied from it.
  const size_t row = static_cast<size_t>(width) * 3;
  const std::uint8_t bg[3] = {code(background.r), code(background.g), code(background.b)};
  for (size_t i = 0; i < row; i += 3) std::memcpy(&rgb_[i], bg, 3);
  for (size_t y = 1; y < static_cast<size_t>(height); ++y) std::memcpy(&rgb_[y * row], rgb_.data(), row);
  clip_ = {0, 0, width, height};
}

void Canvas::set_clip(Rect r) {
  clip_ = {std::max(0, r.x0), std::max(0, r.y0), std::min(width_, r.x1), std::min(height_, r.y1)};
}

void Canvas::fill_rect(Rect r, Rgb c, float alpha) {
  if (alpha <= 0.0f) return;
  const int x0 = std::max(r.x0, clip_.x0), x1 = std::min(r.x1, clip_.x1);
  const int y0 = std::max(r.y0, clip_.y0), y1 = std::min(r.y1, clip_.y1);
  const std::uint8_t opaque[3] = {code(c.r), code(c.g), code(c.b)};
  for (int y = y0; y < y1; ++y) {
    if (alpha >= 1.0f) {  // opaque: a plain fill
      std::uint8_t* p = &rgb_[(static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x0)) * 3];
      for (int x = x0; x < x1; ++x, p += 3) std::memcpy(p, opaque, 3);
      continue;
    }
    for (int x = x0; x < x1; ++x) blend_unchecked(x, y, c, alpha);
  }
}

void Canvas::column_span(int x, double y_top, double y_bottom, Rgb c, float alpha) {
  if (x < clip_.x0 || x >= clip_.x1 || alpha <= 0.0f) return;
  const int y0 = std::max(clip_.y0, static_cast<int>(std::floor(y_top)));
  const int y1 = std::min(clip_.y1, static_cast<int>(std::ceil(y_bottom)));
  for (int y = y0; y < y1; ++y) {
    const double cover = std::min(y_bottom, y + 1.0) - std::max(y_top, static_cast<double>(y));
    if (cover > 0.0) blend_unchecked(x, y, c, alpha * static_cast<float>(cover));
  }
}

void Canvas::stroke(const std::vector<Eigen::Vector2d>& points_in, double width_px, Rgb c, float alpha) {
  thin_polyline(points_in, thinned_);
  const std::vector<Eigen::Vector2d>& points = thinned_;
  const double half_width = 0.5 * width_px;
  const double radius = half_width + 0.5;  // coverage is zero at and beyond this distance
  const double radius2 = radius * radius;
  int touched_y0 = clip_.y1, touched_y1 = clip_.y0;
  auto cover = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const double reach = half_width + 1.0;
    const int y0 = std::max(clip_.y0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - reach)));
    const int y1 = std::min(clip_.y1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + reach)));
    if (y0 >= y1) return;
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    for (int y = y0; y < y1; ++y) {
      // The part of the segment within `radius` of this row's centre line, widened by
      // `radius` and a pixel of slack: every pixel with coverage lies in it.
      const double py = y + 0.5;
      double t0 = 0.0, t1 = 1.0;
      if (std::abs(ab.y()) > 1e-12) {
        t0 = (py - radius - a.y()) / ab.y();
        t1 = (py + radius - a.y()) / ab.y();
        if (t0 > t1) std::swap(t0, t1);
        t0 = std::max(t0, 0.0);
        t1 = std::min(t1, 1.0);
        if (t0 > t1) continue;
      } else if (std::abs(a.y() - py) >= radius) {
        continue;
      }
      const double xa = a.x() + t0 * ab.x(), xb = a.x() + t1 * ab.x();
      const int x0 = std::max(clip_.x0, static_cast<int>(std::floor(std::min(xa, xb) - radius)) - 1);
      const int x1 = std::min(clip_.x1, static_cast<int>(std::ceil(std::max(xa, xb) + radius)) + 1);
      if (x0 >= x1) continue;
      int& sx0 = span_x0_[static_cast<size_t>(y)];
      int& sx1 = span_x1_[static_cast<size_t>(y)];
      sx0 = std::min(sx0, x0);
      sx1 = std::max(sx1, x1);
      touched_y0 = std::min(touched_y0, y);
      touched_y1 = std::max(touched_y1, y + 1);
      float* row = &coverage_[static_cast<size_t>(y) * static_cast<size_t>(width_)];
      // The distance from pixel centre p to the segment, with p - a = (qx, qy) stepped
      // along the row: the projection parameter is linear in x.
      const double qy = py - a.y();
      const double inv_len2 = len2 > 0.0 ? 1.0 / len2 : 0.0;
      for (int x = x0; x < x1; ++x) {
        const double qx = x + 0.5 - a.x();
        const double t = std::clamp((qx * ab.x() + qy * ab.y()) * inv_len2, 0.0, 1.0);
        const double dx = qx - t * ab.x(), dy = qy - t * ab.y();
        const double d2 = dx * dx + dy * dy;
        if (d2 >= radius2) continue;
        const float cov = static_cast<float>(std::clamp(radius - std::sqrt(d2), 0.0, 1.0));
        row[x] = std::max(row[x], cov);
      }
    }
  };
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    if (!points[i].allFinite() || !points[i + 1].allFinite()) continue;
    cover(points[i], points[i + 1]);
  }
  if (points.size() == 1 && points[0].allFinite()) cover(points[0], points[0]);
  for (int y = touched_y0; y < touched_y1; ++y) {
    int& sx0 = span_x0_[static_cast<size_t>(y)];
    int& sx1 = span_x1_[static_cast<size_t>(y)];
    float* row = &coverage_[static_cast<size_t>(y) * static_cast<size_t>(width_)];
    for (int x = sx0; x < sx1; ++x) {
      if (row[x] > 0.0f) blend_unchecked(x, y, c, alpha * row[x]);
      row[x] = 0.0f;
    }
    sx0 = width_;
    sx1 = 0;
  }
}

void Canvas::disk(Eigen::Vector2d centre, double radius_px, Rgb c, float alpha, double ring_width_px) {
  const int x0 = std::max(clip_.x0, static_cast<int>(std::floor(centre.x() - radius_px - 1.0)));
  const int x1 = std::min(clip_.x1, static_cast<int>(std::ceil(centre.x() + radius_px + 1.0)));
  const int y0 = std::max(clip_.y0, static_cast<int>(std::floor(centre.y() - radius_px - 1.0)));
  const int y1 = std::min(clip_.y1, static_cast<int>(std::ceil(centre.y() + radius_px + 1.0)));
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const double d = (Eigen::Vector2d(x + 0.5, y + 0.5) - centre).norm();
      double cov = std::clamp(radius_px + 0.5 - d, 0.0, 1.0);
      if (ring_width_px > 0.0) cov = std::min(cov, std::clamp(d - (radius_px - ring_width_px) + 0.5, 0.0, 1.0));
      const float a = alpha * static_cast<float>(cov);
      if (a > 0.0f) blend_unchecked(x, y, c, a);
    }
  }
}

int Canvas::text_width(std::string_view s, int scale) {
  return s.empty() ? 0 : (static_cast<int>(s.size()) * kGlyphAdvance - 1) * scale;
}

int Canvas::text(int x, int y, std::string_view s, Rgb c, int scale) {
  for (char ch : s) {
    const Glyph* g = find_glyph(ch);
    if (!g && ch != ' ') g = find_glyph('?');
    if (g) {
      for (int row = 0; row < 7; ++row) {
        for (int col = 0; col < 5; ++col) {
          if (g->rows[row] & (0x10 >> col)) {
            fill_rect({x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale}, c);
          }
        }
      }
    }
    x += kGlyphAdvance * scale;
  }
  return x;
}

double nice_step(double range, int lines) {
  const double raw = range / std::max(1, lines);
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * base >= raw) return m * base;
  }
  return 10.0 * base;
}

std::string grid_label(double value, double step) {
  char buf[32];
  int decimals = 0;  // as many as the step needs: 0.25 -> 2, 0.025 -> 3
  while (decimals < 4) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * scaled) break;
    ++decimals;
  }
  if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0.0"
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}


}  // namespace footfall::io::trajectory_detail
