#include "core/leg_ik.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace footfall::core {
namespace {

constexpr double kTinyLength = 1e-12;   // below this a length counts as zero
constexpr double kRelativeTolerance = 1e-9;

// Unit vector along v, or fallback when v is (nearly) zero.
Eigen::Vector3d normalized_or(const Eigen::Vector3d& v, double min_norm, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > min_norm ? Eigen::Vector3d(v / n) : fallback;
}

// Orthonormal frame whose first two columns are a and b (a, b unit and perpendicular).
Eigen::Matrix3d frame_of(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Matrix3d m;
  m.col(0) = a;
  m.col(1) = b;
  m.col(2) = a.cross(b);
  return m;
}

Eigen::Vector3d given_hint(void* context) { return *static_cast<const Eigen::Vector3d*>(context); }

}  // namespace

LegIkResult solve_leg_ik(const LegPose& pose, const Eigen::Vector3d& target_world_m,
                         const Eigen::Vector3d& bend_axis_hint_world) {
  assert(bend_axis_hint_world.allFinite());
  Eigen::Vector3d hint = bend_axis_hint_world;
  return solve_leg_ik(pose, target_world_m, &given_hint, &hint);
}

LegIkResult solve_leg_ik(const LegPose& pose, const Eigen::Vector3d& target_world_m,
                         Eigen::Vector3d (*bend_axis_hint)(void* context), void* context) {
  assert(pose.hip_world_m.allFinite() && pose.knee_world_m.allFinite() &&
         pose.ankle_world_m.allFinite() && target_world_m.allFinite());
  LegIkResult out;
  out.hip_global = pose.hip_global;
  out.knee_global = pose.knee_global;
  out.knee_world_m = pose.knee_world_m;
  out.ankle_world_m = pose.ankle_world_m;

  const Eigen::Vector3d& hip = pose.hip_world_m;
  const Eigen::Vector3d thigh = pose.knee_world_m - hip;
  const Eigen::Vector3d shin = pose.ankle_world_m - pose.knee_world_m;
  const Eigen::Vector3d leg_old = pose.ankle_world_m - hip;
  const double l_up = thigh.norm();
  const double l_down = shin.norm();
  const double l_sum = l_up + l_down;

  const Eigen::Vector3d to_target = target_world_m - hip;
  const double d_req = to_target.norm();
  out.requested_length_m = d_req;
  const double tol = kRelativeTolerance * std::max(l_sum, 1.0);

  // Direction of the new leg vector. Target at the hip: keep the pose's direction.
  const Eigen::Vector3d thigh_dir_old = normalized_or(thigh, kTinyLength, -Eigen::Vector3d::UnitY());
  // (The fallback is only evaluated when needed: normalized_or(to_target, ...) computes the
  // same d_req and quotient.)
  const Eigen::Vector3d u = d_req > kTinyLength ? Eigen::Vector3d(to_target / d_req)
                                                : normalized_or(leg_old, kTinyLength, thigh_dir_old);

  if (l_sum <= kTinyLength) {
    // No leg at all: nothing can move.
    out.achieved_length_m = 0.0;
    out.reached = d_req <= tol;
    return out;
  }

  if (l_up <= kTinyLength || l_down <= kTinyLength) {
    // One bone has zero length: the leg is a rigid segment of fixed length that only turns.
    const double length = leg_old.norm();
    const Eigen::Quaterniond turn =
        Eigen::Quaterniond::FromTwoVectors(normalized_or(leg_old, kTinyLength, u), u).normalized();
    out.hip_global = (turn * pose.hip_global).normalized();
    out.knee_global = (turn * pose.knee_global).normalized();
    out.knee_world_m = hip + turn * thigh;
    out.ankle_world_m = hip + turn * leg_old;
    out.achieved_length_m = length;
    out.reached = std::abs(d_req - length) <= tol;
    return out;
  }

  // Eq. 3 target length, clamped to what the two bones can span.
  const double d_min = std::abs(l_up - l_down);
  const double d = std::clamp(d_req, d_min, l_sum);
  out.reached = d_req >= d_min - tol && d_req <= l_sum + tol;
  out.achieved_length_m = d;

  // Angle at the hip between thigh and leg vector, from the law of cosines (the knee's
  // inner angle alpha of Eq. 4 follows from the same triangle). A zero-length leg vector
  // (equal bones folded onto the hip) leaves the thigh along u.
  const double denom = 2.0 * l_up * d;
  const double cos_hip =
      denom > kTinyLength ? std::clamp((l_up * l_up + d * d - l_down * l_down) / denom, -1.0, 1.0) : 1.0;
  const double sin_hip = std::sqrt(std::max(0.0, 1.0 - cos_hip * cos_hip));

  // Hinge axis of the pose: thigh x shin; for a straight leg, the caller's hint.
  const Eigen::Vector3d cross_old = thigh.cross(shin);
  Eigen::Vector3d hinge_old;
  const double cross_old_norm = cross_old.norm();  // normalized() divides by this same value
  if (cross_old_norm > kRelativeTolerance * l_up * l_down) {
    hinge_old = cross_old / cross_old_norm;
  } else {
    const Eigen::Vector3d bend_axis_hint_world = bend_axis_hint(context);
    assert(bend_axis_hint_world.allFinite());
    const Eigen::Vector3d h = bend_axis_hint_world - bend_axis_hint_world.dot(thigh_dir_old) * thigh_dir_old;
    hinge_old = normalized_or(h, kRelativeTolerance * std::max(bend_axis_hint_world.norm(), kTinyLength),
                              thigh_dir_old.unitOrthogonal());
  }

  // Pole: the pose's knee, seen from the new leg-vector line.
  const Eigen::Vector3d knee_rel = pose.knee_world_m - hip;
  const Eigen::Vector3d pole_raw = knee_rel - knee_rel.dot(u) * u;
  Eigen::Vector3d pole;
  const double pole_raw_norm = pole_raw.norm();
  if (pole_raw_norm > kRelativeTolerance * l_up) {
    pole = pole_raw / pole_raw_norm;
  } else {
    // The knee lies on the line: bend so the hinge stays as close to the pose's as it can.
    pole = normalized_or(u.cross(hinge_old), kRelativeTolerance, u.unitOrthogonal());
  }
  const Eigen::Vector3d hinge_new = pole.cross(u).normalized();

  const Eigen::Vector3d thigh_dir_new = (cos_hip * u + sin_hip * pole).normalized();
  const Eigen::Vector3d knee_new = hip + l_up * thigh_dir_new;
  const Eigen::Vector3d ankle_new = hip + d * u;
  const Eigen::Vector3d shin_dir_new = normalized_or(ankle_new - knee_new, kTinyLength, thigh_dir_new);

  // Hip: the frame (thigh, hinge) of the pose goes to the new (thigh, hinge), which fixes
  // the thigh's twist along with its direction (Eq. 5 rotates by beta about L' x L).
  const Eigen::Matrix3d rot_hip =
      frame_of(thigh_dir_new, hinge_new) * frame_of(thigh_dir_old, hinge_old).transpose();
  const Eigen::Quaterniond q_hip = Eigen::Quaterniond(rot_hip).normalized();

  // Knee: a pure hinge rotation about the new axis takes the turned shin to the new shin.
  const Eigen::Vector3d shin_turned = q_hip * normalized_or(shin, kTinyLength, thigh_dir_old);
  const double phi = std::atan2(hinge_new.dot(shin_turned.cross(shin_dir_new)), shin_turned.dot(shin_dir_new));
  const Eigen::Quaterniond q_knee(Eigen::AngleAxisd(phi, hinge_new));

  out.hip_global = (q_hip * pose.hip_global).normalized();
  out.knee_global = (q_knee * q_hip * pose.knee_global).normalized();
  out.knee_world_m = knee_new;
  out.ankle_world_m = ankle_new;
  return out;
}

}  // namespace footfall::core
