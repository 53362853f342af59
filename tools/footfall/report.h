// Terminal text of the statistics record (core/clip_stats.h), shared by `retarget` and
// `stats`. Their JSON form is io/report/stats_json.h's.
#pragma once

#include <string>

#include "core/clip_stats.h"
#include "core/retarget_invariants.h"

namespace footfall::cli {

// A few indented lines: frames, each flag's count and share, distorted, published measures.
std::string metrics_text(const core::MetricsSummary& m, const std::string& indent);
std::string invariants_text(const core::InvariantSummary& s, const std::string& indent);

}  // namespace footfall::cli
