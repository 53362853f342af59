// Internal to the trajectory image (io/exr/trajectory_*.cpp): a small RGB raster with the
// drawing primitives the panels use. Drawing happens in display (sRGB-encoded) space, 8 bits
// per channel, so antialiased edges look even on screen and the canvas is small (a third of
// float RGB's bytes to fill and blend); the pixels are linearised once when encoded, by a
// 256-entry table.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace footfall::io::trajectory_detail {

struct Rgb {
  float r = 0, g = 0, b = 0;
};

float srgb_to_linear(float c);

// 8-bit sRGB code value to linear, for each of the 256 codes.
const float* srgb8_to_linear_table();

struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

class Canvas {
 public:
  Canvas() = default;
  // Resizes to width x height and fills with background; storage is kept between calls
  // (and the per-pixel stroke coverage, which every stroke leaves zero, is only cleared
  // when the size changes).
  void reset(int width, int height, Rgb background);

  void set_clip(Rect r);
  void reset_clip() { clip_ = {0, 0, width_, height_}; }

  void fill_rect(Rect r, Rgb c, float alpha = 1.0f);

  // A vertical run of column x covering rows [y_top, y_bottom] (real pixel coordinates,
  // y_top <= y_bottom): each pixel blends with the fraction of it the run covers, so the
  // ends are antialiased. O(run length).
  void column_span(int x, double y_top, double y_bottom, Rgb c, float alpha);

  // Antialiased polyline of the given width in pixels. Coverage is the box-filtered
  // distance to the nearest segment, combined by max within one stroke so joints between
  // segments do not darken; the stroke is composited once. A NaN point breaks the line.
  // Points within 0.1 px of the previous kept point are dropped first.
  void stroke(const std::vector<Eigen::Vector2d>& points, double width_px, Rgb c, float alpha);

  // Antialiased filled disk (ring_width_px <= 0) or ring.
  void disk(Eigen::Vector2d centre, double radius_px, Rgb c, float alpha, double ring_width_px = 0.0);

  static int text_width(std::string_view s, int scale);
  // 5x7 pixel text (upper-case ASCII; others as '?') with its top-left corner at (x, y);
  // returns the x after the text.
  int text(int x, int y, std::string_view s, Rgb c, int scale = 1);

  int width() const { return width_; }
  int height() const { return height_; }
  // 8-bit sRGB code values, row-major, top row first: pixels()[(y * width + x) * 3 + c].
  const std::vector<std::uint8_t>& pixels() const { return rgb_; }

  // The 8-bit code of an sRGB value in [0, 1] (clamped), rounded to nearest.
  static std::uint8_t code(float v) {
    const float c = v <= 0.0f ? 0.0f : v >= 1.0f ? 255.0f : v * 255.0f;
    return static_cast<std::uint8_t>(c + 0.5f);
  }

 private:
  static std::uint8_t mix(std::uint8_t p, float target, float a) {
    return static_cast<std::uint8_t>(p + (target - p) * a + 0.5f);  // in [0, 255.5)
  }
  void blend_unchecked(int x, int y, Rgb c, float alpha) {
    std::uint8_t* p = &rgb_[(static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)) * 3];
    const float a = alpha < 1.0f ? alpha : 1.0f;
    p[0] = mix(p[0], code(c.r), a);
    p[1] = mix(p[1], code(c.g), a);
    p[2] = mix(p[2], code(c.b), a);
  }

  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> rgb_;
  std::vector<float> coverage_;  // per pixel, zero outside a stroke in progress
  std::vector<int> span_x0_, span_x1_;  // per row, [x0, x1) touched by the stroke in progress
  std::vector<Eigen::Vector2d> thinned_;
  Rect clip_;
};

// A grid step of 1, 2, 2.5 or 5 times a power of ten giving about `lines` lines.
double nice_step(double range, int lines);
// value with as many decimals as step needs (0.25 -> 2), never "-0".
std::string grid_label(double value, double step);

}  // namespace footfall::io::trajectory_detail
