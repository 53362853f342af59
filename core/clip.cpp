#include "core/clip.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace footfall::core {
namespace {

// A number as a message shows it: the file's text (printable ASCII, at most 24 characters)
// or, without text, the value.
std::string shown_number(double value, std::string_view text) {
  std::string out;
  if (text.empty()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", value);
    out = buf;
  } else {
    for (size_t i = 0; i < text.size() && i < 24; ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      out += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
    }
    if (text.size() > 24) out += "...";
  }
  return "'" + out + "'";
}

// Euler angles of one joint from its channel values, in its rotation order, radians.
Eigen::Vector3d joint_angles(const Joint& joint, const double* values, double to_rad) {
  double by_axis[3] = {0.0, 0.0, 0.0};
  for (size_t c = 0; c < joint.channels.size(); ++c) {
    if (is_rotation(joint.channels[c])) {
      by_axis[static_cast<int>(channel_axis(joint.channels[c]))] = values[c] * to_rad;
    }
  }
  const auto& axes = joint.rotation_order.axes;
  return {by_axis[static_cast<int>(axes[0])], by_axis[static_cast<int>(axes[1])],
          by_axis[static_cast<int>(axes[2])]};
}

}  // namespace

Error implausible_value(double value, std::string file, int line, int column, std::string_view what,
                        std::string_view text) {
  std::string message = std::string(what) + " is " + shown_number(value, text);
  if (!std::isfinite(value)) {
    return make_error(ErrorCode::NonFinite, std::move(file), line, column, message + ", not a finite number");
  }
  return make_error(ErrorCode::ValueRange, std::move(file), line, column,
                    message + ", beyond the magnitude 1e6 that any motion file plausibly holds");
}

std::string channel_label(const std::vector<RawJoint>& joints, int column) {
  int first = 0;
  for (const RawJoint& rj : joints) {
    const int n = static_cast<int>(rj.joint.channels.size());
    if (column >= first && column < first + n) {
      return rj.joint.name + " " + std::string(channel_name(rj.joint.channels[static_cast<size_t>(column - first)]));
    }
    first += n;
  }
  return "column " + std::to_string(column + 1);
}

TranslationConvention detect_translation_convention(const RawClip& raw) {
  // Look at joints with translation channels and a non-zero OFFSET component on a
  // channel's axis. If those channel values sit at the OFFSET (mean within 1 % of its
  // magnitude), the file writes full translations.
  const std::int64_t frames = raw.num_frames();
  if (frames <= 0) return TranslationConvention::AddToOffset;
  int votes_replace = 0, votes_add = 0;
  int column = 0;
  for (const RawJoint& rj : raw.joints) {
    const Joint& j = rj.joint;
    for (size_t c = 0; c < j.channels.size(); ++c, ++column) {
      if (!is_position(j.channels[c])) continue;
      const double off = j.offset[static_cast<int>(channel_axis(j.channels[c]))];
      if (std::abs(off) < 1e-6) continue;
      double sum = 0.0;
      for (std::int64_t f = 0; f < frames; ++f) {
        sum += raw.values[static_cast<size_t>(f) * static_cast<size_t>(raw.channels_per_frame) +
                          static_cast<size_t>(column)];
      }
      const double mean = sum / static_cast<double>(frames);
      if (std::abs(mean - off) <= 0.01 * std::abs(off)) {
        ++votes_replace;
      } else {
        ++votes_add;
      }
    }
  }
  return votes_replace > votes_add ? TranslationConvention::ReplaceOffset
                                   : TranslationConvention::AddToOffset;
}

