#include "core/retarget_invariants.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/contacts.h"
#include "core/kinematics.h"
#include "core/rotation.h"

namespace footfall::core {
namespace {

constexpr double kTinyLength_m = 1e-12;

// Angle between two vectors, accurate near 0 and 180 degrees (atan2 form).
double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return rad_to_deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

// Rotation vector (axis * angle, radians) of a unit quaternion, the shorter way round.
Eigen::Vector3d rotation_vector(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-300) return 2.0 * q.vec();
  return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

// Peak and 99th percentile of the knees' angular acceleration (InvariantSummary), from the
// knee's rotation relative to its parent, the hip joint: local(f, side). samples: scratch.
template <typename Local>
std::array<double, 2> knee_acceleration_deg_s2(int frames, double frame_time_s, Local local,
                                               std::vector<double>* samples) {
  samples->clear();
  if (frames < 3 || !(frame_time_s > 0.0)) return {0.0, 0.0};
  for (size_t side = 0; side < 2; ++side) {
    Eigen::Quaterniond prev = local(0, side), cur = local(1, side);
    Eigen::Vector3d w_prev = rotation_vector(cur * prev.conjugate());
    for (int f = 1; f + 1 < frames; ++f) {
      const Eigen::Quaterniond next = local(f + 1, side);
      const Eigen::Vector3d w_next = rotation_vector(next * cur.conjugate());
      samples->push_back(rad_to_deg((w_next - w_prev).norm()) / (frame_time_s * frame_time_s));
      w_prev = w_next;
      cur = next;
    }
  }
  const double peak = *std::max_element(samples->begin(), samples->end());
  return {peak, percentile_in_place(samples, 99.0)};
}

// The measurement over globals the caller has: pos(f, j) / rot(f, j) give joint j's
// global position / rotation of the source (src_*) and the result (tgt_*) in frame f.
template <typename SrcPos, typename SrcRot, typename TgtPos, typename TgtRot>
void measure(const LegChains& legs, const RetargetResult& result, int frames, double ground_height_m,
             SrcPos src_pos, SrcRot src_rot, TgtPos tgt_pos, TgtRot tgt_rot, RetargetInvariants* out) {
  out->scale = result.scale;
  out->frames.resize(static_cast<size_t>(frames));
  InvariantSummary& s = out->summary;
  s = InvariantSummary{};
  s.frames = frames;
  double sum_dir = 0.0, sum_foot = 0.0;
  int reachable_count = 0;
  const int left_toe = legs.left().toe_tip >= 0 ? legs.left().toe_tip : legs.left().ankle;
  const int right_toe = legs.right().toe_tip >= 0 ? legs.right().toe_tip : legs.right().ankle;
  for (int f = 0; f < frames; ++f) {
    bool any_unreachable = false;
    for (size_t side = 0; side < 2; ++side) {
      const LegChain& leg = legs.legs[side];
      LegInvariantFrame& lf = out->frames[static_cast<size_t>(f)][side];
      lf = LegInvariantFrame{};
      const Eigen::Vector3d l_src = src_pos(f, leg.ankle) - src_pos(f, leg.hip);
      const Eigen::Vector3d l_tgt = tgt_pos(f, leg.ankle) - tgt_pos(f, leg.hip);
      const double d_src = l_src.norm(), d_tgt = l_tgt.norm();
      if (d_src < kTinyLength_m) {
        const bool both_tiny = d_tgt < kTinyLength_m;
        lf.direction_error_deg = both_tiny ? 0.0 : 180.0;
        lf.length_ratio = both_tiny ? result.scale : d_tgt / kTinyLength_m;
      } else {
        lf.direction_error_deg = d_tgt < kTinyLength_m ? 180.0 : angle_deg(l_src, l_tgt);
        lf.length_ratio = d_tgt / d_src;
      }
      lf.foot_orientation_error_deg = rad_to_deg(rotation_angle_between(src_rot(f, leg.ankle), tgt_rot(f, leg.ankle)));
      lf.reachable = static_cast<size_t>(f) < result.legs.size() ? result.legs[static_cast<size_t>(f)][side].reachable
                                                                 : true;
      s.max_direction_error_all_deg = std::max(s.max_direction_error_all_deg, lf.direction_error_deg);
      if (!lf.reachable) {
        any_unreachable = true;
        ++s.unreachable_leg_frames;
        continue;
      }
      ++reachable_count;
      sum_dir += lf.direction_error_deg;
      sum_foot += lf.foot_orientation_error_deg;
      s.max_direction_error_deg = std::max(s.max_direction_error_deg, lf.direction_error_deg);
      s.max_length_ratio_error = std::max(s.max_length_ratio_error, std::abs(lf.length_ratio - result.scale));
      s.max_foot_orientation_error_deg = std::max(s.max_foot_orientation_error_deg, lf.foot_orientation_error_deg);
    }
    if (any_unreachable) ++s.unreachable_frames;
    // Eq. 6's D: the lower toe point's height above the ground (lowest_toe_heights_m).
    const double d_source = std::min(src_pos(f, left_toe).y(), src_pos(f, right_toe).y()) - ground_height_m;
    const double d_target = std::min(tgt_pos(f, left_toe).y(), tgt_pos(f, right_toe).y()) - ground_height_m;
    s.source_min_toe_height_m = f == 0 ? d_source : std::min(s.source_min_toe_height_m, d_source);
    s.target_min_toe_height_m = f == 0 ? d_target : std::min(s.target_min_toe_height_m, d_target);
  }
  if (reachable_count > 0) {
    s.mean_direction_error_deg = sum_dir / reachable_count;
    s.mean_foot_orientation_error_deg = sum_foot / reachable_count;
  }
  std::vector<double> samples;
  const double dt = result.motion.frame_time_s;
  // The knee's rotation relative to its parent, the hip joint, from globals rot(f, joint).
  const auto knee_local = [&](const auto& rot) {
    return [&legs, &rot](int f, size_t side) {
      const LegChain& leg = legs.legs[side];
      return Eigen::Quaterniond(rot(f, leg.hip).conjugate() * rot(f, leg.knee));
    };
  };
  const std::array<double, 2> src_knee = knee_acceleration_deg_s2(frames, dt, knee_local(src_rot), &samples);
  const std::array<double, 2> tgt_knee = knee_acceleration_deg_s2(frames, dt, knee_local(tgt_rot), &samples);
  s.source_knee_peak_acceleration_deg_s2 = src_knee[0];
  s.source_knee_p99_acceleration_deg_s2 = src_knee[1];
  s.target_knee_peak_acceleration_deg_s2 = tgt_knee[0];
  s.target_knee_p99_acceleration_deg_s2 = tgt_knee[1];
}

}  // namespace

RetargetInvariants measure_invariants(const Clip& source, const LegChains& legs, const RetargetResult& result,
                                      double ground_height_m) {
  assert(result.motion.num_frames == source.motion.num_frames);
  assert(result.skeleton.num_joints() == source.skeleton.num_joints());
  const GlobalPoses src = forward_kinematics(source.skeleton, source.motion);
  const GlobalPoses tgt = forward_kinematics(result.skeleton, result.motion);
  RetargetInvariants out;
  measure(
      legs, result, source.motion.num_frames, ground_height_m, [&](int f, int j) -> const Eigen::Vector3d& { return src.position(f, j); },
      [&](int f, int j) -> const Eigen::Quaterniond& { return src.rotation(f, j); },
      [&](int f, int j) -> const Eigen::Vector3d& { return tgt.position(f, j); },
      [&](int f, int j) -> const Eigen::Quaterniond& { return tgt.rotation(f, j); }, &out);
  return out;
}

void measure_invariants_into(const JointTracks& source, const JointTracks& target, const LegChains& legs,
                             const RetargetResult& result, double ground_height_m, RetargetInvariants* out) {
  assert(source.num_frames == target.num_frames);
  // Slot lookup per joint, once: the tracks' slot order is theirs.
  const int n = 1 + std::max({legs.left().hip, legs.left().knee, legs.left().ankle, legs.left().toe_tip,
                              legs.right().hip, legs.right().knee, legs.right().ankle, legs.right().toe_tip});
  std::vector<int> src_slot(static_cast<size_t>(n), -1), tgt_slot(static_cast<size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    src_slot[static_cast<size_t>(j)] = source.slot(j);
    tgt_slot[static_cast<size_t>(j)] = target.slot(j);
  }
  for (int j : {legs.left().hip, legs.left().knee, legs.left().ankle, legs.right().hip, legs.right().knee,
                legs.right().ankle}) {
    assert(src_slot[static_cast<size_t>(j)] >= 0 && tgt_slot[static_cast<size_t>(j)] >= 0);
    (void)j;
  }
  const auto ss = [&](int j) { return src_slot[static_cast<size_t>(j)]; };
  const auto ts = [&](int j) { return tgt_slot[static_cast<size_t>(j)]; };
  measure(
      legs, result, source.num_frames, ground_height_m,
      [&](int f, int j) -> const Eigen::Vector3d& { return source.position(f, ss(j)); },
      [&](int f, int j) -> const Eigen::Quaterniond& { return source.rotation(f, ss(j)); },
      [&](int f, int j) -> const Eigen::Vector3d& { return target.position(f, ts(j)); },
      [&](int f, int j) -> const Eigen::Quaterniond& { return target.rotation(f, ts(j)); }, out);
}

}  // namespace footfall::core
