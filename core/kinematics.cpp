#include "core/kinematics.h"

#include <algorithm>
#include <cassert>

namespace footfall::core {

void forward_kinematics_frame(const Skeleton& skeleton, const Motion& motion, int frame,
                              Eigen::Vector3d* positions, Eigen::Quaterniond* rotations) {
  const int n = skeleton.num_joints();
  assert(motion.num_joints == n);
  const Eigen::Quaterniond* q = motion.rotations.data() + motion.index(frame, 0);
  const Eigen::Vector3d* t = motion.translations.data() + motion.index(frame, 0);
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.joints[static_cast<size_t>(j)].parent;
    if (p < 0) {
      rotations[j] = q[j];
      positions[j] = t[j];
    } else {
      rotations[j] = rotations[p] * q[j];
      positions[j] = positions[p] + rotations[p] * t[j];
    }
  }
}

void forward_kinematics(const Skeleton& skeleton, const Motion& motion, GlobalPoses* out) {
  out->num_frames = motion.num_frames;
  out->num_joints = skeleton.num_joints();
  const size_t count = static_cast<size_t>(motion.num_frames) * static_cast<size_t>(out->num_joints);
  out->positions.resize(count);
  out->rotations.resize(count);
  for (int f = 0; f < motion.num_frames; ++f) {
    forward_kinematics_frame(skeleton, motion, f, out->positions.data() + out->index(f, 0),
                             out->rotations.data() + out->index(f, 0));
  }
}

std::vector<int> track_joints(std::span<const int> joints, int num_joints) {
  std::vector<int> out;
  for (int j : joints) {
    if (j >= 0 && j < num_joints && std::find(out.begin(), out.end(), j) == out.end()) out.push_back(j);
  }
  return out;
}

void gather_tracks(const GlobalPoses& poses, std::span<const int> joints, JointTracks* out) {
  out->joints = track_joints(joints, poses.num_joints);
  out->num_frames = poses.num_frames;
  const size_t k = out->joints.size();
  out->positions.resize(static_cast<size_t>(poses.num_frames) * k);
  out->rotations.resize(static_cast<size_t>(poses.num_frames) * k);
  for (int f = 0; f < poses.num_frames; ++f) {
    for (size_t s = 0; s < k; ++s) {
      out->positions[out->index(f, static_cast<int>(s))] = poses.position(f, out->joints[s]);
      out->rotations[out->index(f, static_cast<int>(s))] = poses.rotation(f, out->joints[s]);
    }
  }
}

void forward_kinematics_tracks(const Skeleton& skeleton, const Motion& motion, std::span<const int> joints,
                               JointTracks* out) {
  const int n = skeleton.num_joints();
  assert(motion.num_joints == n);
  out->joints = track_joints(joints, n);
  out->num_frames = motion.num_frames;
  // The ancestor closure, ascending, so every parent is visited before its children.
  std::vector<char> mark(static_cast<size_t>(n), 0);
  for (int j : out->joints) {
    for (int k = j; k >= 0 && !mark[static_cast<size_t>(k)]; k = skeleton.joints[static_cast<size_t>(k)].parent) {
      mark[static_cast<size_t>(k)] = 1;
    }
  }
  std::vector<int> closure;
  for (int j = 0; j < n; ++j) {
    if (mark[static_cast<size_t>(j)]) closure.push_back(j);
  }
  const size_t k = out->joints.size();
  out->positions.resize(static_cast<size_t>(motion.num_frames) * k);
  out->rotations.resize(static_cast<size_t>(motion.num_frames) * k);
  // One frame's globals, indexed by joint (only the closure's entries are used).
  std::vector<Eigen::Vector3d> positions(static_cast<size_t>(n));
  std::vector<Eigen::Quaterniond> rotations(static_cast<size_t>(n));
  for (int f = 0; f < motion.num_frames; ++f) {
    const Eigen::Quaterniond* q = motion.rotations.data() + motion.index(f, 0);
    const Eigen::Vector3d* t = motion.translations.data() + motion.index(f, 0);
    for (int j : closure) {
      const size_t ju = static_cast<size_t>(j);
      const int p = skeleton.joints[ju].parent;
      if (p < 0) {
        rotations[ju] = q[j];
        positions[ju] = t[j];
      } else {
        const size_t pu = static_cast<size_t>(p);
        rotations[ju] = rotations[pu] * q[j];
        positions[ju] = positions[pu] + rotations[pu] * t[j];
      }
    }
    for (size_t s = 0; s < k; ++s) {
      const size_t ju = static_cast<size_t>(out->joints[s]);
      out->positions[out->index(f, static_cast<int>(s))] = positions[ju];
      out->rotations[out->index(f, static_cast<int>(s))] = rotations[ju];
    }
  }
}

GlobalPoses forward_kinematics(const Skeleton& skeleton, const Motion& motion) {
  GlobalPoses out;
  forward_kinematics(skeleton, motion, &out);
  return out;
}

}  // namespace footfall::core
