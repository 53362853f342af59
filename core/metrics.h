// Distortion metrics: per-frame penetration / floating / sliding / drift flags, published
// measures (GMD foot-skating ratio, PhysDiff Penetrate / Float / Skate) and per-clip
// statistics, for a source clip on its own and for a retargeted clip against its source.
//
// All inputs are normalised: world space, metres, Y up; frame_time_s > 0. The retargeted
// clip must have the source's topology, so the same LegChains index both poses, and the
// same frame count (asserted). docs/metrics.md defines every quantity precisely and gives
// the reasons for the default thresholds (MetricThresholds in core/contacts.h).
//
// Retargeted clips are judged against the SCALED SOURCE, never against y = 0: only the
// distortion that retargeting introduced is flagged. Each source foot point p has a contact
// level c_p (FootContacts); the target's floor is the source floor scaled about g (the
// height the retargeting scaled about, RetargetReference::ground_height_m), and the target
// point's contact level is that floor plus foot_scale * (c_p - source floor). Its expected
// height in frame f is its contact level plus scale * (y_source(p, f) - c_p); its expected
// horizontal velocity is scale times the source's; its root (pelvis) is expected to move by
// scale times the source root's displacement since frame 0. Uniform scaling about g meets
// every expectation exactly.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/contacts.h"
#include "core/kinematics.h"
#include "core/leg_chain.h"
#include "core/skeleton.h"

namespace footfall::core {

struct FrameFlags {
  bool penetration = false;
  bool floating = false;
  bool sliding = false;
  bool drift = false;
  bool distorted() const { return penetration || floating || sliding || drift; }
};

// The quantities behind the flags, per frame (all >= 0).
struct FrameQuantities {
  double penetration_m = 0.0;  // deepest foot point below its reference
  double floating_m = 0.0;     // highest planted foot above its reference (0 without contact)
  double sliding_m_s = 0.0;    // fastest planted foot's horizontal speed error (0 without contact)
  double drift_m = 0.0;        // root's horizontal distance from the scaled source path
};

// Statistics of one quantity over the frames where it is defined (samples of them).
struct QuantityStats {
  int samples = 0;
  double mean = 0.0;
  double p99 = 0.0;   // 99th percentile, linear interpolation
  double max = 0.0;
};

struct FlagStats {
  int frames = 0;       // frames with the flag set
  double share = 0.0;   // frames / num_frames (0 for an empty clip)
};

// Published measures, adapted to joint skeletons as docs/metrics.md describes.
struct PublishedMeasures {
  // GMD / MDM-evaluation foot-skating ratio: share of adjacent frame pairs in which a foot
  // is below skating_height_m in both frames while moving horizontally faster than
  // skating_speed_m_s (instantaneous and averaged over skating_window_s).
  double foot_skating_ratio = 0.0;
  // PhysDiff: mean over frames, in millimetres, of the lowest foot point's depth below the
  // ground (Penetrate), its height above the ground (Float), and of the horizontal
  // displacement of foot points in contact in two adjacent frames (Skate); Phys-Err = sum.
  double penetrate_mm = 0.0;
  double float_mm = 0.0;
  double skate_mm = 0.0;
  double phys_err_mm = 0.0;
  // The foot-skating ratio and Skate again, with their length thresholds (skating height,
  // skating speed, the PhysDiff tolerance) scaled to the body's leg length: multiplied by
  // `scale`, the judged body's leg length over the source's (1 for a source). A uniformly
  // scaled copy of a clip then has the clip's ratio and `scale` times its Skate, so the
  // values compare across bodies; the published thresholds, made for adult bodies, count a
  // small body's skating less.
  double foot_skating_ratio_leg_scaled = 0.0;
  double skate_leg_scaled_mm = 0.0;
  // That Skate over planted points only: a foot point counts in a pair of frames when it is
  // within the (leg-scaled) tolerance and the source has it in contact in both frames
  // (FootContacts). What Skate counts beyond it is points near the ground but moving too
  // fast for the contact rule (heel strike, toe-off), which a lock of the planted feet
  // leaves alone.
  double skate_planted_leg_scaled_mm = 0.0;
};

struct ClipMetrics {
  int num_frames = 0;
  double frame_time_s = 0.0;
  double scale = 1.0;          // 1 for a source measured on its own
  FootContacts contacts;       // detected on the source
  std::vector<FrameFlags> flags;
  std::vector<FrameQuantities> quantities;

  FlagStats penetration, floating, sliding, drift;
  FlagStats distorted;          // frames with any flag

