// The morning-after files of a run (docs/nightly.md): `footfall diff OLD_OUT NEW_OUT` and
// `footfall report OUT`. Reads a run's corpus files back, compares two runs
// (io/report/run_diff.h) and writes OUT/report.html (io/report/report_html.h) with the heel
// and toe heights of the worst clips read from their motion.exr.
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "io/report/report_html.h"
#include "io/report/run_diff.h"

namespace footfall::pipeline {

// A run's OUT/manifest.json and OUT/summary.csv. Errors name the file: Io when it cannot be
// read (missing), Syntax when it is not what `footfall run` writes.
core::Result<io::RunRecords> load_run_records(const std::string& out_dir);

// Heel (ankle) and toe-tip height per frame of row's clip, target and method, read from
// OUT/<clip>/motion.exr. The feet are found in the tensor's joint names and parents by
// core::find_leg_chains, with the joint map of the run's config when that config still
// loads from the path the manifest records with the same fingerprint, else by name alone.
// A clip whose heights cannot be read gets a plot with a note saying why (never an error).
io::FootPlot foot_plot(const std::string& out_dir, const io::RunRecords& run, const core::RetargetStats& row);

// OUT/report.html of the run in out_dir, with the diff's findings at the top when diff is
// set. The worst 3 clips are plotted.
inline constexpr std::size_t kReportWorstClips = 3;
core::Status write_report_html(const std::string& out_dir, const io::RunRecords& run, const io::RunDiff* diff,
                               const std::string& old_label = "", const std::string& new_label = "");

}  // namespace footfall::pipeline
