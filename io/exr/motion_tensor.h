// The motion tensor: a clip's local rotations and global positions as a two-part OpenEXR
// file, readable by any EXR library (docs/formats.md has the full layout and a Python
// example).
//
// Part "joints" (scanline). Two layouts (TensorLayout, recorded as footfall:layout):
//   time-rows (default): data window width = frames, height = joints; pixel (x = frame,
//     y = joint). A scanline runs along time, which is what ZIP's predictor compresses.
//   frame-rows (format version 1, before footfall:layout existed): width = joints, height =
//     frames; pixel (x = joint, y = frame).
// Every joint of the skeleton is a column/row, end sites included (their positions are the
// toe tips and head tops; their rotations are the identity). Channels:
//   rot.x rot.y rot.z rot.w   local rotation (unit quaternion, x y z w) relative to the parent
//   pos.x pos.y pos.z         global position in metres, Y up
// in ExrOptions::pixel (float32 by default).
//
// Part "frames" (always float32; time-rows: width = frames, height 1; frame-rows: width 1,
// height = frames): one channel per per-frame quantity, named by the caller (e.g. root.x,
// contact.left, distorted, reachable.right), plus "frame", the frame index. Its header
// repeats footfall:fps, formatVersion and layout and lists the channels in the caller's
// order as footfall:frameChannels (the EXR channel list itself is sorted by name).
//
// Header attributes of part "joints" (prefix "footfall:"): jointNames (string vector), parents
// and endSites (float vectors: small integers are exact in float32), fps, scale (double),
// formatVersion (int), layout, units "m", upAxis "Y", channelOrder, rotationSpace,
// positionSpace, footfallVersion, and every caller string attribute (source, sourceSha256,
// target, method, ...). The standard framesPerSecond attribute is set as well when fps is a
// whole number or n/1.001.
//
// Several tensors of one clip go into one multi-part file by encoding each
// (encode_motion_tensor, in parallel if the caller likes) and assembling the bytes with
// assemble_multipart_exr (io/exr/exr_multipart.h): tensor "<name>" is then the parts
// "<name>/joints" and "<name>/frames", read back by read_motion_tensor(path, name).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/kinematics.h"
#include "core/motion.h"
#include "core/schema.h"
#include "core/skeleton.h"
#include "io/exr/exr_options.h"

