#include "core/skeleton.h"

#include <algorithm>

#include "core/ascii.h"

namespace footfall::core {

std::string_view channel_name(ChannelType c) {
  switch (c) {
    case ChannelType::XPosition: return "Xposition";
    case ChannelType::YPosition: return "Yposition";
    case ChannelType::ZPosition: return "Zposition";
    case ChannelType::XRotation: return "Xrotation";
    case ChannelType::YRotation: return "Yrotation";
    case ChannelType::ZRotation: return "Zrotation";
  }
  return "?";
}

bool Joint::has_translation_channels() const {
  return std::any_of(channels.begin(), channels.end(), [](ChannelType c) { return is_position(c); });
}

bool Joint::has_rotation_channels() const {
  return std::any_of(channels.begin(), channels.end(), [](ChannelType c) { return is_rotation(c); });
}

int Skeleton::find(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Skeleton::find_case_insensitive(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (equals_ignore_case(joints[i].name, name)) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> Skeleton::children(int j) const {
  std::vector<int> out;
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].parent == j) out.push_back(static_cast<int>(i));
  }
  return out;
}

int Skeleton::num_channels() const {
  int n = 0;
  for (const Joint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

int Skeleton::depth(int j) const {
  int d = 0;
  while (j >= 0 && joints[static_cast<size_t>(j)].parent >= 0) {
    j = joints[static_cast<size_t>(j)].parent;
    ++d;
  }
  return d;
}

int Skeleton::num_animated_joints() const {
  return static_cast<int>(std::count_if(joints.begin(), joints.end(),
                                        [](const Joint& j) { return !j.end_site; }));
}

}  // namespace footfall::core
