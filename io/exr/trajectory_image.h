// The trajectory image: the paper's Fig. 7 for every clip. A picture to look at (any EXR
// viewer; `oiiotool in.exr --ch R,G,B --colorconvert linear sRGB -o out.png` for a PNG), not
// data to train on. docs/formats.md shows one.
//
// Dark background, light grid, from the top:
//   title, and the clip's length in frames and seconds;
//   two time panels, the left foot's then the right's: heel and toe height above the
//         ground (metres) over time (seconds, left to right, the whole clip across the
//         width: each pixel column is one slice of time and shows the range of each curve
//         within it, so a long clip compresses rather than tangles). Under each, a strip
//         that is green over the columns holding contact frames of that foot;
//   a strip that is red over the columns holding distorted frames (also tinted red in the
//         time panels), and the time axis labelled in seconds;
//   the top view: heel paths seen from above, horizontal = along the clip's main direction
//         of travel, vertical = across it (the walker's left up), equal scale except that a
//         narrow path may be stretched across by up to 4x (the label says so); a green dot
//         per stance where the result's heel stood, distorted frames' result path in red;
//   a legend.
// The main direction of travel is the first principal axis of the root's horizontal path
// (x, z), signed so that the clip moves left to right; +x for a clip that stands still.
// Curves: source (already scaled) as translucent bands, blue for the left foot and violet
// for the right; retargeted as thin lines on top, orange (left) and yellow (right); heel
// (= ankle) thicker than toe.
// Pixels are scene-linear Rec.709 RGB (half by default): colours are chosen in sRGB and
// linearised, so a viewer (or oiiotool's sRGB PNG conversion) shows them as designed.
// Cost: O(frames + pixels); no per-frame allocation.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/error.h"
#include "io/exr/exr_options.h"

namespace footfall::io {

// One foot's points over the clip, world space, metres, Y up: one entry per frame.
struct FootTrajectory {
  std::vector<Eigen::Vector3d> heel_m;  // the ankle joint
  std::vector<Eigen::Vector3d> toe_m;   // the toe tip; may be empty (then not drawn)
};

struct TrajectoryInput {
  std::vector<Eigen::Vector3d> root_m;      // per frame; sets the direction of travel
  std::array<FootTrajectory, 2> source;     // [0] left, [1] right (core::Side order)
  std::array<FootTrajectory, 2> retargeted;
  std::array<std::vector<bool>, 2> contact; // per foot, per frame; may be empty
  std::vector<bool> distorted;              // per frame; may be empty
  std::string title;                        // drawn top left; printable ASCII, else '?'
  // World Y of the ground, metres: the time panels plot y - ground_y_m, "height above the
  // ground" (the source is scaled about this height, so it is the ground of both).
  double ground_y_m = 0.0;
  // Seconds per frame, for the time axis. 0 = unknown: the axis is labelled in frames.
  double frame_time_s = 0.0;
};

struct TrajectoryImageOptions {
  int width = 640;    // 256..8192
  int height = 400;   // 200..8192
  ExrPixelType pixel = ExrPixelType::Half;
  ExrCompression compression = ExrCompression::Zip;
  ExrWriteVia write_via = ExrWriteVia::TempFile;
};

// Linear RGB pixels, row-major, top row first: rgb[(y * width + x) * 3 + c].
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;
};

// Unit horizontal direction (x, z) of the clip's main travel, as described above.
// Precondition: none; an empty path gives +x.
Eigen::Vector2d main_travel_direction(const std::vector<Eigen::Vector3d>& root_m);

// Draws the image. Errors: InvalidArgument when the per-frame arrays disagree in length
// (every non-empty array must have root_m.size() entries, heels must not be empty), the
// size is out of range, or ground_y_m or frame_time_s is not finite or frame_time_s < 0;
// NonFinite for a NaN or infinite point.
core::Result<RgbImage> render_trajectory_image(const TrajectoryInput& input,
                                               const TrajectoryImageOptions& options = {});

// Draws and encodes the image: the bytes of a single-part RGB OpenEXR file (header
// attributes footfall:kind = "trajectoryImage", footfall:title), for callers that assemble
// parts or write the bytes themselves. Errors: as render_trajectory_image, and Io.
// Never throws; thread safe (each thread keeps its drawing buffers between calls).
core::Result<std::string> encode_trajectory_image(const TrajectoryInput& input,
                                                  const TrajectoryImageOptions& options = {});

// Draws and writes the image as a single-part RGB OpenEXR file (temporary name, then
// rename). Errors: as encode_trajectory_image, with path as the file. Never throws; thread
// safe.
core::Status write_trajectory_image(const std::string& path, const TrajectoryInput& input,
                                    const TrajectoryImageOptions& options = {});

}  // namespace footfall::io
