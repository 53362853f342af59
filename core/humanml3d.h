// HumanML3D's motion representation: 22 SMPL-like joint positions -> the 263-value feature
// rows HumanML3D's models train on (its `new_joint_vecs`), the joints those rows encode
// (its `new_joints`) and the dataset's per-dimension Mean/Std.
//
// The numbers are those of HumanML3D's own processing step (`process_file` of its
// motion_representation notebook, with feet threshold 0.002) and its mean/variance step
// (cal_mean_variance): the same normalisation, the same quirks, and float32 where it works
// in float32, so a clip gives the values HumanML3D's scripts give within float rounding.
// docs/humanml3d.md has the layout, the options and the measured agreement.
//
// Input: joint positions in HumanML3D's joint order (kHumanMl3dJointNames), metres, Y up,
// one row per frame at HumanML3D's 20 fps (velocities, contacts and the facing smoothing are
// per frame, so another rate gives rows no HumanML3D model expects). Layout of every array
// here: frame-major, [(frame * 22 + joint) * 3 + axis] for positions, [row * 263 + dim] for
// feature rows.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/error.h"

namespace footfall::core {

inline constexpr int kHumanMl3dJoints = 22;
inline constexpr int kHumanMl3dFeatures = 263;
inline constexpr double kHumanMl3dFps = 20.0;

// SMPL's first 22 joints, HumanML3D's order.
inline constexpr std::array<std::string_view, kHumanMl3dJoints> kHumanMl3dJointNames = {
    "pelvis",     "left_hip",       "right_hip",      "spine1",      "left_knee",   "right_knee",
    "spine2",     "left_ankle",     "right_ankle",    "spine3",      "left_foot",   "right_foot",
    "neck",       "left_collar",    "right_collar",   "head",        "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow",    "left_wrist",     "right_wrist"};

// Where each block of a feature row starts; kHumanMl3dFeatureGroups lists them with sizes.
//   0    1  root rotation velocity: asin(y of r_rot[t+1] * r_rot[t]^-1), HALF the yaw change
//                                   (rad/frame; turning left is negative)
//   1    2  root velocity x, z: r_rot[t+1] applied to root[t+1] - root[t] (m/frame)
//   3    1  root height above the floor (m)
//   4   63  joints 1..21 at frame t relative to the root's x, z (y stays height), r_rot[t] applied
//   67 126  joints 1..21: continuous 6D (rotation matrix column 0, then column 1) of the
//           swing-only IK rotations HumanML3D computes
//   193 66  joints 0..21: r_rot[t] applied to p[t+1] - p[t] (m/frame)
//   259  4  foot contacts of joints 7, 10, 8, 11 (left ankle, left foot, right ankle, right
//           foot): 1 when the squared displacement to the next frame is below the threshold
// r_rot[t] is the rotation about Y that turns frame t's smoothed facing direction to +Z
// (identity at frame 0, where the whole clip was turned to face +Z).
inline constexpr int kHumanMl3dRootRotVel = 0;
inline constexpr int kHumanMl3dRootLinVel = 1;
inline constexpr int kHumanMl3dRootY = 3;
inline constexpr int kHumanMl3dRic = 4;
inline constexpr int kHumanMl3dRot = 67;
inline constexpr int kHumanMl3dLocalVel = 193;
inline constexpr int kHumanMl3dFootContact = 259;

struct HumanMl3dFeatureGroup {
  int begin = 0;
  int size = 0;
};
// The seven groups over which the mean/variance step averages the std.
inline constexpr std::array<HumanMl3dFeatureGroup, 7> kHumanMl3dFeatureGroups = {{
    {kHumanMl3dRootRotVel, 1}, {kHumanMl3dRootLinVel, 2}, {kHumanMl3dRootY, 1}, {kHumanMl3dRic, 63},
    {kHumanMl3dRot, 126}, {kHumanMl3dLocalVel, 66}, {kHumanMl3dFootContact, 4}}};

// A 22-joint skeleton as HumanML3D's uniform_skeleton step takes it: per joint, the offset
// from its parent (metres) = the joint's rest direction in HumanML3D's table times the bone
// length; the pelvis's is zero.
using HumanMl3dOffsets = std::array<Eigen::Vector3f, kHumanMl3dJoints>;

// The skeleton of one frame (22 x 3 positions, metres), computed as HumanML3D computes its
// target skeleton from frame 0 of its example clip 000021. Precondition: 66 values.
HumanMl3dOffsets humanml3d_offsets(std::span<const float> frame_m);

struct HumanMl3dOptions {
  // Foot contact: squared displacement of the foot joint to the next frame below this
  // (m^2 per frame; HumanML3D: 0.002, i.e. 4.5 cm per frame at 20 fps). No height test.
  double feet_threshold_m2 = 0.002;
  // Unset (default): the clip keeps its own proportions; HumanML3D's uniform_skeleton step
  // is skipped and the positions go in as they are. Set: the step runs first, as HumanML3D
  // runs it for every clip (with clip 000021's skeleton): the clip's joint rotations
  // (swing-only IK) are put on these offsets and its root path is scaled by the ratio of
  // the leg lengths: the max absolute coordinate of the offsets of joints 5 and 8
  // (hip->knee and knee->ankle of the right leg), as HumanML3D measures them.
  std::optional<HumanMl3dOffsets> uniform_skeleton;
};

struct HumanMl3dMotion {
  int num_rows = 0;                // frames - 1: row t uses frames t and t + 1
  std::vector<float> features;     // new_joint_vecs: [row * 263 + dim]
  // new_joints: the joints the rows encode, recover_humanml3d_joints(features): global
  // positions after HumanML3D's normalisation (lowest joint of the clip on y = 0, frame 0's
  // root at the XZ origin, frame 0 facing +Z), [(row * 22 + joint) * 3 + axis]. This is how
  // HumanML3D saves new_joints; it has frames - 1 rows.
  std::vector<float> new_joints_m;
};

// HumanML3D's process_file on one clip: joints_m holds num_frames x 22 x 3 positions.
// Errors (nothing partial is returned): ErrorCode::InvalidArgument when num_frames < 2 or
// joints_m.size() != num_frames * 66; ErrorCode::NonFinite when an input value is not finite,
// or when the pose makes HumanML3D's maths undefined (HumanML3D writes NaN there): shoulders
// and hips whose left-right axes cancel, coincident parent and child joints, a bone pointing
// exactly opposite its rest direction, frame 0 facing exactly -Z. The message names the frame.
Result<HumanMl3dMotion> compute_humanml3d(std::span<const float> joints_m, int num_frames,
                                          const HumanMl3dOptions& options = {});

// HumanML3D's recover_from_ric: rows (num_rows x 263) -> joints (num_rows x 22 x 3), from the
// root rotation velocity, root velocity, root height and the 63 root-relative positions
// (dims 0-66). Precondition: features.size() == num_rows * 263.
std::vector<float> recover_humanml3d_joints(std::span<const float> features, int num_rows);

struct HumanMl3dStats {
  std::vector<float> mean;  // 263: per dimension over every row of every used clip
  // 263: per-dimension standard deviation (population, ddof 0), then replaced within each of
  // kHumanMl3dFeatureGroups by the group's mean, as HumanML3D's Std.npy. A group can be 0
  // (e.g. contacts of a set in which no foot is ever planted).
  std::vector<float> std;
  int num_rows = 0;                 // rows the statistics are over
  std::vector<int> skipped_clips;   // indices of clips left out because they contain NaN
};

// HumanML3D's mean/variance step over clips' feature rows (each num_rows x 263, as
// compute_humanml3d returns them). Clips with a NaN are left out and listed, as HumanML3D
// leaves them out. Sums are in double, so the result does not depend on clip order beyond
// float32 rounding (HumanML3D accumulates in float32, in directory order).
// Errors: ErrorCode::InvalidArgument when a clip's size is not a multiple of 263 (naming the
// clip) or when no row is left.
Result<HumanMl3dStats> compute_humanml3d_stats(std::span<const std::span<const float>> clips);

}  // namespace footfall::core
