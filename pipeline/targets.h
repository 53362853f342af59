// The targets and method variants of a run, resolved from its config before any clip is
// read: presets, segment specs and samples become core::BodyProportions; target skeleton
// files are read and normalised once. Problems are config errors (nothing is run).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/leg_chain.h"
#include "core/proportions.h"
#include "core/retarget.h"
#include "core/skeleton.h"
#include "pipeline/config.h"

namespace footfall::pipeline {

// One resolved target: proportions, or a normalised target skeleton whose proportions are
// measured against each source clip.
struct ResolvedTarget {
  std::string name;
  // What the body is, for tensor headers and the manifest: "preset NAME: SPEC", "SPEC"
  // (segments), "sample seed=S index=I: SPEC", "file NAME sha256=HEX"; SPEC in the
  // target-spec language (core::format_proportion_spec).
  std::string spec;
  std::optional<core::BodyProportions> proportions;
  core::Skeleton skeleton;  // kind File
  core::LegChains legs;     // kind File
};

// Every target of cfg.retarget.targets, samples expanded, in config order. Errors (with
// key paths and positions from cfg.source): a preset or sample core refuses, a target file
// that cannot be read, two targets with the same name.
std::vector<ResolvedTarget> resolve_targets(const RunConfig& cfg, std::vector<ConfigError>* errors);

// A method variant: (method, ground match) and its output folder name: copy, root-scale,
// limb-vector-<ground match> (one per ground_match entry; the others ignore it).
struct Variant {
  core::RetargetMethod method;
  core::GroundMatch ground;
  std::string label;
};
std::vector<Variant> resolve_variants(const RetargetConfig& r);

}  // namespace footfall::pipeline
