// Analytic two-bone leg IK: the step d of lower-limb-vector retargeting (ALGORITHM.md,
// Eq. 3-5).
//
// All positions are world space in metres (any consistent unit works), all rotations are
// world-space (global) unit quaternions. The solver only moves the thigh and the shin: the
// hip joint stays where it is, the thigh and shin keep their lengths.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace footfall::core {

// The leg as it stands before the solve (for retargeting: the copied pose after steps a-c).
struct LegPose {
  Eigen::Vector3d hip_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d knee_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d ankle_world_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond hip_global = Eigen::Quaterniond::Identity();   // hip joint, world
  Eigen::Quaterniond knee_global = Eigen::Quaterniond::Identity();  // knee joint, world
};

struct LegIkResult {
  // New global rotations of the hip and knee joints. The hip's parent and everything
  // outside the leg are unchanged; children of the knee follow the knee.
  Eigen::Quaterniond hip_global = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond knee_global = Eigen::Quaterniond::Identity();
  Eigen::Vector3d knee_world_m = Eigen::Vector3d::Zero();   // new knee position
  Eigen::Vector3d ankle_world_m = Eigen::Vector3d::Zero();  // new ankle position
  double requested_length_m = 0.0;  // |target - hip|
  double achieved_length_m = 0.0;   // |new ankle - hip|, the clamped length
  bool reached = true;              // false when the length had to be clamped
};

// Bends the leg so the ankle reaches target_world_m.
//
// Knee angle by the law of cosines (Eq. 4); the leg vector is turned onto the target
// direction (Eq. 5). Swivel: the knee stays in the plane through the hip, the target and
// the knee of `pose` (the pose's knee is the pole), on the pole's side, so it points where
// the given knee pointed. The thigh keeps its twist relative to the knee's hinge axis.
//
// Unreachable targets (|target - hip| above thigh + shin or below |thigh - shin|, beyond
// a relative tolerance of 1e-9) are not errors: the length is clamped to the nearest
// reachable one, the direction kept, and result.reached = false, as ozz reports it.
//
// Degenerate input never produces NaN:
//  - target at the hip: the direction of the pose's leg vector (hip to ankle) is kept;
//  - pose's knee on the hip-target line (no pole): the knee bends towards the side given
//    by the pose's hinge axis (thigh x shin), else by bend_axis_hint_world (any vector,
//    projected; the knee bends about it, right-handed, i.e. positive rotation of the
//    shin about it), else by an arbitrary perpendicular;
//  - a zero-length thigh or shin: the leg is one rigid bone that is only turned;
//  - both zero: nothing moves, reached = (target at the hip).
// Precondition: every input is finite (asserted in debug builds).
LegIkResult solve_leg_ik(const LegPose& pose, const Eigen::Vector3d& target_world_m,
                         const Eigen::Vector3d& bend_axis_hint_world = Eigen::Vector3d::Zero());

// The same with the hint computed only when it is read, by bend_axis_hint(context): for a
// pose whose thigh and shin are parallel (the straight leg above), which real clips almost
// never have. For a caller whose hint is costly (retargeting sums one over the whole source
// clip). Same result as the overload above given the value the function returns.
LegIkResult solve_leg_ik(const LegPose& pose, const Eigen::Vector3d& target_world_m,
                         Eigen::Vector3d (*bend_axis_hint)(void* context), void* context);

}  // namespace footfall::core
