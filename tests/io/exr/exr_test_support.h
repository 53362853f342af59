// Shared fixtures for the EXR tests: a small skeleton with a smooth, noisy motion.
#pragma once

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include <unistd.h>

#include "core/kinematics.h"
#include "core/motion.h"
#include "core/rotation.h"
#include "core/skeleton.h"
#include "io/exr/motion_tensor.h"
#include "tests/test_support.h"

namespace footfall::test {

// Root, two-joint leg with an end site, and a spine: 5 joints, one of them an end site.
struct TensorFixture {
  core::Skeleton skeleton;
  core::Motion motion;
  core::GlobalPoses poses;
  io::TensorInput input;

  explicit TensorFixture(int frames, unsigned seed = 7) {
    auto add = [&](const char* name, int parent, Eigen::Vector3d offset, bool end = false) {
      core::Joint j;
      j.name = name;
      j.parent = parent;
      j.offset = offset;
      j.end_site = end;
      skeleton.joints.push_back(j);
    };
    add("Hips", -1, {0, 0.9, 0});
    add("LeftUpLeg", 0, {0.1, -0.05, 0});
    add("LeftLeg", 1, {0, -0.42, 0});
    add("LeftLeg_End", 2, {0, -0.4, 0}, true);
    add("Spine", 0, {0, 0.1, 0});
    const int joints = skeleton.num_joints();
    motion.frame_time_s = 1.0 / 120.0;
    motion.resize(frames, joints);
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.002);
    for (int f = 0; f < frames; ++f) {
      const double t = f * motion.frame_time_s;
      for (int j = 0; j < joints; ++j) {
        motion.translation(f, j) = skeleton.joints[j].offset;
        if (skeleton.joints[j].end_site) continue;
        const Eigen::Vector3d euler(0.3 * std::sin(2.0 * t + j) + noise(rng),
                                    0.2 * std::cos(3.0 * t + j) + noise(rng), noise(rng));
        motion.rotation(f, j) = core::euler_to_quaternion(euler, core::RotationOrder{});
      }
      motion.translation(f, 0) = Eigen::Vector3d(1.2 * t, 0.9 + 0.02 * std::sin(6.0 * t), 0.1 * t);
    }
    poses = core::forward_kinematics(skeleton, motion);
    input.skeleton = &skeleton;
    input.motion = &motion;
    input.poses = &poses;
    input.fps = 120.0;
    input.scale = 0.6;
    input.footfall_version = "0.1.0";
    input.frame_channel_names = {"root.x", "root.y", "root.z", "contact.left", "distorted"};
    for (int f = 0; f < frames; ++f) {
      const Eigen::Vector3d& r = poses.position(f, 0);
      input.frame_channels.insert(input.frame_channels.end(),
                                  {static_cast<float>(r.x()), static_cast<float>(r.y()),
                                   static_cast<float>(r.z()), (f / 10) % 2 == 0 ? 1.0f : 0.0f,
                                   f % 17 == 3 ? 1.0f : 0.0f});
    }
    input.string_attributes = {{"source", "cmu/02_01.bvh"},
                               {"sourceSha256", std::string(64, 'a')},
                               {"target", "leg=0.536 thigh:shin=0.572"},
                               {"method", "qu2012-lower-limb-vector"}};
  }
};

inline bool executable_exists(const std::string& path) { return ::access(path.c_str(), X_OK) == 0; }

}  // namespace footfall::test
