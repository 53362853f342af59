// OUT/report.html: a run's report as one static page (docs/nightly.md). No scripts, no
// network, no fonts fetched: the system font stack, inline CSS and inline SVG plots (the
// distorted share per clip and method; heel and toe height over time for the worst clips).
// Links to each clip's files are relative to OUT. Every string from data is HTML-escaped.
// Formatting only, deterministic: the same records give the same bytes.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/clip_stats.h"
#include "io/report/corpus_files.h"
#include "io/report/run_diff.h"

namespace footfall::io {

// One curve of a foot plot: a joint's height (Y, metres) per frame.
struct HeightTrack {
  std::string label;   // e.g. "left heel (LeftFoot)"
  bool left = true;    // colour: left blue, right red
  bool toe = false;    // toe curves are dashed
  std::vector<float> height_m;
};

// Heel and toe height over time of one clip x target x method (its worst).
struct FootPlot {
  std::string clip, target, method;
  std::string motion_file;  // relative to OUT: the tensor the heights were read from
  double share = 0.0;       // distorted share
  double fps = 0.0;
  double ground_m = 0.0;    // the ground plane's height
  std::vector<HeightTrack> tracks;
  std::vector<bool> distorted;  // per frame, shaded; may be empty
  std::string note;             // why tracks is empty, else how the feet were found
};

struct ReportPage {
  const CorpusManifest* manifest = nullptr;          // required
  const std::vector<core::RetargetStats>* rows = nullptr;  // required: summary.csv
  std::vector<FootPlot> worst;                        // in the order to show
  const RunDiff* diff = nullptr;                      // shown at the top when set
  std::string diff_old_label, diff_new_label;
};

// The text with & < > " ' as character references.
std::string html_escape(std::string_view text);

// Per clip, its row with the largest distorted share (the first in clip, target, method
// order on a tie); of those, the `count` largest shares (ties by clip id), largest first.
std::vector<const core::RetargetStats*> worst_rows(const std::vector<core::RetargetStats>& rows, std::size_t count);

// The bar chart shows at most this many clips (those with the largest shares).
inline constexpr std::size_t kReportChartMaxClips = 40;

std::string format_report_html(const ReportPage& page);

}  // namespace footfall::io
