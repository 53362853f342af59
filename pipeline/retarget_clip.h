// Retargeting one loaded clip to one target and measuring the result, the way
// `footfall retarget`, `footfall stats`, `footfall results` and the real-data tests do it:
//   target (preset | inline spec | skeleton file) -> core::retarget -> forward kinematics
//   -> source metrics, retarget metrics (core/metrics.h) and invariants
//   (core/retarget_invariants.h).
// Everything is in the clip's normalised space: metres, Y up.
#pragma once

#include <string>
#include <string_view>

#include "core/clip_stats.h"
#include "core/error.h"
#include "core/kinematics.h"
#include "core/metrics.h"
#include "core/proportions.h"
#include "core/retarget.h"
#include "core/retarget_invariants.h"
#include "pipeline/load_clip.h"

namespace footfall::pipeline {

// The target skeleton for a loaded source. target is a proportion spec
// (core::parse_proportion_spec: a preset or SEGMENT=VALUE list) or the
// path of a .bvh or .asf file whose skeleton's joints map onto the source's by leg chains
// and arm names (core::proportions_from_skeleton; the file is read in metres). A value
// that names an existing file, or ends in .bvh/.asf, is a file. Errors: the file's read
// errors (with its path), the spec's errors, apply_proportions' errors.
core::Result<core::Skeleton> make_target_skeleton(const LoadedClip& source, const std::string& target);

// A target body's skeleton read from a .bvh or .asf file, in metres, with its legs. BVH:
// load_clip(path, options) (units and up axis detected unless options.normalise overrides
// them). ASF: the skeleton alone, in the unit the ASF states unless options.normalise.unit_m
// overrides it; options.joint_map names leg joints. sha256: of the file's bytes. Errors:
// the readers', with the path.
struct TargetSkeleton {
  core::Skeleton skeleton;
  core::LegChains legs;
  std::string sha256;
};
core::Result<TargetSkeleton> read_target_skeleton(const std::string& path, const LoadOptions& options = {});

// Whether a target string names a skeleton file (ends in .bvh or .asf, or names an
// existing file) rather than a proportion spec.
bool is_target_file(const std::string& target);

// The statistics subject of one clip retargeted outside a run (`footfall retarget`,
// Python's measure()): clip = the input's stem; target name = the file's stem or the spec.
core::StatsSubject single_clip_subject(const LoadedClip& source, const std::string& input, const std::string& target);

// A retargeted clip with everything measured on it.
struct RetargetRun {
  core::RetargetResult result;
  core::GlobalPoses poses;                // forward kinematics of result
  core::ClipMetrics source_metrics;       // the source on its own, against its floor estimate
  core::ClipMetrics metrics;              // the result against the scaled source
  core::RetargetInvariants invariants;
};

// Retargets source onto target (same topology: make_target_skeleton) and measures it.
// options.ground_height_m is the plane both retargeting and metrics scale about.
// Errors: those of core::retarget, with the source's path.
core::Result<RetargetRun> retarget_and_measure(const LoadedClip& source, const core::Skeleton& target,
                                               const core::RetargetOptions& options,
                                               const core::MetricThresholds& thresholds = {});

// The two halves of retarget_and_measure, for callers that share the source's own metrics
// over many targets (the pipeline) or time the halves apart.
// retarget_only fills run.result and run.poses; measure_run fills run.metrics and
// run.invariants against source_metrics' contacts (it leaves run.source_metrics alone).
core::Result<RetargetRun> retarget_only(const LoadedClip& source, const core::Skeleton& target,
                                        const core::RetargetOptions& options);
void measure_run(const LoadedClip& source, const core::ClipMetrics& source_metrics, double ground_height_m,
                 const core::MetricThresholds& thresholds, RetargetRun* run);

// Metrics of `result` (a clip with source's topology and frame count, e.g. a file
// `footfall retarget` wrote and load_clip read back) against source, with scale = the
// ratio of their mean leg lengths. Errors: InvalidArgument when joint or frame counts
// differ (file = result's path).
core::Result<core::ClipMetrics> measure_against_source(const LoadedClip& source, const LoadedClip& result,
                                                       double ground_height_m,
                                                       const core::MetricThresholds& thresholds = {});


}  // namespace footfall::pipeline