Result<Clip> build_clip(const RawClip& raw, const BuildOptions& options) {
  const std::string& file = raw.path;
  if (raw.joints.empty()) {
    return make_error(ErrorCode::Hierarchy, file, 0, 0, "the file defines no joints");
  }
  Clip clip;
  clip.skeleton.joints.reserve(raw.joints.size());
  int channel_total = 0;
  for (size_t i = 0; i < raw.joints.size(); ++i) {
    const RawJoint& rj = raw.joints[i];
    const Joint& j = rj.joint;
    if ((i == 0) != (j.parent < 0) || j.parent >= static_cast<int>(i)) {
      return make_error(ErrorCode::Hierarchy, file, rj.line, 0,
                        "joint '" + j.name + "' must follow its parent and only the first joint may be a root");
    }
    for (int k = 0; k < 3; ++k) {
      if (!plausible_value(j.offset[k])) {
        return implausible_value(j.offset[k], file, rj.line, 0, "an OFFSET component of joint '" + j.name + "'");
      }
    }
    if (j.end_site && !j.channels.empty()) {
      return make_error(ErrorCode::ChannelCount, file, rj.line, 0, "an end site cannot have channels");
    }
    channel_total += static_cast<int>(j.channels.size());
    clip.skeleton.joints.push_back(j);
  }
  if (channel_total != raw.channels_per_frame) {
    return make_error(ErrorCode::ChannelCount, file, 0, 0,
                      "channels per frame is " + std::to_string(raw.channels_per_frame) +
                          " but the joints declare " + std::to_string(channel_total));
  }
  const double frame_time = options.frame_time_s.value_or(raw.frame_time_s);
  if (!plausible_frame_time(frame_time)) {
    const bool from_file = !options.frame_time_s;
    return make_error(ErrorCode::FrameTime, file, from_file ? raw.frame_time_line : 0, 0,
                      std::string(from_file ? "the frame time" : "the frame time given for this file") +
                          " must be between 1e-06 and 1e+06 seconds (1e6 to 1e-6 frames per second)");
  }
  const std::int64_t frames = raw.num_frames();
  if (channel_total > 0 && static_cast<std::int64_t>(raw.values.size()) != frames * channel_total) {
    return make_error(ErrorCode::FrameCount, file, raw.motion_line, 0,
                      "motion data is not a whole number of frames");
  }
  if (raw.declared_frames != frames) {
    return make_error(ErrorCode::FrameCount, file, raw.motion_line, 0,
                      "the header declares " + std::to_string(raw.declared_frames) +
                          " frames but the data holds " + std::to_string(frames));
  }
  if (frames > std::numeric_limits<int>::max()) {
    return make_error(ErrorCode::TooLarge, file, raw.motion_line, 0, "too many frames");
  }
  for (size_t k = 0; k < raw.values.size(); ++k) {
    if (!plausible_value(raw.values[k])) {
      const size_t per_frame = channel_total > 0 ? static_cast<size_t>(channel_total) : raw.values.size();
      const size_t frame = k / per_frame;
      const int column = static_cast<int>(k % per_frame);
      return implausible_value(raw.values[k], file,
                               raw.motion_line > 0 ? raw.motion_line + static_cast<int>(frame) : 0, 0,
                               "frame " + std::to_string(frame + 1) + ", " + channel_label(raw.joints, column));
    }
  }

  TranslationConvention convention = options.translation_convention;
  if (convention == TranslationConvention::Auto) convention = detect_translation_convention(raw);

  const int num_joints = clip.skeleton.num_joints();
  const int num_frames = static_cast<int>(frames);
  Motion& m = clip.motion;
  m.resize(num_frames, num_joints);
  m.frame_time_s = frame_time;
  const double to_rad = raw.angle_unit == AngleUnit::Degrees ? kPi / 180.0 : 1.0;
  for (int f = 0; f < num_frames; ++f) {
    const double* row = raw.values.data() + static_cast<size_t>(f) * static_cast<size_t>(channel_total);
    int col = 0;
    for (int ji = 0; ji < num_joints; ++ji) {
      const Joint& j = clip.skeleton.joints[static_cast<size_t>(ji)];
      Eigen::Vector3d t = j.offset;
      bool any_rotation = false;
      for (size_t c = 0; c < j.channels.size(); ++c) {
        const ChannelType ch = j.channels[c];
        if (is_position(ch)) {
          const int axis = static_cast<int>(channel_axis(ch));
          t[axis] = convention == TranslationConvention::ReplaceOffset ? row[col + static_cast<int>(c)]
                                                                       : j.offset[axis] + row[col + static_cast<int>(c)];
        } else {
          any_rotation = true;
        }
      }
      m.translation(f, ji) = t;
      if (any_rotation) {
        const Eigen::Quaterniond e = euler_to_quaternion(joint_angles(j, row + col, to_rad), j.rotation_order);
        m.rotation(f, ji) = (j.axis_rotation * e * j.axis_rotation.conjugate()).normalized();
      }
      col += static_cast<int>(j.channels.size());
    }
  }
  clip.info.source_path = raw.path;
  clip.info.skeleton_path = raw.skeleton_path.empty() ? raw.path : raw.skeleton_path;
  clip.info.format = raw.format;
  clip.info.declared_frames = raw.declared_frames;
  clip.info.declared_frame_time_s = raw.frame_time_s;
  clip.info.translation_convention = convention;
  return clip;
}

std::vector<double> motion_to_channels(const Skeleton& skeleton, const Motion& motion) {
  const int channels = skeleton.num_channels();
  std::vector<double> out(static_cast<size_t>(motion.num_frames) * static_cast<size_t>(channels), 0.0);
  std::vector<Eigen::Vector3d> previous(static_cast<size_t>(skeleton.num_joints()), Eigen::Vector3d::Zero());
  for (int f = 0; f < motion.num_frames; ++f) {
    double* row = out.data() + static_cast<size_t>(f) * static_cast<size_t>(channels);
    int col = 0;
    for (int ji = 0; ji < skeleton.num_joints(); ++ji) {
      const Joint& j = skeleton.joints[static_cast<size_t>(ji)];
      if (j.channels.empty()) continue;
      Eigen::Vector3d angles = Eigen::Vector3d::Zero();
      if (j.has_rotation_channels()) {
        const Eigen::Quaterniond local =
            j.axis_rotation.conjugate() * motion.rotation(f, ji) * j.axis_rotation;
        angles = quaternion_to_euler(local, j.rotation_order, previous[static_cast<size_t>(ji)]);
        previous[static_cast<size_t>(ji)] = angles;
      }
      const Eigen::Vector3d& t = motion.translation(f, ji);
      for (size_t c = 0; c < j.channels.size(); ++c) {
        const ChannelType ch = j.channels[c];
        const int axis = static_cast<int>(channel_axis(ch));
        if (is_position(ch)) {
          row[col + static_cast<int>(c)] = t[axis] - j.offset[axis];
        } else {
          for (int k = 0; k < 3; ++k) {
            if (static_cast<int>(j.rotation_order.axes[static_cast<size_t>(k)]) == axis) {
              row[col + static_cast<int>(c)] = rad_to_deg(angles[k]);
            }
          }
        }
      }
      col += static_cast<int>(j.channels.size());
    }
  }
  return out;
}

}  // namespace footfall::core
