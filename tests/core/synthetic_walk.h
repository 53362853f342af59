// A humanoid built in code, walking with planted feet, for contact and metric tests.
//
// Skeleton (metres, Y up, walking along +Z): Hips (root) -> LeftUpLeg -> LeftLeg ->
// LeftFoot -> LeftToeBase -> LeftToeEnd (end site), the same on the right, and a spine.
// The motion is built by two-bone IK: the ankles follow planted / swing trajectories and
// the feet stay flat, so during stance every foot point is exactly still.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "core/kinematics.h"
#include "core/leg_chain.h"
#include "core/motion.h"
#include "core/rotation.h"
#include "core/skeleton.h"

namespace footfall::test {

struct WalkParams {
  double fps = 120.0;
  double duration_s = 4.0;
  double speed_m_s = 1.0;
  double cycle_s = 1.0;
  double stance_fraction = 0.6;
  double thigh_m = 0.45;
  double shin_m = 0.44;
  double hip_height_m = 0.90;       // hip joints' height
  double ankle_height_m = 0.08;     // planted ankle height
  double swing_lift_m = 0.10;
  // A planted foot that skates: during stance the ankle slides forward (+Z) at this speed,
  // centred on the planted position, and the foot turns about +Y from -twist to +twist
  // (back again during swing). 0: planted feet exactly still.
  double stance_slide_m_s = 0.0;
  double stance_twist_rad = 0.0;
};

inline constexpr double kPelvisDrop = 0.05;  // hip joints sit this far below the root
inline constexpr double kHipHalfWidth = 0.10;

struct Walk {
  core::Skeleton skeleton;
  core::Motion motion;
  core::LegChains legs;
  WalkParams params;
};

// Whether the foot of a side (0 left, 1 right) is in stance at time t.
inline bool in_stance(const WalkParams& p, int side, double t) {
  const double u = t / p.cycle_s + (side == 0 ? 0.0 : 0.5);
  return u - std::floor(u) < p.stance_fraction;
}

inline core::Skeleton walk_skeleton(double thigh_m, double shin_m, double foot_scale = 1.0,
                                    double pelvis_scale = 1.0) {
  core::Skeleton s;
  auto add = [&s](const std::string& name, int parent, Eigen::Vector3d offset, bool end = false) {
    core::Joint j;
    j.name = name;
    j.parent = parent;
    j.offset = offset;
    j.end_site = end;
    s.joints.push_back(j);
    return s.num_joints() - 1;
  };
  add("Hips", -1, Eigen::Vector3d::Zero());
  for (int side = 0; side < 2; ++side) {
    const std::string n = side == 0 ? "Left" : "Right";
    const double x = (side == 0 ? 1.0 : -1.0) * kHipHalfWidth * pelvis_scale;
    const int hip = add(n + "UpLeg", 0, Eigen::Vector3d(x, -kPelvisDrop * pelvis_scale, 0));
    const int knee = add(n + "Leg", hip, Eigen::Vector3d(0, -thigh_m, 0));
    const int ankle = add(n + "Foot", knee, Eigen::Vector3d(0, -shin_m, 0));
    const int toe = add(n + "ToeBase", ankle, foot_scale * Eigen::Vector3d(0, -0.05, 0.12));
    add(n + "ToeEnd", toe, foot_scale * Eigen::Vector3d(0, 0, 0.06), true);
  }
  const int spine = add("Spine", 0, Eigen::Vector3d(0, 0.2, 0));
  add("Head", spine, Eigen::Vector3d(0, 0.4, 0), true);
  return s;
}

inline core::LegChains walk_legs() {
  core::LegChains legs;
  for (int side = 0; side < 2; ++side) {
    const int base = 1 + side * 5;
    legs.legs[static_cast<size_t>(side)] = core::LegChain{base, base + 1, base + 2, base + 3, base + 4};
  }
  return legs;
}

// Ankle target of a side at time t (world, metres).
inline Eigen::Vector3d ankle_target(const WalkParams& p, int side, double t) {
  const double offset = side == 0 ? 0.0 : 0.5;
  const double u = t / p.cycle_s + offset;
  const double c = std::floor(u);
  const double phase = u - c;
  const double stride = p.speed_m_s * p.cycle_s;
  const double planted_z = stride * (c - offset + p.stance_fraction / 2.0);
  const double x = (side == 0 ? 1.0 : -1.0) * kHipHalfWidth;
  const double slide = 0.5 * p.stance_slide_m_s * p.stance_fraction * p.cycle_s;  // half the stance's slide
  if (phase < p.stance_fraction) {
    const double z = p.stance_slide_m_s == 0.0
                         ? planted_z
                         : planted_z + p.stance_slide_m_s * (phase - 0.5 * p.stance_fraction) * p.cycle_s;
    return Eigen::Vector3d(x, p.ankle_height_m, z);
  }
  const double s = (phase - p.stance_fraction) / (1.0 - p.stance_fraction);
  const double smooth = s * s * (3.0 - 2.0 * s);
  return Eigen::Vector3d(x, p.ankle_height_m + p.swing_lift_m * std::sin(core::kPi * s),
                         planted_z + slide + (stride - 2.0 * slide) * smooth);
}

// The foot's turn about +Y of a side at time t (stance_twist_rad).
inline double foot_twist(const WalkParams& p, int side, double t) {
  if (p.stance_twist_rad == 0.0) return 0.0;
  const double u = t / p.cycle_s + (side == 0 ? 0.0 : 0.5);
  const double phase = u - std::floor(u);
  if (phase < p.stance_fraction) return p.stance_twist_rad * (2.0 * phase / p.stance_fraction - 1.0);
  const double s = (phase - p.stance_fraction) / (1.0 - p.stance_fraction);
  return p.stance_twist_rad * (1.0 - 2.0 * s * s * (3.0 - 2.0 * s));
}

inline Walk make_walk(const WalkParams& p = {}) {
  Walk w;
  w.params = p;
  w.skeleton = walk_skeleton(p.thigh_m, p.shin_m);
  w.legs = walk_legs();
  const int frames = static_cast<int>(std::lround(p.duration_s * p.fps));
  w.motion.resize(frames, w.skeleton.num_joints());
  w.motion.frame_time_s = 1.0 / p.fps;
  const Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  for (int f = 0; f < frames; ++f) {
    const double t = f / p.fps;
    for (int j = 0; j < w.skeleton.num_joints(); ++j) w.motion.translation(f, j) = w.skeleton.joints[static_cast<size_t>(j)].offset;
    const Eigen::Vector3d root(0, p.hip_height_m + kPelvisDrop, p.speed_m_s * t);
    w.motion.translation(f, 0) = root;
    for (int side = 0; side < 2; ++side) {
      const core::LegChain& leg = w.legs.legs[static_cast<size_t>(side)];
      const Eigen::Vector3d hip = root + w.skeleton.joints[static_cast<size_t>(leg.hip)].offset;
      const Eigen::Vector3d d = ankle_target(p, side, t) - hip;
      const double dist = std::min(d.norm(), p.thigh_m + p.shin_m - 1e-9);
      const double phi = std::atan2(d.z(), -d.y());
      const double beta = std::acos(std::clamp(
          (p.thigh_m * p.thigh_m + dist * dist - p.shin_m * p.shin_m) / (2 * p.thigh_m * dist), -1.0, 1.0));
      const double gamma = std::acos(std::clamp(
          (p.shin_m * p.shin_m + dist * dist - p.thigh_m * p.thigh_m) / (2 * p.shin_m * dist), -1.0, 1.0));
      // Rotating by -a about X turns the downward bone forward (+Z) by a.
      w.motion.rotation(f, leg.hip) = Eigen::AngleAxisd(-(phi + beta), x_axis);
      w.motion.rotation(f, leg.knee) = Eigen::AngleAxisd(beta + gamma, x_axis);
      w.motion.rotation(f, leg.ankle) = Eigen::AngleAxisd(phi - gamma, x_axis);  // foot flat
      if (const double twist = foot_twist(p, side, t); twist != 0.0) {
        w.motion.rotation(f, leg.ankle) = w.motion.rotation(f, leg.ankle) * Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitY());
      }
    }
  }
  return w;
}

// The walk's motion on other bone lengths (rotations copied), the root translation scaled
// by root_scale about y = 0: copy (root_scale 1) and root-scale retargeting.
inline core::GlobalPoses retarget_copy(const Walk& w, const core::Skeleton& target, double root_scale) {
  core::Motion m = w.motion;
  for (int f = 0; f < m.num_frames; ++f) {
    for (int j = 1; j < m.num_joints; ++j) m.translation(f, j) = target.joints[static_cast<size_t>(j)].offset;
    m.translation(f, 0) *= root_scale;
  }
  return core::forward_kinematics(target, m);
}

// Adds delta to the positions of joints [first, last] of frames [from, to].
inline void shift(core::GlobalPoses* poses, std::initializer_list<int> joints, int from, int to,
                  const Eigen::Vector3d& delta) {
  for (int f = from; f <= to; ++f) {
    for (int j : joints) poses->positions[poses->index(f, j)] += delta;
  }
}

}  // namespace footfall::test
