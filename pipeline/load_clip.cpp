#include "pipeline/load_clip.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "io/file_bytes.h"
#include "io/hash.h"
#include "io/read_clip.h"

namespace footfall::pipeline {
namespace {

core::Error with_file(core::Error e, const std::string& path) {
  if (e.file.empty()) e.file = path;
  return e;
}

std::string unit_text(const core::UnitGuess& unit) {
  return fmt::format("{:.6g} m per file unit ({})", unit.unit_m, core::value_source_name(unit.source));
}

}  // namespace

std::optional<PositionFault> find_implausible_position(const core::GlobalPoses& poses, double limit_m) {
  for (int f = 0; f < poses.num_frames; ++f) {
    for (int j = 0; j < poses.num_joints; ++j) {
      const Eigen::Vector3d& p = poses.position(f, j);
      // Written so that NaN fails too.
      if (!(std::abs(p.x()) <= limit_m && std::abs(p.y()) <= limit_m && std::abs(p.z()) <= limit_m)) {
        return PositionFault{f, j, p};
      }
    }
  }
  return std::nullopt;
}

std::string frame_label(const LoadedClip& clip, int frame, bool resampled) {
  return resampled ? fmt::format("resampled frame {}", frame + 1)
                   : fmt::format("frame {}", frame + 1 + clip.clip.info.trimmed_leading_frames);
}

namespace {

// check_positions' error for a fault found in the clip's poses.
core::Error position_error(const LoadedClip& lc, const std::string& path, const PositionFault& fault, bool resampled) {
  const Eigen::Vector3d& p = fault.position;
  return core::make_error(core::ErrorCode::ValueRange, path, 0, 0,
                          fmt::format("{}: joint '{}' is at ({:.6g}, {:.6g}, {:.6g}) m with {}, beyond the "
                                      "1e6 m any capture plausibly spans: check the unit",
                                      frame_label(lc, fault.frame, resampled),
                                      lc.clip.skeleton.joints[static_cast<size_t>(fault.joint)].name, p.x(), p.y(),
                                      p.z(), unit_text(lc.normalise.unit)));
}

// check_positions' second half: the legs' length.
core::Status check_leg_length(const LoadedClip& lc, const std::string& path) {
  const double leg_m = core::mean_leg_length(lc.clip.skeleton, lc.legs);
  if (!(leg_m >= 1.0 / core::kMaxAbsValue)) {
    return core::make_error(core::ErrorCode::ValueRange, path, 0, 0,
                            fmt::format("the legs measure {:.6g} m (hip to ankle) with {}, shorter than the "
                                        "1e-6 m any body plausibly has: check the unit and the leg OFFSETs",
                                        leg_m, unit_text(lc.normalise.unit)));
  }
  return core::Ok{};
}

// load_clip up to the normalised clip: all but forward kinematics, the range check and the floor.
core::Result<LoadedClip> load_normalised(const std::string& path, const LoadOptions& options, bool with_sha256) {
  auto bytes = io::read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  auto raw = io::parse_clip(*bytes, path, options.skeleton_path);
  if (!raw.ok()) return raw.error();

  LoadedClip out;
  if (with_sha256) out.sha256 = io::sha256_hex(*bytes);
  out.bytes = bytes->size();
  out.declared_frames = raw->declared_frames;

  if (options.fps) {
    if (!(*options.fps > 0.0)) {
      return core::make_error(core::ErrorCode::InvalidArgument, path, 0, 0, "fps override must be positive");
    }
    out.frame_rate = {1.0 / *options.fps, core::FrameRateSource::Override, "fps given for this file"};
  } else {
    out.frame_rate = core::resolve_frame_time(options.frame_rate, path, raw->frame_time_s);
  }
  core::BuildOptions build;
  build.translation_convention = options.translation;
  if (out.frame_rate.frame_time_s > 0.0) build.frame_time_s = out.frame_rate.frame_time_s;
  auto clip = core::build_clip(*raw, build);
  if (!clip.ok()) return with_file(clip.error(), path);
  out.clip = std::move(*clip);
  const int frames = out.clip.motion.num_frames;
  if (frames == 0 && !options.skeleton_only) {
    return core::make_error(core::ErrorCode::EmptyClip, path, raw->frames_line, raw->frames_column,
                            "the file holds no frames of motion");
  }

  auto legs = core::find_leg_chains(out.clip.skeleton, options.joint_map);
  if (!legs.ok()) return with_file(legs.error(), path);
  out.legs = *legs;

  if (options.trim_frames) {
    if (*options.trim_frames >= frames && frames > 0 && !options.skeleton_only) {
      return core::make_error(core::ErrorCode::EmptyClip, path, raw->frames_line, raw->frames_column,
                              fmt::format("trimming {} converter frame(s), as configured, leaves none of the "
                                          "file's {} frame(s)",
                                          *options.trim_frames, frames));
    }
    out.converter.count = std::max(0, std::min(*options.trim_frames, frames - 1));
    out.trim_from_options = true;
  } else {
    out.converter = core::detect_converter_frames(out.clip);
  }
  core::trim_leading_frames(out.clip, out.converter.count);

  auto report = core::normalise(out.clip, out.legs, options.normalise, raw->stated_unit_m, raw->stated_up);
  if (!report.ok()) return with_file(report.error(), path);
  out.normalise = *report;
  return out;
}

}  // namespace

core::Status check_positions(const LoadedClip& lc, const std::string& path, bool resampled) {
  if (const auto fault = find_implausible_position(lc.poses)) return position_error(lc, path, *fault, resampled);
  return check_leg_length(lc, path);
}

core::Result<LoadedClip> load_clip(const std::string& path, const LoadOptions& options) {
  auto out = load_normalised(path, options, /*with_sha256=*/true);
  if (!out.ok()) return out;
  core::forward_kinematics(out->clip.skeleton, out->clip.motion, &out->poses);
  if (auto in_range = check_positions(*out, path); !in_range.ok()) return in_range.error();
  out->floor = core::estimate_floor(out->clip.skeleton, out->poses, out->legs);
  return out;
}

core::Result<LoadedClip> load_clip_report(const std::string& path, const LoadOptions& options, bool with_sha256) {
  auto out = load_normalised(path, options, with_sha256);
  if (!out.ok()) return out;
  const core::Skeleton& skeleton = out->clip.skeleton;
  const core::Motion& motion = out->clip.motion;
  // Forward kinematics a block of frames at a time into one reused buffer: the range check
  // reads every joint of a block, the floor keeps only its points' tracks.
  constexpr int kBlock = 64;
  core::GlobalPoses block;
  block.num_joints = skeleton.num_joints();
  block.positions.resize(static_cast<size_t>(kBlock) * static_cast<size_t>(block.num_joints));
  block.rotations.resize(block.positions.size());
  const std::vector<int> points = core::floor_points(out->legs);
  core::JointTracks feet, part;
  feet.joints = core::track_joints(points, block.num_joints);
  feet.num_frames = motion.num_frames;
  feet.positions.reserve(static_cast<size_t>(motion.num_frames) * feet.joints.size());
  feet.rotations.reserve(feet.positions.capacity());
  for (int first = 0; first < motion.num_frames; first += kBlock) {
    block.num_frames = std::min(kBlock, motion.num_frames - first);
    for (int f = 0; f < block.num_frames; ++f) {
      core::forward_kinematics_frame(skeleton, motion, first + f, block.positions.data() + block.index(f, 0),
                                     block.rotations.data() + block.index(f, 0));
    }
    if (auto fault = find_implausible_position(block)) {
      fault->frame += first;
      return position_error(*out, path, *fault, /*resampled=*/false);
    }
    core::gather_tracks(block, points, &part);
    feet.positions.insert(feet.positions.end(), part.positions.begin(), part.positions.end());
    feet.rotations.insert(feet.rotations.end(), part.rotations.begin(), part.rotations.end());
  }
  if (auto legs = check_leg_length(*out, path); !legs.ok()) return legs.error();
  out->floor = core::estimate_floor(feet, out->legs);
  return out;
}

}  // namespace footfall::pipeline
