// Loading one motion file into a trusted, normalised clip, the way every command does it:
//   read (by extension) -> frame time (override > known header issue > header) -> build_clip
//   -> leg chains -> converter-frame trimming -> metres and Y-up -> forward kinematics ->
//   range check -> floor.
// Each step's decision is kept in the result, so `inspect` can report it and the manifest
// can record it. Every command loads through here, so every command accepts and refuses
// the same files with the same message (docs/conventions.md, "What is refused").
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/clip.h"
#include "core/converter_frames.h"
#include "core/error.h"
#include "core/floor.h"
#include "core/frame_rate.h"
#include "core/kinematics.h"
#include "core/leg_chain.h"
#include "core/normalise.h"

namespace footfall::pipeline {

struct LoadOptions {
  std::string skeleton_path;                       // ASF for an AMC file; "" = CMU layout
  core::NormaliseOptions normalise;                // unit and up-axis overrides
  core::FrameRateOverrides frame_rate;             // per-file / per-folder fps rules
  std::optional<double> fps;                       // explicit fps for this file (wins over rules)
  core::LegJointMap joint_map;                     // leg role -> joint name overrides
  std::optional<int> trim_frames;                  // converter frames to trim; nullopt = detect
  core::TranslationConvention translation = core::TranslationConvention::Auto;
  // A target skeleton file: only its skeleton is used, so a file with no frames is accepted.
  bool skeleton_only = false;
};

struct LoadedClip {
  core::Clip clip;                  // trimmed, in metres, Y-up
  core::LegChains legs;
  core::GlobalPoses poses;          // forward kinematics of clip
  core::FloorEstimate floor;
  core::NormaliseReport normalise;
  core::ConverterFrames converter;  // what was trimmed and why (count may come from options)
  bool trim_from_options = false;
  core::FrameRateDecision frame_rate;
  std::int64_t declared_frames = 0;
  std::string sha256;               // of the motion file's bytes
  std::uint64_t bytes = 0;
};

// Errors carry the file's path; reader errors keep their line and column. Besides the
// readers' and build_clip's errors: EmptyClip (at the frame count) for a motion file with no
// frames, or when options.trim_frames would trim all of them; ValueRange from
// check_positions.
core::Result<LoadedClip> load_clip(const std::string& path, const LoadOptions& options = {});

// What `inspect` reports, without the clip's poses: load_clip's result with `poses` left
// empty (and `sha256` too unless with_sha256), through the same steps with the same checks
// and errors. The range check and the floor read forward kinematics a block of frames at a
// time instead of the whole clip's, so floor is bit for bit load_clip's.
core::Result<LoadedClip> load_clip_report(const std::string& path, const LoadOptions& options,
                                          bool with_sha256);

// The range check load_clip ends with, for callers that change the motion afterwards (the
// run's resampling): every global joint position in clip.poses is finite and within
// core::kMaxAbsValue metres, and the mean leg is at least 1 / core::kMaxAbsValue metres
// long. The file's own numbers are within that bound in file units; a unit (an option, or
// the unit a file states) can still scale them beyond it, or shrink the body to nothing.
// Errors: ValueRange naming the file, the frame (as the file numbers it, from 1, unless
// resampled), the joint and the unit.
core::Status check_positions(const LoadedClip& clip, const std::string& path, bool resampled = false);

// Its parts, for checks of motion derived from a clip (the run checks retargeted poses):
// the first frame and joint whose global position is not finite or has a coordinate beyond
// limit_m in magnitude, if any ...
struct PositionFault {
  int frame = 0;  // 0-based index into the poses
  int joint = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};
std::optional<PositionFault> find_implausible_position(const core::GlobalPoses& poses,
                                                       double limit_m = core::kMaxAbsValue);
// ... and a 0-based frame of clip named as in messages: "frame 7", the file's 1-based
// number (before trimming), or "resampled frame 7" after resampling.
std::string frame_label(const LoadedClip& clip, int frame, bool resampled);

}  // namespace footfall::pipeline
