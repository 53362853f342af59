// The invariants of lower-limb-vector retargeting, measured on a result.
//
// From the source clip and a RetargetResult, per frame and leg: how far the target's leg
// vector (hip -> ankle, world space) turned away from the source's, the ratio of their
// lengths (the method keeps it equal to `scale`), and how far the foot's (ankle joint's)
// global orientation moved. Plus summaries over the clip, and the knees' angular
// acceleration beside the source's. These are checks of the method, not distortion metrics
// (core/metrics.h measures floating, sliding and so on). ContactLock departs from the
// limb-vector invariants on purpose while a foot is locked (docs/method.md).
#pragma once

#include <array>
#include <vector>

#include "core/clip.h"
#include "core/kinematics.h"
#include "core/leg_chain.h"
#include "core/retarget.h"

namespace footfall::core {

struct LegInvariantFrame {
  double direction_error_deg = 0.0;         // angle between source and target leg vectors
  double length_ratio = 0.0;                // |L'_i| / |L_i|
  double foot_orientation_error_deg = 0.0;  // angle between source and target ankle globals
  bool reachable = true;                    // as the result flagged it
};

// Statistics over the leg-frames the result flagged reachable (both legs of every frame).
struct InvariantSummary {
  int frames = 0;
  int unreachable_frames = 0;      // frames with at least one unreachable leg
  int unreachable_leg_frames = 0;  // leg-frames flagged unreachable
  double max_direction_error_deg = 0.0;
  double mean_direction_error_deg = 0.0;
  double max_length_ratio_error = 0.0;   // max |length_ratio - scale|
  double max_foot_orientation_error_deg = 0.0;
  double mean_foot_orientation_error_deg = 0.0;
  // Over every leg-frame, reachable or not:
  double max_direction_error_all_deg = 0.0;
  // Eq. 6: lowest toe-tip height above the ground over the clip, source and target.
  double source_min_toe_height_m = 0.0;
  double target_min_toe_height_m = 0.0;
  // Knee angular acceleration, degrees per second squared, over every frame with both
  // neighbours and both legs: the peak and the 99th percentile, source and target. The knee's
  // rotation relative to its thigh (hip global^-1 * knee global), its change from frame to
  // frame as a rotation vector in the thigh's frame (over the frame time: the angular
  // velocity), and the change of that over the frame time. A pop in the knee shows here.
  double source_knee_peak_acceleration_deg_s2 = 0.0;
  double source_knee_p99_acceleration_deg_s2 = 0.0;
  double target_knee_peak_acceleration_deg_s2 = 0.0;
  double target_knee_p99_acceleration_deg_s2 = 0.0;
};

struct RetargetInvariants {
  double scale = 1.0;
  std::vector<std::array<LegInvariantFrame, 2>> frames;  // per frame, indexed by Side
  InvariantSummary summary;
};

// Measures result against source. Preconditions (asserted): result came from
// retarget(source, legs, ...), so skeletons, legs and frame counts agree.
// Degenerate leg vectors never give NaN: a source leg vector shorter than 1e-12 m has
// direction error 0 and length ratio `scale` if the target's is as short, else direction
// error 180 and ratio |L'| / 1e-12.
RetargetInvariants measure_invariants(const Clip& source, const LegChains& legs, const RetargetResult& result,
                                      double ground_height_m = 0.0);

// The same from packed tracks (core/kinematics.h) of the source and of the result, each
// holding at least limb_vector_source_joints(legs) (asserted): hips, knees, ankles and toe points.
// The same values bit for bit, with no forward kinematics of whole skeletons: the pipeline
// has these tracks from the retargeting (retarget_into) and from the source once per clip.
// *out's storage is reused.
void measure_invariants_into(const JointTracks& source, const JointTracks& target, const LegChains& legs,
                             const RetargetResult& result, double ground_height_m, RetargetInvariants* out);

}  // namespace footfall::core
