// Which points of a skeleton are HumanML3D's 22 SMPL joints (kHumanMl3dJointNames): a joint
// map, with one preset per naming Footfall reads. The presets are defined here only; the
// config (outputs.humanml3d.joint_map), the humanml3d artefact and the docs read this table.
//
// A joint map gives, per SMPL joint in HumanML3D's order, a joint of the skeleton by exact
// name, or the midpoint of two joints where the skeleton has one joint too few (Bandai
// Namco's spine: docs/python.md, "Joint maps"). End sites are joints too, named
// "<parent>_End" (BVH) or "<bone>_end" (ASF).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/humanml3d.h"
#include "core/kinematics.h"
#include "core/skeleton.h"

namespace footfall::core {

// One SMPL joint's source: the joint `joint`, or with `midpoint_with` set the midpoint of
// the two joints.
struct HumanMl3dJointPoint {
  std::string joint;
  std::string midpoint_with;

  bool operator==(const HumanMl3dJointPoint&) const = default;
};
using HumanMl3dJointMap = std::array<HumanMl3dJointPoint, kHumanMl3dJoints>;

struct HumanMl3dJointMapPreset {
  std::string_view name;
  std::string_view naming;  // what files use this naming
  // Per SMPL joint: {joint, midpoint_with or ""}.
  std::array<std::array<std::string_view, 2>, kHumanMl3dJoints> joints;
};

// Order: the one `auto` tries first comes first. Every preset's joints are distinct points
// on the clips it was made for (tested on data/ and ../shared/data).
inline constexpr HumanMl3dJointMapPreset kHumanMl3dJointMapPresets[] = {
    // cgspeed's LowerBack, Neck and both shoulders sit on the Hips or Spine1: spine3 and
    // neck go one joint up (Neck1, Head) and head is the head's end site.
    {"cmu-bvh",
     "CMU BVH as cgspeed converted it (data/cmu-bvh: Hips, LeftUpLeg, ..., Neck1, Head)",
     {{{"Hips", ""}, {"LeftUpLeg", ""}, {"RightUpLeg", ""}, {"Spine", ""}, {"LeftLeg", ""}, {"RightLeg", ""},
       {"Spine1", ""}, {"LeftFoot", ""}, {"RightFoot", ""}, {"Neck1", ""}, {"LeftToeBase", ""}, {"RightToeBase", ""},
       {"Head", ""}, {"LeftShoulder", ""}, {"RightShoulder", ""}, {"Head_End", ""}, {"LeftArm", ""}, {"RightArm", ""},
       {"LeftForeArm", ""}, {"RightForeArm", ""}, {"LeftHand", ""}, {"RightHand", ""}}}},
    {"cmu-bvh-max",
     "CMU BVH in the 3dsMax-friendly conversion (data/cmu-bvh-alt/*_max.bvh: Hips, LeftHip, ..., Chest2, Neck)",
     {{{"Hips", ""}, {"LeftHip", ""}, {"RightHip", ""}, {"Chest", ""}, {"LeftKnee", ""}, {"RightKnee", ""},
       {"Chest2", ""}, {"LeftAnkle", ""}, {"RightAnkle", ""}, {"Neck", ""}, {"LeftToe", ""}, {"RightToe", ""},
       {"Head", ""}, {"LeftCollar", ""}, {"RightCollar", ""}, {"Head_End", ""}, {"LeftShoulder", ""},
       {"RightShoulder", ""}, {"LeftElbow", ""}, {"RightElbow", ""}, {"LeftWrist", ""}, {"RightWrist", ""}}}},
    {"cmu-asf",
     "CMU's own ASF/AMC (data/cmu-asf-amc: root, lfemur, ..., thorax, upperneck)",
     {{{"root", ""}, {"lfemur", ""}, {"rfemur", ""}, {"upperback", ""}, {"ltibia", ""}, {"rtibia", ""},
       {"thorax", ""}, {"lfoot", ""}, {"rfoot", ""}, {"upperneck", ""}, {"ltoes", ""}, {"rtoes", ""},
       {"head", ""}, {"lclavicle", ""}, {"rclavicle", ""}, {"head_end", ""}, {"lhumerus", ""}, {"rhumerus", ""},
       {"lradius", ""}, {"rradius", ""}, {"lwrist", ""}, {"rwrist", ""}}}},
    // Bandai Namco has two spine joints (Spine, Chest) where SMPL has three, and its head's
    // end site has zero length in most clips. Its shoulders hang from Chest, as SMPL's
    // collars hang from spine3: so spine3 = Chest, spine2 = the midpoint of Spine and Chest,
    // neck = Neck, head = Head.
    {"bandai",
     "Bandai Namco Research Motiondataset BVH (Hips, Spine, Chest, UpperLeg_L, ...)",
     {{{"Hips", ""}, {"UpperLeg_L", ""}, {"UpperLeg_R", ""}, {"Spine", ""}, {"LowerLeg_L", ""}, {"LowerLeg_R", ""},
       {"Spine", "Chest"}, {"Foot_L", ""}, {"Foot_R", ""}, {"Chest", ""}, {"Toes_L", ""}, {"Toes_R", ""},
       {"Neck", ""}, {"Shoulder_L", ""}, {"Shoulder_R", ""}, {"Head", ""}, {"UpperArm_L", ""}, {"UpperArm_R", ""},
       {"LowerArm_L", ""}, {"LowerArm_R", ""}, {"Hand_L", ""}, {"Hand_R", ""}}}},
};

// The preset's map, or nullopt for an unknown name.
std::optional<HumanMl3dJointMap> humanml3d_joint_map_preset(std::string_view name);
// The first preset whose every joint the skeleton has (exact names), or nullptr.
const HumanMl3dJointMapPreset* detect_humanml3d_joint_map(const Skeleton& skeleton);

// A map resolved against one skeleton: per SMPL joint, {joint index, second index or -1}.
using HumanMl3dJointIndices = std::array<std::array<int, 2>, kHumanMl3dJoints>;

// Errors (Mapping, no file: the caller names it): a joint the skeleton lacks, naming the
// SMPL joint and every missing name.
Result<HumanMl3dJointIndices> resolve_humanml3d_joints(const Skeleton& skeleton, const HumanMl3dJointMap& map);

// The 22 points of every frame of poses, float32, [(frame * 22 + joint) * 3 + axis] (the
// layout compute_humanml3d takes), into *out (resized).
void gather_humanml3d_joints(const GlobalPoses& poses, const HumanMl3dJointIndices& joints, std::vector<float>* out);

}  // namespace footfall::core
