// footfall retarget IN --target SPEC|FILE [--method ...] [--ground-match ...] -o OUT.bvh
// [--stats stats.json]: one clip onto one target body, with its distortion metrics.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "core/ascii.h"
#include "core/clip_stats.h"
#include "io/bvh/bvh_writer.h"
#include "io/file_bytes.h"
#include "io/report/stats_json.h"
#include "pipeline/retarget_clip.h"
#include "tools/footfall/command.h"
#include "tools/footfall/report.h"

namespace footfall::cli {
namespace {

struct RetargetArgs {
  std::string input;
  std::string target;
  std::string method = "limb-vector";
  std::string ground_match = "robust";
  std::string output;
  std::string stats;
  std::string skeleton;
  double ground_height_m = 0.0;
  bool anchor_first_frame = false;
  bool quiet = false;
};

std::string target_help() {
  std::string presets;
  for (const core::ProportionPreset& p : core::proportion_presets()) {
    presets += (presets.empty() ? "" : "; ") + std::string(p.name) + " (" + std::string(p.description) + ")";
  }
  std::string segments;
  for (std::string_view n : core::kSegmentNames) segments += (segments.empty() ? "" : ", ") + std::string(n);
  return "Target body. A preset: " + presets +
         ". Or an inline spec SEGMENT=VALUE,... with segments " + segments +
         "; VALUE a factor of the source's own segment length (0.6) or a length in metres with an m suffix "
         "(0.195m), uniform also leg-ratio; a segment's value is its own (thigh=0.5,uniform=0.6 makes the thigh "
         "half the source's), segments not given take the uniform factor (default 1); e.g. "
         "'thigh=0.195m,shin=0.341m,uniform=0.6'. Or a .bvh/.asf file whose skeleton maps onto the source's "
         "(its segment lengths become the target's). docs/method.md has the full language.";
}

int run_retarget(const RetargetArgs& a) {
  core::RetargetOptions options;
  if (a.output == "-" && a.stats == "-") {
    std::cerr << "footfall retarget: only one of -o and --stats may be '-' (standard output)\n";
    return 2;
  }
  const auto method = core::parse_enum<core::RetargetMethod>(core::kRetargetMethodNames, a.method);
  if (!method) {
    std::cerr << "footfall retarget: --method must be one of "
              << core::enum_names_text<core::RetargetMethod>(core::kRetargetMethodNames) << ", got '" << a.method << "'\n";
    return 2;
  }
  options.method = *method;
  const auto ground = core::parse_enum<core::GroundMatch>(core::kGroundMatchNames, a.ground_match);
  if (!ground) {
    std::cerr << "footfall retarget: --ground-match must be one of "
              << core::enum_names_text<core::GroundMatch>(core::kGroundMatchNames) << ", got '" << a.ground_match << "'\n";
    return 2;
  }
  options.ground_match = *ground;
  options.ground_height_m = a.ground_height_m;
  options.anchor_first_frame = a.anchor_first_frame;
  // A spec (not a file) is checked before anything is read: a bad spec is a usage error.
  const bool is_file = pipeline::is_target_file(a.target);
  if (!is_file) {
    auto spec = core::parse_proportion_spec(a.target);
    if (!spec.ok()) {
      std::cerr << "footfall retarget: --target: " << spec.error().message << "\n";
      return 2;
    }
  }

  pipeline::LoadOptions load;
  load.skeleton_path = a.skeleton;
  auto source = pipeline::load_clip(a.input, load);
  if (!source.ok()) {
    std::cerr << core::format_error(source.error()) << "\n";
    return 1;
  }
  auto target = pipeline::make_target_skeleton(*source, a.target);
  if (!target.ok()) {
    std::cerr << core::format_error(target.error()) << "\n";
    return is_file ? 1 : 2;
  }
  auto run = pipeline::retarget_and_measure(*source, *target, options);
  if (!run.ok()) {
    std::cerr << core::format_error(run.error()) << "\n";
    return 1;
  }
  const std::string bvh = io::format_bvh(run->result.skeleton, run->result.motion);
  const core::Status written = a.output == "-" ? io::write_standard_output(bvh) : io::write_bvh_file(a.output, bvh);
  if (!written.ok()) {
    std::cerr << core::format_error(written.error()) << "\n";
    return 1;
  }

  const core::RetargetStats stats =
      core::summarise_retarget(pipeline::single_clip_subject(*source, a.input, a.target), options, source->clip.skeleton, source->legs, run->result,
                               run->source_metrics, run->metrics, run->invariants.summary);
  if (!a.stats.empty()) {
    const std::string text = io::format_stats_json(stats);
    const core::Status s = a.stats == "-" ? io::write_standard_output(text) : io::write_file_atomic(a.stats, text);
    if (!s.ok()) {
      std::cerr << core::format_error(s.error()) << "\n";
      return 1;
    }
  }
  if (!a.quiet) {
    // Standard output carries the BVH or the stats when one of them is "-".
    std::ostream& out = a.output == "-" || a.stats == "-" ? std::cerr : std::cout;
    out << fmt::format("{} -> {} ({}, ground match {}, target {})\n", a.input, a.output, a.method,
                       a.ground_match, a.target);
    out << fmt::format("  scale {:.4f}, ground delta {:+.4f} m\n", stats.scale, stats.ground_delta_m);
    out << "  source on its own:\n" << metrics_text(stats.source, "    ");
    out << "  retargeted against the scaled source:\n" << metrics_text(stats.retarget, "    ");
    out << "  invariants:\n" << invariants_text(stats.invariants, "    ");
  }
  return 0;
}

}  // namespace

static const Registrar kRetarget{
    "retarget", "Retarget one clip onto a target body and measure its distortion",
    [](CLI::App& sub) -> RunFn {
      auto args = std::make_shared<RetargetArgs>();
      sub.add_option("input", args->input, "Source motion file (.bvh, or .amc with --skeleton)")->required();
      sub.add_option("--target", args->target, target_help())->required();
      sub.add_option("--method", args->method,
                     "copy (rotations only), root-scale (+ root path x scale), limb-vector (all six steps; "
                     "default), contact-lock (limb-vector with planted feet held still; docs/method.md)");
      sub.add_option("--ground-match", args->ground_match,
                     "Step f (Eq. 6): robust (match the 5th percentile of the lowest toe height; default) or "
                     "paper (match the minimum over the clip)");
      sub.add_option("-o,--output", args->output,
                     "Output BVH (metres, Y up); - for standard output (the summary then goes to stderr). A "
                     "symbolic link is written through; a directory, device or FIFO is refused")
          ->required();
      sub.add_option("--stats", args->stats,
                     "Write source and retarget metrics, invariants, scale as JSON; - for standard output");
      sub.add_option("--skeleton", args->skeleton, "ASF skeleton for an AMC input (default: CMU layout)");
      sub.add_option("--ground-height", args->ground_height_m,
                     "Ground plane height in metres after normalisation (default 0)");
      sub.add_flag("--anchor-first-frame", args->anchor_first_frame,
                   "Scale the root path horizontally about frame 0's root, not the origin");
      sub.add_flag("-q,--quiet", args->quiet, "Print nothing on success");
      return [args]() -> int { return run_retarget(*args); };
    }};

}  // namespace footfall::cli
