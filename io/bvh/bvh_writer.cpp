#include "io/bvh/bvh_writer.h"

#include <cassert>
#include <charconv>
#include <cmath>

#include "core/clip.h"
#include "io/file_bytes.h"

namespace footfall::io {
namespace {

void append_number(std::string* out, double value) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  assert(r.ec == std::errc());
  out->append(buffer, r.ptr);
}

void append_indent(std::string* out, const BvhWriteOptions& options, int depth) {
  for (int i = 0; i < depth; ++i) out->append(options.indent);
}

// Joint indices in depth-first order (children in index order), without recursion.
std::vector<int> depth_first_order(const core::Skeleton& skeleton,
                                   const std::vector<std::vector<int>>& children) {
  std::vector<int> order;
  order.reserve(skeleton.joints.size());
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    const std::vector<int>& c = children[static_cast<size_t>(j)];
    for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
  }
  return order;
}

}  // namespace

std::string format_bvh(const core::Skeleton& skeleton, const std::vector<double>& channels,
                       int num_frames, double frame_time_s, const BvhWriteOptions& options) {
  const size_t num_joints = skeleton.joints.size();
  const int num_channels = skeleton.num_channels();
  assert(num_joints > 0 && skeleton.joints[0].parent < 0);
  assert(num_frames >= 0 && frame_time_s > 0.0);
  assert(channels.size() == static_cast<size_t>(num_frames) * static_cast<size_t>(num_channels));

  std::vector<std::vector<int>> children(num_joints);
  std::vector<int> first_column(num_joints, 0);
  int column = 0;
  for (size_t j = 0; j < num_joints; ++j) {
    const core::Joint& joint = skeleton.joints[j];
    assert(j == 0 || (joint.parent >= 0 && static_cast<size_t>(joint.parent) < j));
    if (j > 0) children[static_cast<size_t>(joint.parent)].push_back(static_cast<int>(j));
    first_column[j] = column;
    column += static_cast<int>(joint.channels.size());
  }
  const std::vector<int> order = depth_first_order(skeleton, children);
  const std::string& nl = options.line_ending;

  std::string out;
  // About 9 bytes per value is typical; a good first guess avoids most regrowth.
  out.reserve(static_cast<size_t>(num_frames) * static_cast<size_t>(num_channels) * 10 + num_joints * 96 + 64);
  out += "HIERARCHY";
  out += nl;
  // Depth-first walk; close braces when the next joint is not deeper than the open ones.
  std::vector<int> open;  // joint indices with an open brace
  for (int j : order) {
    const core::Joint& joint = skeleton.joints[static_cast<size_t>(j)];
    while (!open.empty() && open.back() != joint.parent) {
      open.pop_back();
      append_indent(&out, options, static_cast<int>(open.size()));
      out += "}";
      out += nl;
    }
    const int depth = static_cast<int>(open.size());
    append_indent(&out, options, depth);
    if (joint.end_site) {
      assert(joint.channels.empty() && children[static_cast<size_t>(j)].empty());
      out += "End Site";
    } else {
      out += joint.parent < 0 ? "ROOT " : "JOINT ";
      out += joint.name;
    }
    out += nl;
    append_indent(&out, options, depth);
    out += "{";
    out += nl;
    append_indent(&out, options, depth + 1);
    out += "OFFSET";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(&out, joint.offset[k]);
    }
    out += nl;
    if (!joint.end_site) {
      append_indent(&out, options, depth + 1);
      out += "CHANNELS ";
      out += std::to_string(joint.channels.size());
      for (core::ChannelType c : joint.channels) {
        out += ' ';
        out += core::channel_name(c);
      }
      out += nl;
    }
    open.push_back(j);
  }
  while (!open.empty()) {
    open.pop_back();
    append_indent(&out, options, static_cast<int>(open.size()));
    out += "}";
    out += nl;
  }
  out += "MOTION";
  out += nl;
  out += "Frames: ";
  out += std::to_string(num_frames);
  out += nl;
  out += "Frame Time: ";
  append_number(&out, frame_time_s);
  out += nl;
  for (int f = 0; f < num_frames; ++f) {
    const double* row = channels.data() + static_cast<size_t>(f) * static_cast<size_t>(num_channels);
    bool first = true;
    for (int j : order) {
      const size_t n = skeleton.joints[static_cast<size_t>(j)].channels.size();
      const double* v = row + first_column[static_cast<size_t>(j)];
      for (size_t c = 0; c < n; ++c) {
        if (!first) out += ' ';
        first = false;
        append_number(&out, v[c]);
      }
    }
    out += nl;
  }
  return out;
}

core::Skeleton bvh_compatible_skeleton(const core::Skeleton& skeleton) {
  using core::ChannelType;
  core::Skeleton out = skeleton;
  for (size_t j = 0; j < out.joints.size(); ++j) {
    core::Joint& joint = out.joints[j];
    joint.axis_rotation = Eigen::Quaterniond::Identity();
    if (joint.end_site) continue;
    std::vector<ChannelType> positions;
    for (ChannelType c : joint.channels) {
      if (core::is_position(c)) positions.push_back(c);
    }
    const bool translated = !positions.empty() || j == 0;
    if (translated && positions.size() != 3) {
      positions = {ChannelType::XPosition, ChannelType::YPosition, ChannelType::ZPosition};
    }
    if (!translated && !joint.has_rotation_channels()) continue;
    std::vector<ChannelType> channels = std::move(positions);
    for (core::Axis a : joint.rotation_order.axes) {
      channels.push_back(static_cast<ChannelType>(static_cast<int>(ChannelType::XRotation) + static_cast<int>(a)));
    }
    joint.channels = std::move(channels);
  }
  return out;
}

std::string format_bvh(const core::Skeleton& skeleton, const core::Motion& motion,
                       const BvhWriteOptions& options) {
  assert(motion.num_joints == skeleton.num_joints());
  core::Skeleton bvh = bvh_compatible_skeleton(skeleton);
  // Translation channels hold the full local translation (what assimp, Blender and the BVH
  // convention read): motion_to_channels writes translation - OFFSET, so it is given zero
  // offsets, which makes the values the motion's translations bit for bit.
  core::Skeleton no_offsets = bvh;
  for (core::Joint& joint : no_offsets.joints) joint.offset.setZero();
  core::RawClip raw;
  raw.values = core::motion_to_channels(no_offsets, motion);
  raw.channels_per_frame = bvh.num_channels();
  raw.declared_frames = motion.num_frames;
  // Footfall's reader decides by detect_translation_convention whether translation
  // channels replace the OFFSET. Where it would decide "add", the OFFSET is zeroed on every
  // axis that has a translation channel: then adding and replacing give the same position,
  // so every reader, ours included, reads the motion's translations.
  raw.joints.reserve(bvh.joints.size());
  for (const core::Joint& joint : bvh.joints) raw.joints.push_back({joint, 0});
  if (motion.num_frames > 0 &&
      core::detect_translation_convention(raw) != core::TranslationConvention::ReplaceOffset) {
    for (core::Joint& joint : bvh.joints) {
      for (core::ChannelType c : joint.channels) {
        if (core::is_position(c)) joint.offset[static_cast<int>(core::channel_axis(c))] = 0.0;
      }
    }
  }
  return format_bvh(bvh, raw.values, motion.num_frames, motion.frame_time_s, options);
}

core::Status write_bvh_file(const std::string& path, const std::string& bvh_text) {
  return write_file_atomic(path, bvh_text);
}

}  // namespace footfall::io
