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

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool looks_like_file(const std::string& target) {
  const std::string l = core::ascii_lowercase(target);
  if (ends_with(l, ".bvh") || ends_with(l, ".asf")) return true;
  std::error_code ec;
  return std::filesystem::is_regular_file(target, ec);
}

}  // namespace

core::Result<core::BodyProportions> parse_proportion_spec(std::string_view spec) {
  spec = trim(spec);
  if (spec.empty()) return invalid("empty target spec");
  if (spec.find('=') == std::string_view::npos) {
    auto preset = core::proportion_preset(spec);
    if (preset.ok()) return preset;
    std::string names;
    for (std::string_view n : core::proportion_preset_names()) names += (names.empty() ? "" : ", ") + std::string(n);
    return invalid("unknown target '" + std::string(spec) + "': not a preset (" + names +
                   "), not SEGMENT=VALUE pairs, not a .bvh/.asf file");
  }
  core::BodyProportions out;
  out.name = std::string(spec);
  std::array<bool, core::kSegmentCount> seen{};
  size_t start = 0;
  while (start <= spec.size()) {
    const size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string_view item = trim(spec.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) {
      if (comma >= spec.size()) break;
      return invalid("empty item in target spec '" + std::string(spec) + "'");
    }
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      return invalid("target spec item '" + std::string(item) + "' is not SEGMENT=VALUE");
    }
    std::string name = core::ascii_lowercase(trim(item.substr(0, eq)));
    std::replace(name.begin(), name.end(), '-', '_');
    core::Segment segment{};
    if (!core::parse_segment(name, &segment)) {
      return invalid("unknown segment '" + name +
                     "' in target spec (thigh, shin, foot, toe, pelvis_width, spine, neck_head, upper_arm, "
                     "forearm, hand, uniform)");
    }
    std::string_view value = trim(item.substr(eq + 1));
    const bool metres = !value.empty() && (value.back() == 'm' || value.back() == 'M');
    if (metres) value.remove_suffix(1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (ec != std::errc() || ptr != value.data() + value.size() || !std::isfinite(v) || !(v > 0.0)) {
      return invalid("segment '" + name + "' needs a positive factor or a length like 0.195m, got '" +
                     std::string(trim(item.substr(eq + 1))) + "'");
    }
    const size_t index = static_cast<size_t>(segment);
    if (seen[index]) return invalid("segment '" + name + "' given twice in target spec");
    seen[index] = true;
    if (metres) {
      if (segment == core::Segment::Uniform) return invalid("uniform takes a factor, not a length in metres");
      out.set_length_m(segment, v);
    } else {
      out.set_factor(segment, v);
    }
    if (comma >= spec.size()) break;
  }
  return out;
}

core::Result<TargetSkeleton> read_target_skeleton(const std::string& path, const LoadOptions& options) {
  TargetSkeleton out;
  if (!ends_with(core::ascii_lowercase(path), ".asf")) {
    auto loaded = load_clip(path, options);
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
  if (looks_like_file(target)) {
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
    auto p = parse_proportion_spec(target);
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

std::string_view method_name(core::RetargetMethod method) {
  switch (method) {
    case core::RetargetMethod::Copy: return "copy";
    case core::RetargetMethod::RootScale: return "root-scale";
    case core::RetargetMethod::LimbVector: return "limb-vector";
  }
  return "?";
}

std::string_view ground_match_name(core::GroundMatch rule) {
  return rule == core::GroundMatch::Paper ? "paper" : "robust";
}

bool parse_method(std::string_view name, core::RetargetMethod* out) {
  for (auto m : {core::RetargetMethod::Copy, core::RetargetMethod::RootScale, core::RetargetMethod::LimbVector}) {
    if (name == method_name(m)) {
      *out = m;
      return true;
    }
  }
  return false;
}

bool parse_ground_match(std::string_view name, core::GroundMatch* out) {
  for (auto g : {core::GroundMatch::Paper, core::GroundMatch::Robust}) {
    if (name == ground_match_name(g)) {
      *out = g;
      return true;
    }
  }
  return false;
}

}  // namespace footfall::pipeline
