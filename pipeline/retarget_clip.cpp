#include "pipeline/retarget_clip.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/ascii.h"
#include "io/asf_amc/asf_reader.h"
#include "io/file_bytes.h"
#include "io/hash.h"

namespace footfall::pipeline {
namespace {

core::Error invalid(std::string message, const std::string& file = "") {
  return core::make_error(core::ErrorCode::InvalidArgument, file, 0, 0, std::move(message));
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

core::Result<TargetSkeleton> read_target_skeleton(const std::string& path, const LoadOptions& options) {
  TargetSkeleton out;
  if (!ends_with(core::ascii_lowercase(path), ".asf")) {
    LoadOptions skeleton_options = options;
    skeleton_options.skeleton_only = true;  // a skeleton file needs no frames
    auto loaded = load_clip(path, skeleton_options);
    if (!loaded.ok()) return loaded.error();
    out.skeleton = loaded->clip.skeleton;
    out.legs = loaded->legs;
    out.sha256 = loaded->sha256;
    return out;
  }
  auto with_path = [&](core::Error e) {
    if (e.file.empty()) e.file = path;
    return e;
  };
  auto bytes = io::read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  out.sha256 = io::sha256_hex(*bytes);
  auto asf = io::read_asf(path);
  if (!asf.ok()) return asf.error();
  core::RawClip raw = asf->skeleton_only;
  core::BuildOptions build;
  build.frame_time_s = 1.0 / 120.0;  // no motion: any valid frame time
  raw.declared_frames = 0;
  auto clip = core::build_clip(raw, build);
  if (!clip.ok()) return with_path(clip.error());
  auto legs = core::find_leg_chains(clip->skeleton, options.joint_map);
  if (!legs.ok()) return with_path(legs.error());
  auto report = core::normalise(*clip, *legs, options.normalise, raw.stated_unit_m, raw.stated_up);
  if (!report.ok()) return with_path(report.error());
  out.skeleton = clip->skeleton;
  out.legs = *legs;
  return out;
}

core::Result<core::Skeleton> make_target_skeleton(const LoadedClip& source, const std::string& target) {
  core::BodyProportions proportions;
  if (is_target_file(target)) {
    auto file = read_target_skeleton(target);
    if (!file.ok()) return file.error();
    auto p = core::proportions_from_skeleton(source.clip.skeleton, source.legs, file->skeleton, file->legs);
    if (!p.ok()) {
      core::Error e = p.error();
      if (e.file.empty()) e.file = target;
      return e;
    }
    proportions = *p;
    proportions.name = std::filesystem::path(target).stem().string();
  } else {
    auto p = core::parse_proportion_spec(target);
    if (!p.ok()) return p.error();
    proportions = *p;
  }
  auto skeleton = core::apply_proportions(source.clip.skeleton, source.legs, proportions);
  if (!skeleton.ok()) {
    core::Error e = skeleton.error();
    if (e.file.empty()) e.file = source.clip.info.source_path;
    return e;
  }
  return *skeleton;
}

core::Result<RetargetRun> retarget_only(const LoadedClip& source, const core::Skeleton& target,
                                        const core::RetargetOptions& options) {
  auto result = core::retarget(source.clip, source.legs, target, options);
  if (!result.ok()) {
    core::Error e = result.error();
    if (e.file.empty()) e.file = source.clip.info.source_path;
    return e;
  }
  RetargetRun run;
  run.result = std::move(*result);
  core::forward_kinematics(run.result.skeleton, run.result.motion, &run.poses);
  return run;
}

void measure_run(const LoadedClip& source, const core::ClipMetrics& source_metrics, double ground_height_m,
                 const core::MetricThresholds& thresholds, RetargetRun* run) {
  core::RetargetReference reference;
  reference.scale = run->result.scale;
  reference.ground_height_m = ground_height_m;
  run->metrics = core::measure_retarget(source.poses, source_metrics.contacts, run->poses,
                                        source.clip.motion.frame_time_s,
                                        core::pelvis_joint(source.clip.skeleton, source.legs), reference, thresholds);
  run->invariants = core::measure_invariants(source.clip, source.legs, run->result, ground_height_m);
}

core::Result<RetargetRun> retarget_and_measure(const LoadedClip& source, const core::Skeleton& target,
                                               const core::RetargetOptions& options,
                                               const core::MetricThresholds& thresholds) {
  auto run = retarget_only(source, target, options);
  if (!run.ok()) return run;
  run->source_metrics = core::measure_source(source.poses, source.clip.motion.frame_time_s, source.legs,
                                             source.floor.height_m, thresholds);
  measure_run(source, run->source_metrics, options.ground_height_m, thresholds, &*run);
  return run;
}

core::Result<core::ClipMetrics> measure_against_source(const LoadedClip& source, const LoadedClip& result,
                                                       double ground_height_m,
                                                       const core::MetricThresholds& thresholds) {
  const std::string& path = result.clip.info.source_path;
  if (result.clip.skeleton.num_joints() != source.clip.skeleton.num_joints()) {
    return invalid("has " + std::to_string(result.clip.skeleton.num_joints()) + " joints, the reference " +
                       std::to_string(source.clip.skeleton.num_joints()) + ": not a retarget of it",
                   path);
  }
  if (result.clip.motion.num_frames != source.clip.motion.num_frames) {
    return invalid("has " + std::to_string(result.clip.motion.num_frames) + " frames, the reference " +
                       std::to_string(source.clip.motion.num_frames) + ": not a retarget of it",
                   path);
  }
  const double source_leg = core::mean_leg_length(source.clip.skeleton, source.legs);
  if (!(source_leg > 0.0)) return invalid("the reference's legs have zero length", source.clip.info.source_path);
  const double dt = source.clip.motion.frame_time_s;
  const core::ClipMetrics source_metrics =
      core::measure_source(source.poses, dt, source.legs, source.floor.height_m, thresholds);
  core::RetargetReference reference;
  reference.scale = core::mean_leg_length(result.clip.skeleton, source.legs) / source_leg;
  reference.ground_height_m = ground_height_m;
  return core::measure_retarget(source.poses, source_metrics.contacts, result.poses, dt,
                                core::pelvis_joint(source.clip.skeleton, source.legs), reference, thresholds);
}

bool is_target_file(const std::string& target) {
  const std::string l = core::ascii_lowercase(target);
  if (ends_with(l, ".bvh") || ends_with(l, ".asf")) return true;
  std::error_code ec;
  return std::filesystem::is_regular_file(target, ec);
}

core::StatsSubject single_clip_subject(const LoadedClip& source, const std::string& input, const std::string& target) {
  const std::string name = is_target_file(target) ? std::filesystem::path(target).stem().string() : target;
  return {std::filesystem::path(input).stem().string(), input, source.sha256, name, target};
}

}  // namespace footfall::pipeline
