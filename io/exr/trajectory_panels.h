// Internal to the trajectory image (io/exr/trajectory_*.cpp, and its tests): where each
// panel sits and how it maps metres and frames to pixels, and the drawing of the panels.
// The layout is public here so tests can check that a known height or frame lands on the
// pixel it should.
#pragma once

#include <vector>

#include "io/exr/trajectory_image.h"
#include "io/exr/trajectory_raster.h"

namespace footfall::io::trajectory_detail {

// Frames onto columns: column c of a plot w pixels wide covers the frame interval
// [c, c + 1) * frames / w, frame f being the interval [f, f + 1) (drawn at its centre).
// So every column is one slice of time, whatever the clip's length.
struct TimeColumns {
  int frames = 0;
  int columns = 0;
  double frames_per_column() const { return static_cast<double>(frames) / columns; }
};

struct TrajectoryLayout {
  int width = 0, height = 0;
  Rect height_plot[2];    // per foot ([0] left): height above the ground over time
  Rect contact_strip[2];  // per foot, under its height plot
  Rect distorted_strip;   // under the right foot's contact strip; same columns as the plots
  Rect top_plot;          // top view: across over along travel
  double height_lo_m = 0.0, height_hi_m = 1.0;  // height above ground at the bottom / top edge
  TimeColumns time;       // columns = height_plot[0].width()

  // Pixel row (real, top row = 0) of a height above the ground in foot's height plot.
  double row_of_height(int foot, double height_m) const;
  // First absolute pixel column whose time interval meets frame f, and one past the last.
  int first_column_of_frame(int frame) const;
  int end_column_of_frame(int frame) const;
};

// Precondition: input and options passed the checks of render_trajectory_image.
TrajectoryLayout trajectory_layout(const TrajectoryInput& input, const TrajectoryImageOptions& options);

// Per column of t: the range [lo, hi] of the piecewise-linear curve through
// (f + 0.5, values[f]) (constant beyond the end frames) over the column's frame interval.
// Adjacent columns share their boundary value, so drawn ranges join up. O(frames + columns).
void column_envelope(const std::vector<double>& values, const TimeColumns& t, std::vector<float>* lo,
                     std::vector<float>* hi);

// Per column of t: how strongly flagged it is, in [0, 1]: the covered part of the column's
// interval times max(1, frames per column), so a column holding one whole flagged frame is
// fully flagged and a column a short clip's frame only partly covers is partly (its edge
// antialiased). Empty flags give zeros. O(frames + columns).
void column_flags(const std::vector<bool>& flags, const TimeColumns& t, std::vector<float>* strength);

// Draws the whole picture into canvas (resized to the options' size).
void draw_trajectory(Canvas& canvas, const TrajectoryInput& input, const TrajectoryImageOptions& options);

}  // namespace footfall::io::trajectory_detail
