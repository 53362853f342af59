// footfall stats FILE [--reference SRC]: distortion metrics of a clip on its own, or of a
// retargeted clip against its source.
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "core/clip_stats.h"
#include "io/report/stats_json.h"
#include "pipeline/retarget_clip.h"
#include "tools/footfall/command.h"
#include "tools/footfall/report.h"

namespace footfall::cli {
namespace {

struct StatsArgs {
  std::string file;
  std::string reference;
  std::string skeleton;
  double ground_height_m = 0.0;
  bool json = false;
};

int run_stats(const StatsArgs& a) {
  pipeline::LoadOptions load;
  load.skeleton_path = a.skeleton;
  if (a.reference.empty()) {
    auto clip = pipeline::load_clip(a.file, load);
    if (!clip.ok()) {
      std::cerr << core::format_error(clip.error()) << "\n";
      return 1;
    }
    const core::MetricsSummary m = core::summarise_metrics(
        core::measure_source(clip->poses, clip->clip.motion.frame_time_s, clip->legs, clip->floor.height_m));
    if (a.json) {
      io::MetricsReport report;
      report.file = a.file;
      report.floor_height_m = clip->floor.height_m;
      report.metrics = m;
      std::cout << io::format_metrics_report_json(report);
    } else {
      std::cout << fmt::format("{}: the source's own distortion against its floor ({:.4f} m)\n", a.file,
                               clip->floor.height_m);
      std::cout << metrics_text(m, "  ");
    }
    return 0;
  }
  auto source = pipeline::load_clip(a.reference, load);
  if (!source.ok()) {
    std::cerr << core::format_error(source.error()) << "\n";
    return 1;
  }
  // The result is what `footfall retarget` writes: metres, Y up, already trimmed.
  pipeline::LoadOptions result_load;
  result_load.normalise.unit_m = 1.0;
  result_load.normalise.up_axis = core::UpAxis::Y;
  result_load.trim_frames = 0;
  auto result = pipeline::load_clip(a.file, result_load);
  if (!result.ok()) {
    std::cerr << core::format_error(result.error()) << "\n";
    return 1;
  }
  auto m = pipeline::measure_against_source(*source, *result, a.ground_height_m);
  if (!m.ok()) {
    std::cerr << core::format_error(m.error()) << "\n";
    return 1;
  }
  const core::MetricsSummary summary = core::summarise_metrics(*m);
  if (a.json) {
    io::MetricsReport report;
    report.file = a.file;
    report.reference = a.reference;
    report.ground_height_m = a.ground_height_m;
    report.metrics = summary;
    std::cout << io::format_metrics_report_json(report);
  } else {
    std::cout << fmt::format("{}: distortion against the scaled source {}\n", a.file, a.reference);
    std::cout << metrics_text(summary, "  ");
  }
  return 0;
}

}  // namespace

static const Registrar kStats{
    "stats", "Distortion metrics of a clip, or of a retargeted clip against its source",
    [](CLI::App& sub) -> RunFn {
      auto args = std::make_shared<StatsArgs>();
      sub.add_option("file", args->file, "Motion file (.bvh, or .amc with --skeleton)")->required();
      sub.add_option("--reference", args->reference,
                     "The source FILE was retargeted from (FILE: a BVH in metres with its topology and "
                     "frame count, as `footfall retarget` writes); scale = the leg-length ratio");
      sub.add_option("--skeleton", args->skeleton, "ASF skeleton for an AMC file or reference");
      sub.add_option("--ground-height", args->ground_height_m,
                     "With --reference: the ground height the retargeting scaled about (default 0)");
      sub.add_flag("--json", args->json, "Print JSON");
      return [args]() -> int { return run_stats(*args); };
    }};

}  // namespace footfall::cli
