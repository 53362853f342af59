#include "core/resample.h"

#include <algorithm>
#include <cmath>

namespace footfall::core {

Result<Motion> resample_motion(const Motion& source, double fps_out) {
  if (!std::isfinite(fps_out) || !(fps_out > 0.0)) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0, "resample frame rate must be a positive number");
  }
  if (source.num_frames <= 0) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0, "cannot resample a motion without frames");
  }
  const double dt_out = 1.0 / fps_out;
  if (std::abs(fps_out * source.frame_time_s - 1.0) <= kSameRateTolerance) return source;

  const double last_time_s = (source.num_frames - 1) * source.frame_time_s;
  // Grid times k * dt_out <= last_time_s + tolerance (see the header's frame-count rule).
  const double tolerance_s = std::min(kSameRateTolerance * last_time_s, 0.5 * dt_out);
  const double span = (last_time_s + tolerance_s) * fps_out;
  if (!(span < 2.0e9)) {
    return make_error(ErrorCode::TooLarge, "", 0, 0, "resampled motion would have too many frames");
  }
  const int frames_out = static_cast<int>(std::floor(span)) + 1;
  const int joints = source.num_joints;

  Motion out;
  out.frame_time_s = dt_out;
  out.resize(frames_out, joints);
  for (int k = 0; k < frames_out; ++k) {
    // Source position of output frame k, in source frames.
    const double s = std::min(k * dt_out / source.frame_time_s, static_cast<double>(source.num_frames - 1));
    int f0 = static_cast<int>(std::floor(s));
    if (f0 >= source.num_frames - 1) f0 = std::max(0, source.num_frames - 2);
    const int f1 = std::min(f0 + 1, source.num_frames - 1);
    const double w = std::clamp(s - f0, 0.0, 1.0);
    for (int j = 0; j < joints; ++j) {
      const Eigen::Quaterniond& q0 = source.rotation(f0, j);
      const Eigen::Quaterniond& q1 = source.rotation(f1, j);
      // Eigen's slerp takes the shorter arc.
      out.rotation(k, j) = (w == 0.0) ? q0 : (w == 1.0 ? q1 : q0.slerp(w, q1).normalized());
      out.translation(k, j) = (1.0 - w) * source.translation(f0, j) + w * source.translation(f1, j);
    }
  }
  return out;
}

}  // namespace footfall::core
