// Resampling a motion to another frame rate.
//
// Frame-count rule (docs/conventions.md, "Resampling"): with N source frames at frame time
// dt_s (last frame at T = (N - 1) * dt_s) and dt_out = 1 / fps_out,
//   - same rate: when fps_out is within kSameRateTolerance (relative) of the source's rate
//     1 / dt_s, the source is returned unchanged, frames and frame time bit for bit: a
//     header's rounded frame time ("Frame Time: 0.0333333" for 30 fps) is its own rate;
//   - otherwise the output samples the source at times k * dt_out, k = 0 .. K - 1, with
//     K = floor((T + tol) / dt_out) + 1 and tol = min(kSameRateTolerance * T, dt_out / 2):
//     every grid time up to the last source frame, where a grid time past it by no more
//     than a rounded rate accumulates over the clip (at most half an output frame) counts
//     as the last frame and samples it. So halving a "0.0083333" (120 fps) clip of 4511
//     frames gives 2256, as halving an exact one does.
// Between two source frames, local rotations are slerped (shortest arc) and local
// translations lerped; frame 0 is kept exactly. The skeleton is unchanged, so any skeleton
// valid for the source is valid for the result.
#pragma once

#include "core/error.h"
#include "core/motion.h"

namespace footfall::core {

// Relative difference of two frame rates below which they are the same rate.
constexpr double kSameRateTolerance = 1e-4;

// Errors: InvalidArgument when fps_out is not finite and > 0, or the source has no frames;
// TooLarge when the output would exceed 2e9 frames.
Result<Motion> resample_motion(const Motion& source, double fps_out);

}  // namespace footfall::core
