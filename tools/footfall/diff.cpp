// footfall diff OLD_OUT NEW_OUT [--threshold T] [--out DIR]: what changed since the last
// run (docs/nightly.md). Writes DIR/diff.md (DIR defaults to NEW_OUT) and NEW_OUT/report.html
// with the findings at the top. Exit 0: no regressions; 1: regressions (a distorted share
// rose by more than T, or a clip newly fails); 2: a run's manifest.json or summary.csv is
// missing or unreadable, or a write failed.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "io/file_bytes.h"
#include "pipeline/nightly.h"
#include "tools/footfall/command.h"

namespace footfall::cli {
namespace {

struct DiffArgs {
  std::string old_out, new_out, out;
  double threshold = 0.01;
};

int run_diff(const DiffArgs& a) {
  auto old_run = pipeline::load_run_records(a.old_out);
  if (!old_run.ok()) {
    std::cerr << "footfall diff: " << core::format_error(old_run.error()) << "\n";
    return 2;
  }
  auto new_run = pipeline::load_run_records(a.new_out);
  if (!new_run.ok()) {
    std::cerr << "footfall diff: " << core::format_error(new_run.error()) << "\n";
    return 2;
  }
  const io::RunDiff diff = io::diff_runs(*old_run, *new_run, a.threshold);
  const std::string dir = a.out.empty() ? a.new_out : a.out;
  const std::string md_path = (std::filesystem::path(dir) / "diff.md").string();
  core::Status s = io::write_file_atomic(md_path, io::format_diff_md(diff, a.old_out, a.new_out));
  if (s.ok()) s = pipeline::write_report_html(a.new_out, *new_run, &diff, a.old_out, a.new_out);
  if (!s.ok()) {
    std::cerr << "footfall diff: " << core::format_error(s.error()) << "\n";
    return 2;
  }
  std::cout << io::format_diff_summary(diff);
  std::cout << "wrote " << md_path << " and " << (std::filesystem::path(a.new_out) / "report.html").string() << "\n";
  return diff.regressed() ? 1 : 0;
}

}  // namespace

static const Registrar kDiff{
    "diff", "Compare two runs' outputs: distortion rises, new, removed and failing clips, changed inputs",
    [](CLI::App& sub) -> RunFn {
      auto args = std::make_shared<DiffArgs>();
      sub.add_option("old_out", args->old_out, "The earlier run's output folder")->required();
      sub.add_option("new_out", args->new_out, "The later run's output folder")->required();
      sub.add_option("--threshold", args->threshold,
                     "A rise of a clip x target x method's distorted share above this (a fraction: 0.01 = one "
                     "percentage point) is a regression")
          ->check(CLI::Range(0.0, 1.0))
          ->capture_default_str();
      sub.add_option("--out", args->out, "Folder for diff.md (default: NEW_OUT)");
      sub.footer("Exit status: 0 no regressions, 1 regressions (a share rose above the threshold or a clip newly "
                 "fails), 2 a run's manifest.json or summary.csv missing or unreadable.");
      return [args]() -> int { return run_diff(*args); };
    }};

}  // namespace footfall::cli
