#include "core/humanml3d_joint_map.h"

namespace footfall::core {

std::optional<HumanMl3dJointMap> humanml3d_joint_map_preset(std::string_view name) {
  for (const HumanMl3dJointMapPreset& p : kHumanMl3dJointMapPresets) {
    if (p.name != name) continue;
    HumanMl3dJointMap map;
    for (int j = 0; j < kHumanMl3dJoints; ++j) {
      const auto& [joint, other] = p.joints[static_cast<size_t>(j)];
      map[static_cast<size_t>(j)] = {std::string(joint), std::string(other)};
    }
    return map;
  }
  return std::nullopt;
}

const HumanMl3dJointMapPreset* detect_humanml3d_joint_map(const Skeleton& skeleton) {
  for (const HumanMl3dJointMapPreset& p : kHumanMl3dJointMapPresets) {
    bool all = true;
    for (const auto& [joint, other] : p.joints) {
      all = all && skeleton.find(joint) >= 0 && (other.empty() || skeleton.find(other) >= 0);
    }
    if (all) return &p;
  }
  return nullptr;
}

Result<HumanMl3dJointIndices> resolve_humanml3d_joints(const Skeleton& skeleton, const HumanMl3dJointMap& map) {
  HumanMl3dJointIndices out{};
  std::string missing;
  for (int j = 0; j < kHumanMl3dJoints; ++j) {
    const HumanMl3dJointPoint& point = map[static_cast<size_t>(j)];
    auto& idx = out[static_cast<size_t>(j)];
    idx = {skeleton.find(point.joint), point.midpoint_with.empty() ? -1 : skeleton.find(point.midpoint_with)};
    std::string names;
    if (idx[0] < 0) names = "'" + point.joint + "'";
    if (!point.midpoint_with.empty() && idx[1] < 0) names += (names.empty() ? "'" : " and '") + point.midpoint_with + "'";
    if (names.empty()) continue;
    if (!missing.empty()) missing += "; ";
    missing += std::string(kHumanMl3dJointNames[static_cast<size_t>(j)]) + " needs " + names;
  }
  if (!missing.empty()) {
    return make_error(ErrorCode::Mapping, "", 0, 0, "the skeleton lacks joints the HumanML3D joint map names: " + missing);
  }
  return out;
}

void gather_humanml3d_joints(const GlobalPoses& poses, const HumanMl3dJointIndices& joints, std::vector<float>* out) {
  out->resize(static_cast<size_t>(poses.num_frames) * kHumanMl3dJoints * 3);
  float* dst = out->data();
  for (int f = 0; f < poses.num_frames; ++f) {
    for (const auto& [a, b] : joints) {
      const Eigen::Vector3d p = b < 0 ? poses.position(f, a) : 0.5 * (poses.position(f, a) + poses.position(f, b));
      for (int k = 0; k < 3; ++k) *dst++ = static_cast<float>(p[k]);
    }
  }
}

}  // namespace footfall::core