namespace footfall::io {

// Version 2 added footfall:layout (and the time-rows layout); version 1 files have no
// layout attribute and are frame-rows. The writer writes version 2 for both layouts.
inline constexpr int kMotionTensorFormatVersion = 2;
inline constexpr const char* kMotionTensorJointsPart = "joints";
inline constexpr const char* kMotionTensorFramesPart = "frames";

// Which axis of the "joints" part is time (see the top of this file).
enum class TensorLayout {
  TimeRows,   // x = frame, y = joint: one scanline per joint
  FrameRows,  // x = joint, y = frame: one scanline per frame (the version-1 layout)
};
// Spellings (footfall:layout, configs): time-rows | frame-rows.
inline constexpr core::EnumName<TensorLayout> kTensorLayoutNames[] = {{TensorLayout::TimeRows, "time-rows"},
                                                                      {TensorLayout::FrameRows, "frame-rows"}};
// "time-rows", "frame-rows".
std::string_view tensor_layout_name(TensorLayout layout);
// Parses the names above (case-insensitive); false on anything else.
bool parse_tensor_layout(std::string_view text, TensorLayout* out);

struct TensorInput {
  // Not owned; must outlive the call. motion->num_joints == poses->num_joints ==
  // skeleton->num_joints() and motion->num_frames == poses->num_frames, else InvalidArgument.
  const core::Skeleton* skeleton = nullptr;
  const core::Motion* motion = nullptr;       // local rotations are written
  const core::GlobalPoses* poses = nullptr;   // global positions, metres, Y up
  // Per-frame channels: frame_channels[frame * n + c] with n = frame_channel_names.size().
  // Names must be non-empty, unique and not "frame": the writer always adds a channel
  // "frame" holding the frame index (0, 1, ...). May be empty.
  std::vector<std::string> frame_channel_names;
  std::vector<float> frame_channels;
  // Written as "footfall:<key>" string attributes, e.g. {"source", "cmu/02_01.bvh"},
  // {"sourceSha256", "<hex>"}, {"target", "<target spec>"}, {"method", "qu2012"}.
  // Keys must be non-empty and must not collide with the attributes the writer sets.
  std::map<std::string, std::string> string_attributes;
  double fps = 0.0;      // > 0
  double scale = 1.0;    // retargeting scale factor (target leg / source leg)
  std::string footfall_version;  // e.g. "0.1.0"; written as footfall:footfallVersion
  // time-rows: ZIP makes float32 files much smaller at the same speed (docs/formats.md,
  // section 4); frame-rows lets a reader fetch a range of frames without the rest.
  TensorLayout layout = TensorLayout::TimeRows;
};

// Writes the tensor to path (via a temporary name in the same folder and a rename).
// Errors: InvalidArgument for inconsistent inputs (sizes, names, fps), NonFinite for a NaN
// or infinite value, TooLarge for more than 2^31-1 frames or joints, Io when the file
// cannot be written. Never throws. Safe to call from several threads for different paths.
core::Status write_motion_tensor(const std::string& path, const TensorInput& input,
                                 const ExrOptions& options = {});

// Encodes the tensor into memory (the bytes write_motion_tensor would write).
core::Result<std::string> encode_motion_tensor(const TensorInput& input,
                                               const ExrOptions& options = {});

// What read_motion_tensor returns. Arrays are frame-major like core::Motion.
struct MotionTensor {
  int num_frames = 0;
  int num_joints = 0;
  std::vector<std::string> joint_names;
  std::vector<int> parents;
  std::vector<bool> end_sites;
  std::vector<float> rotations;   // [(frame * num_joints + joint) * 4 + k], k = x y z w
  std::vector<float> positions;   // [(frame * num_joints + joint) * 3 + k], k = x y z
  std::vector<std::string> frame_channel_names;  // in the file's (alphabetical) order
  std::vector<float> frame_channels;             // [frame * names.size() + c]
  double fps = 0.0;
  double scale = 0.0;
  int format_version = 0;
  TensorLayout layout = TensorLayout::FrameRows;  // of the file; the arrays are frame-major either way
  ExrPixelType pixel = ExrPixelType::Float;      // of the "joints" part
  ExrCompression compression = ExrCompression::None;
  // Every string attribute of the "joints" part whose name starts with "footfall:", with
  // the prefix removed (units, upAxis, channelOrder, source, ...).
  std::map<std::string, std::string> string_attributes;

  size_t index(int frame, int joint) const {
    return static_cast<size_t>(frame) * static_cast<size_t>(num_joints) + static_cast<size_t>(joint);
  }
  // Column of the named per-frame channel in frame_channels, or -1 when absent.
  int frame_channel(const std::string& name) const;
};

// Reads one tensor: with name "" the file written by write_motion_tensor (parts "joints"
// and "frames"), else tensor `name` of a multi-part file (parts "<name>/joints" and
// "<name>/frames"). Reads both layouts and format versions 1 and 2. Errors: Io when the
// file cannot be read or is not an OpenEXR file, Syntax when it lacks the parts (the
// message names the missing part), channels or attributes above, they disagree in size, or
// the format version or footfall:layout is one this reader does not know. Never throws.
// Safe to call from several threads.
core::Result<MotionTensor> read_motion_tensor(const std::string& path, const std::string& name = "");

// The tensors in a file, in the file's part order: every name N with parts "N/joints" and
// "N/frames", and "" when the file has the single-tensor parts "joints" and "frames". Only
// the headers are read. Errors: Io as above.
core::Result<std::vector<std::string>> list_motion_tensors(const std::string& path);

}  // namespace footfall::io
