// Acclaim AMC motion reader (CMU motion capture database), on a skeleton from parse_asf.
//
// An AMC file is a header (`#` comments, `:FULLY-SPECIFIED`, `:DEGREES` or `:RADIANS`)
// followed by frames: a line holding the frame number, then one line per bone that has
// dofs, `<bone> <value>...`, values in the order of the bone's `dof` line (the root's in
// its `order` line). Lines of a frame may come in any order; the result holds them in
// skeleton (joint) order. Bones without dofs may be listed with no values and are ignored.
//
// The result is a RawClip on the ASF skeleton (AsfSkeleton::skeleton_only's joints):
//   * values: frames x channels_per_frame, angles in the AMC's unit (angle_unit; the ASF's
//     unit when the AMC header names none), root translation in ASF length units;
//   * declared_frames: the number of frames found (AMC has no frame count);
//   * frame_time_s = kAmcDefaultFrameTimeS (1/120 s, the CMU capture rate; AMC files do
//     not state a rate; subjects captured at 60 fps need BuildOptions::frame_time_s);
//   * motion_line, frames_line and frames_column: where the first frame number is;
//     stated_unit_m, stated_up from the ASF.
//
// Errors (path:line:column of the AMC): Syntax (a bone line before the first frame number),
// AmcBoneCount (a frame misses a bone or lists one twice; reported at the frame-number line
// or at the duplicate), AmcUnknownBone, ChannelCount (a bone line with the wrong number of
// values), BadNumber, NonFinite (NaN, infinity or a literal beyond double range), ValueRange
// (a value beyond core::kMaxAbsValue; messages number frames from 1 as they appear, and give
// the file's own frame number when it differs), FrameCount (frame numbers not consecutive),
// EmptyClip (no frames), TooLarge (frame number beyond int, or more values than memory
// allows).
// SkeletonNotFound from read_amc when the ASF cannot be located. No input crashes, hangs or
// allocates more than a small multiple of its size plus one frame; no global state.
#pragma once

#include <string>
#include <string_view>

#include "core/error.h"
#include "core/raw_clip.h"
#include "io/asf_amc/asf_reader.h"

namespace footfall::io {

// Frame time given to AMC clips: CMU captured at 120 frames per second.
constexpr double kAmcDefaultFrameTimeS = 1.0 / 120.0;

// Parses AMC text against skeleton; path is used in errors and as RawClip::path, and
// skeleton.skeleton_only.path becomes RawClip::skeleton_path.
core::Result<core::RawClip> parse_amc(std::string_view text, const std::string& path,
                                      const AsfSkeleton& skeleton);

// The ASF for an AMC by the CMU layout: "<dir>/02_01.amc" -> "<dir>/02.asf" (the part of the
// file name before the first '_'), else "<dir>/02_01.asf" (same name). "" when neither exists.
std::string find_asf_for_amc(const std::string& amc_path);

// Reads an AMC file and its skeleton: skeleton_path when non-empty, else the ASF found by
// find_asf_for_amc. Errors: Io/TooLarge reading the AMC; SkeletonNotFound naming the
// path(s) tried; the errors of read_asf and parse_amc.
core::Result<core::RawClip> read_amc(const std::string& amc_path, const std::string& skeleton_path = "");

}  // namespace footfall::io