  // Penetration and drift over all frames; floating and sliding over frames with a contact.
  QuantityStats penetration_m, floating_m, sliding_m_s, drift_m;

  PublishedMeasures published;

  // Horizontal path length of the target over the source's (root = pelvis joint; feet =
  // ankles, mean of both), sampled every 0.1 s: the paper's similar-quadrilateral claim
  // says both equal scale. Empty for the source, or when the source path is under 1 cm.
  std::optional<double> root_path_ratio;
  std::optional<double> foot_path_ratio;
};

// How the retargeted clip is expected to relate to its source.
struct RetargetReference {
  double scale = 1.0;             // target leg length / source leg length (> 0)
  double ground_height_m = 0.0;   // the height the retargeting scaled about vertically
  // Target foot size / source foot size: how far each foot point's planted height above
  // the floor scales (an ankle joint sits higher above the sole on a bigger foot). Unset:
  // measured from the poses (measure_foot_scale); equals scale for uniform scaling.
  std::optional<double> foot_scale;
};

// Ratio of target to source ankle-to-toe-tip distance (toe joint where there is no tip) at
// frame 0, mean of both feet; fallback when no foot has both points.
double measure_foot_scale(const GlobalPoses& source, const GlobalPoses& target, const FootPointJoints& joints,
                          double fallback);

// The joint whose horizontal path is "the root" for drift: the nearest common ancestor of
// the two hip joints (CMU and Bandai Namco: Hips, not Bandai's static joint_Root). Falls
// back to joint 0 when a hip is missing.
int pelvis_joint(const Skeleton& skeleton, const LegChains& legs);

// The source's own distortion against its own floor: penetration = a point more than
// penetration_m below its contact level; floating / sliding = a planted foot's lowest
// contact point above its contact level / moving horizontally. Drift is never flagged.
// floor_height_m: world y of the floor (e.g. from a floor estimate).
ClipMetrics measure_source(const GlobalPoses& source, double frame_time_s, const LegChains& legs,
                           double floor_height_m, const MetricThresholds& thresholds = {});

// Distortion a retargeting introduced, judged against the scaled source (see the top of
// this file). source_contacts must come from detect_contacts on source (or from
// measure_source(...).contacts), so one detection serves many targets.
// Precondition (asserted): target has source's frame count and joint count.
ClipMetrics measure_retarget(const GlobalPoses& source, const FootContacts& source_contacts,
                             const GlobalPoses& target, double frame_time_s, int pelvis,
                             const RetargetReference& reference,
                             const MetricThresholds& thresholds = {});

// Caller-owned scratch for measure_retarget_into: sample buffers kept between calls, so a
// warm worker does not allocate (for a long clip, fresh buffers cost page faults on every
// call). Contents are meaningless between calls; one per thread.
struct MetricsScratch {
  std::vector<double> penetration_m, floating_m, sliding_m_s, drift_m;
  std::vector<double> speed_m_s;
  std::vector<std::uint8_t> skating;
};

// measure_retarget into a caller-owned result whose storage is reused (a worker measuring
// many targets). Every field of *out is overwritten; the result equals measure_retarget's.
// scratch may be null.
void measure_retarget_into(const GlobalPoses& source, const FootContacts& source_contacts,
                           const GlobalPoses& target, double frame_time_s, int pelvis,
                           const RetargetReference& reference, const MetricThresholds& thresholds,
                           ClipMetrics* out, MetricsScratch* scratch = nullptr);
// The same from packed tracks (core/kinematics.h) of both clips, which must hold at least
// metric_joints(source_contacts, pelvis) (asserted): the same values, so the same result bit
// for bit, with a pass over the frames that reads a few hundred contiguous bytes per frame
// instead of scattered lines of whole-skeleton poses. The fast path for a clip beyond cache:
// retarget_into returns the target's tracks, gather_tracks the source's once per clip.
void measure_retarget_into(const JointTracks& source, const FootContacts& source_contacts,
                           const JointTracks& target, double frame_time_s, int pelvis,
                           const RetargetReference& reference, const MetricThresholds& thresholds,
                           ClipMetrics* out, MetricsScratch* scratch = nullptr);

// The joints of the target that measure_retarget reads: the pelvis and the source's foot
// points. Only these need forward kinematics (forward_kinematics_tracks).
std::vector<int> metric_joints(const FootContacts& source_contacts, int pelvis);

// Statistics of samples (reordered). Empty input gives all zeros.
QuantityStats summarise(std::vector<double>* samples);

}  // namespace footfall::core
