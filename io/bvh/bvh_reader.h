// BVH reader: Biovision hierarchy text -> core::RawClip, exactly as the file says.
//
// What it accepts (everything real files contain):
// - HIERARCHY, one ROOT, nested JOINT and End Site blocks, each with OFFSET and CHANNELS
//   (any order inside a block; End Site has OFFSET only). Keywords ignore ASCII case.
//   A joint's name is the rest of its ROOT/JOINT line, trimmed (names may hold spaces,
//   as 3ds Max Biped writes "Bip01 L Thigh").
// - Any rotation order per joint, mixed within a file, and translation channels on any
//   joint; channel names ignore case ("Xposition" ... "Zrotation").
// - LF, CRLF or a mix of both, tabs, blank lines, a UTF-8 byte-order mark, no final
//   newline, "Frames:" / "Frame Time:" with any spacing (or none) around the colon.
// - Numbers with or without a leading digit (".0083333"), with exponents ("1e-05"),
//   with a leading '+'. Values are the correctly rounded doubles of their text.
// - MOTION data one frame per line (blank lines between frames are skipped). "Frames: 0"
//   is a skeleton-only file (a target body); pipeline::load_clip refuses it as motion.
//
// What it fills in core::RawClip: path and skeleton_path (= path), format Bvh, joints
// parents first in file order, with end sites as joints (end_site = true, no channels,
// named "<parent>_End", a second end site of the same parent "<parent>_End2", ...); each
// joint's offset (file units), channels in file order, rotation_order (the order of its
// rotation channels, outermost first = file order; with fewer than three rotation
// channels the present axes come first in file order, then the missing ones in X, Y, Z
// order; joints without rotation channels keep the default ZYX) and the line of its
// ROOT/JOINT/End keyword. declared_frames (with frames_line and frames_column, the
// position of the count), frame_time_s, frame_time_line, motion_line (line of the first
// frame), channels_per_frame and values (frames x channels, as written) are set; angle_unit = Degrees; BVH states no unit or up axis, so stated_unit_m
// and stated_up stay empty.
//
// Bad input never crashes, hangs, recurses or allocates out of proportion to the input:
// it returns an Error with path, 1-based line and column and one of these codes:
//   Syntax          unexpected token, garbage or binary data, missing OFFSET/CHANNELS
//   UnexpectedEnd   the text ends inside a construct (e.g. after "OFFSET 1 2")
//   BadNumber       a number token that is not a number ("1.2.3", "12abc")
//   NonFinite       NaN or infinity in an OFFSET or the motion data
//   ValueRange      an OFFSET component or motion value beyond core::kMaxAbsValue (1e6)
//                   in magnitude; the message names the frame (1-based, counted in the
//                   MOTION section) and the joint and channel
//   ChannelCount    CHANNELS count outside 0..6, fewer/more names than the count, a
//                   channel listed twice, End Site with CHANNELS, no channels at all,
//                   or a motion line holding fewer/more values than the channels
//   UnknownChannel  a channel name that is not one of the six BVH channels
//   FrameCount      "Frames:" negative, not an integer, over 2^31-1 or larger than the
//                   remaining bytes could hold (each value needs >= 2 bytes); fewer or
//                   more frame lines than declared
//   FrameTime       frame time outside [core::kMinFrameTimeS, core::kMaxFrameTimeS]
//                   (zero, negative, NaN, infinite, or absurd)
//   Hierarchy       unbalanced braces, a second ROOT, duplicate joint names, no joints
//   TooDeep         nesting deeper than kMaxBvhDepth
//   TooLarge        more than kMaxBvhJoints joints, or text over 2 GiB
// Thread-safe: no global state.
#pragma once

#include <string>
#include <string_view>

#include "core/error.h"
#include "core/raw_clip.h"

namespace footfall::io {

// Deepest joint nesting accepted (the root is depth 0). Real skeletons stay under 40.
inline constexpr int kMaxBvhDepth = 512;
// Most joints accepted in one file (real skeletons have tens to a few hundred).
inline constexpr int kMaxBvhJoints = 1 << 16;

// Parses BVH text; path is used only in errors and copied into the RawClip.
core::Result<core::RawClip> parse_bvh(std::string_view text, const std::string& path);

// read_file_bytes(path) + parse_bvh. Errors: Io / TooLarge from reading, then as above.
core::Result<core::RawClip> read_bvh(const std::string& path);

}  // namespace footfall::io
