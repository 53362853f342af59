// Forward kinematics: global (world-space) transforms of every joint and end site.
//
// Global rotation G_j = G_parent * q_j, global position P_j = P_parent + G_parent * t_j,
// where q_j and t_j are the joint's local rotation and translation from Motion. Positions
// are in the skeleton's units (metres once normalised).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/motion.h"
#include "core/skeleton.h"

namespace footfall::core {

struct GlobalPoses {
  int num_frames = 0;
  int num_joints = 0;
  std::vector<Eigen::Vector3d> positions;      // [frame * num_joints + joint], world space
  std::vector<Eigen::Quaterniond> rotations;   // [frame * num_joints + joint], world space

  size_t index(int frame, int joint) const {
    return static_cast<size_t>(frame) * static_cast<size_t>(num_joints) + static_cast<size_t>(joint);
  }
  const Eigen::Vector3d& position(int frame, int joint) const { return positions[index(frame, joint)]; }
  const Eigen::Quaterniond& rotation(int frame, int joint) const { return rotations[index(frame, joint)]; }
};

// Global transforms for all frames. Precondition: motion.num_joints == skeleton.num_joints().
GlobalPoses forward_kinematics(const Skeleton& skeleton, const Motion& motion);
// The same into a caller-owned buffer, reusing its storage.
void forward_kinematics(const Skeleton& skeleton, const Motion& motion, GlobalPoses* out);

// Global transforms of a few chosen joints, packed frame by frame: entry
// [frame * num_slots() + slot], slot = the joint's place in `joints`. A pass over the
// frames then reads contiguous memory whatever the skeleton's size. (A GlobalPoses frame of
// a 38-joint CMU skeleton spans 2.1 kB, of which the metrics read seven joints; a clip
// beyond cache streams all of it, and joints 2 kB apart defeat the hardware prefetcher.)
struct JointTracks {
  int num_frames = 0;
  std::vector<int> joints;                    // slot -> joint index; distinct
  std::vector<Eigen::Vector3d> positions;     // [frame * num_slots() + slot], world space
  std::vector<Eigen::Quaterniond> rotations;  // [frame * num_slots() + slot], world space

  int num_slots() const { return static_cast<int>(joints.size()); }
  // The slot of a joint, or -1 when it has no track.
  int slot(int joint) const {
    for (size_t s = 0; s < joints.size(); ++s) {
      if (joints[s] == joint) return static_cast<int>(s);
    }
    return -1;
  }
  size_t index(int frame, int slot) const {
    return static_cast<size_t>(frame) * joints.size() + static_cast<size_t>(slot);
  }
  const Eigen::Vector3d& position(int frame, int slot) const { return positions[index(frame, slot)]; }
  const Eigen::Quaterniond& rotation(int frame, int slot) const { return rotations[index(frame, slot)]; }
};

// The slots a JointTracks of `joints` gets: the valid (0 <= j < num_joints) distinct joints
// in their first order. So -1 for "no such point" can be passed as is.
std::vector<int> track_joints(std::span<const int> joints, int num_joints);

// Copies the tracks of track_joints(joints, poses.num_joints) out of poses, reusing *out's storage.
void gather_tracks(const GlobalPoses& poses, std::span<const int> joints, JointTracks* out);

// Forward kinematics of only `joints` (and, internally, their ancestors) for all frames,
// straight into tracks of track_joints(joints, ...), reusing *out's storage: bit for bit
// the values forward_kinematics gives those joints. Meant for consumers that read a few
// joints, e.g. measure_retarget on a target, which reads its foot points and pelvis
// (metric_joints in core/metrics.h). Precondition: motion.num_joints == skeleton.num_joints().
void forward_kinematics_tracks(const Skeleton& skeleton, const Motion& motion, std::span<const int> joints,
                               JointTracks* out);

// Global transforms of one frame into position/rotation arrays of skeleton.num_joints().
void forward_kinematics_frame(const Skeleton& skeleton, const Motion& motion, int frame,
                              Eigen::Vector3d* positions, Eigen::Quaterniond* rotations);

}  // namespace footfall::core
