// Foot contacts: which foot points touch the ground in which frames of a SOURCE clip.
//
// Each foot has up to three points: the ankle, the toe joint and the toe tip (LegChain).
// Real captures do not put every point at the same height when planted (CMU toe tips can
// sit 4-6 cm below y = 0 on one foot only; Bandai Namco's toe end sites never come within
// 5.7 cm of the floor), so contacts are judged per point against that point's own resting
// height in the clip, not against y = 0. docs/metrics.md defines every quantity.
//
// Inputs are normalised: world space, metres, Y up. The thresholds that drive contacts and
// distortion flags live in MetricThresholds, with documented defaults; all are in metres
// and metres per second, so results do not depend on the frame rate.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/schema.h"
#include "core/kinematics.h"
#include "core/leg_chain.h"

namespace footfall::core {

enum class FootPoint : int { Ankle = 0, Toe = 1, ToeTip = 2 };
inline constexpr int kNumFootPoints = 3;
inline constexpr int kNumFeet = 2;  // indexed by Side

// Per foot (Side), per FootPoint: a joint index into the poses, or -1 where the skeleton
// has no such point. A point whose joint repeats an earlier point of the same foot (a toe
// tip that is the toe joint itself) is -1, so no joint is counted twice.
using FootPointJoints = std::array<std::array<int, kNumFootPoints>, kNumFeet>;
FootPointJoints foot_point_joints(const LegChains& legs);

// Thresholds of contacts, distortion flags and published measures. Defaults are justified
// in docs/metrics.md; the pipeline config mirrors these names.
struct MetricThresholds {
  // --- Contacts (source only) ---
  // A point is in contact when it is at most contact_height_m above its resting height ...
  double contact_height_m = 0.05;
  // ... and its speed (3D, over the velocity window) is below contact_speed_m_s.
  double contact_speed_m_s = 0.30;
  // A point whose resting height is more than this above the floor never counts as in
  // contact (the foot does not reach the floor in this clip, e.g. hanging from a bar).
  double contact_max_rest_height_m = 0.20;
  // Resting height of a point: this percentile (0-100) of its height over the clip.
  double rest_height_percentile = 5.0;
  // Velocities are central differences over +-velocity_half_window_s, rounded to whole
  // frames (at least one frame): 2 frames at 120 fps, 1 frame at 60 or 30 fps.
  double velocity_half_window_s = 1.0 / 60.0;

  // --- Distortion flags ---
  double penetration_m = 0.03;     // point below its expected height and its contact level
  double floating_m = 0.03;        // planted foot above its expected height
  double sliding_speed_m_s = 0.25; // planted foot's horizontal speed error
  double drift_m = 0.05;           // root's horizontal distance from the scaled source path

  // --- Published measures ---
  // Foot-skating ratio (GMD, Karunratanakul et al. 2023): height, speed and averaging window.
  double skating_height_m = 0.05;
  double skating_speed_m_s = 0.50;
  double skating_window_s = 0.25;  // GMD: 5 frames at 20 fps
  // PhysDiff / UHC tolerance for Penetrate and Float (and contact for Skate).
  double physdiff_tolerance_m = 0.005;

  bool operator==(const MetricThresholds&) const = default;
};

// The thresholds a config may set (`metrics:`), with their names and ranges; every other
// threshold keeps its default.
inline constexpr NumberField<MetricThresholds> kMetricThresholdFields[] = {
    {"contact_height_m", &MetricThresholds::contact_height_m, 0.0, 100.0, true},
    {"contact_speed_m_s", &MetricThresholds::contact_speed_m_s, 0.0, 100.0, true},
    {"penetration_m", &MetricThresholds::penetration_m, 0.0, 100.0, true},
    {"floating_m", &MetricThresholds::floating_m, 0.0, 100.0, true},
    {"sliding_speed_m_s", &MetricThresholds::sliding_speed_m_s, 0.0, 100.0, true},
    {"drift_m", &MetricThresholds::drift_m, 0.0, 100.0, true},
};

// Source contacts, per frame, foot and point.
struct FootContacts {
  int num_frames = 0;
  double floor_height_m = 0.0;   // world y of the floor the clip was measured against
  FootPointJoints joints{{{-1, -1, -1}, {-1, -1, -1}}};
  // World y of each point at rest: the rest_height_percentile of its height over the clip.
  std::array<std::array<double, kNumFootPoints>, kNumFeet> rest_height_m{};
  // World y of each point when planted: the median height over its contact frames. Points
  // without contact frames get a fallback (docs/metrics.md): the same point of the other
  // foot if that one has contacts, else the floor.
  std::array<std::array<double, kNumFootPoints>, kNumFeet> contact_height_m{};
  std::array<std::array<int, kNumFootPoints>, kNumFeet> contact_frames{};
  std::vector<std::uint8_t> in_contact;  // [(frame * kNumFeet + foot) * kNumFootPoints + point]

  bool point(int frame, int foot, int point) const {
    return in_contact[(static_cast<size_t>(frame) * kNumFeet + static_cast<size_t>(foot)) * kNumFootPoints +
                      static_cast<size_t>(point)] != 0;
  }
  // Any point of the foot in contact.
  bool foot(int frame, int foot) const;
  // Any point of either foot in contact.
  bool any(int frame) const { return foot(frame, 0) || foot(frame, 1); }
  // Number of frames in which the foot has any point in contact.
  int foot_frames(int foot) const;
};

// Detects contacts on a source clip: point p is in contact in frame f when
//   y(p, f) - rest_height(p) <= contact_height_m  and  |v(p, f)| < contact_speed_m_s
// and rest_height(p) - floor_height_m <= contact_max_rest_height_m.
// poses: world space, metres, Y up. frame_time_s > 0 (asserted; a Clip guarantees it).
// Legs whose ankle is -1 have no points and never contact. Zero frames give empty contacts.
FootContacts detect_contacts(const GlobalPoses& poses, double frame_time_s, const LegChains& legs,
                             double floor_height_m, const MetricThresholds& thresholds = {});

// Velocity of a joint at a frame (world space, m/s): a central difference over
// +-half_window_frames, shortened at the clip's ends; zero for a one-frame clip.
Eigen::Vector3d joint_velocity(const GlobalPoses& poses, int joint, int frame, double frame_time_s,
                               int half_window_frames);
// The half window in frames for a duration: max(1, round(half_window_s / frame_time_s)).
int velocity_half_window_frames(double half_window_s, double frame_time_s);

// The percent-th percentile (0-100, linear interpolation between order statistics) of
// values, which it reorders. Empty input gives 0.
double percentile_in_place(std::vector<double>* values, double percent);

}  // namespace footfall::core
