// The JSON form of the per-clip statistics record (core/clip_stats.h): stats.json, written
// by `footfall run` (OUT/<id>/<target>/<method>/stats.json) and by `footfall retarget
// --stats`, and the rows of clip.json that incremental runs read back; plus the document
// `footfall stats --json` prints. docs/formats.md ("stats.json") lists every field.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/clip_stats.h"
#include "core/error.h"

namespace footfall::io {

// The `schema_version` of every JSON document io/report writes (stats.json, clip.json,
// manifest.json, `footfall stats --json`). Raised when a key is added, removed, renamed
// or changes meaning; readers accept only this version.
inline constexpr int kSchemaVersion = 2;

// The stats.json document: one JSON object, keys sorted, one-space indent, "\n" at the end.
// Numbers print so that they read back to the same double; unset path ratios and an empty
// ground match print as null.
std::string format_stats_json(const core::RetargetStats& stats);

// Reads a stats.json document back. Errors (Syntax, file = path): text that is not JSON
// (with its line and column), another schema_version, a key missing or of the wrong type,
// an unknown key; the message names the key ("retarget.flags.sliding.share").
core::Result<core::RetargetStats> parse_stats_json(std::string_view text, const std::string& path);

// The per-clip stats.json of `footfall run`'s per-clip layout (OUT/<id>/stats.json): every
// target x method of one clip, {"records": [<stats record without schema_version>, ...],
// "schema_version": 2}, records in the run's target x method order.
std::string format_stats_records_json(const std::vector<core::RetargetStats>& records);
// Reads it back; errors as parse_stats_json's, the key path naming the record
// ("records[3].retarget.flags.sliding.share").
core::Result<std::vector<core::RetargetStats>> parse_stats_records_json(std::string_view text, const std::string& path);

// What `footfall stats --json` prints: the metrics of one clip on its own, or of a
// retargeted clip against the source it was retargeted from (reference).
struct MetricsReport {
  std::string file;
  std::string reference;         // empty: the clip on its own
  double floor_height_m = 0.0;   // on its own: the floor estimate it was measured against
  double ground_height_m = 0.0;  // against a reference: the height the retargeting scaled about
  core::MetricsSummary metrics;
};

// {schema_version, file, floor_height_m, source} or {schema_version, file, reference,
// ground_height_m, retarget}; the metrics objects are those of stats.json.
std::string format_metrics_report_json(const MetricsReport& report);

}  // namespace footfall::io
