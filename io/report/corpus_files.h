// The corpus files `footfall run` writes (docs/pipeline.md, "Outputs"): each clip's
// manifest entry OUT/<id>/clip.json (read back by incremental runs), OUT/manifest.json,
// OUT/summary.csv and OUT/report.md. Formatting only: the caller writes the bytes.
// Every function is deterministic: the same records give the same bytes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/clip_stats.h"
#include "core/error.h"

namespace footfall::io {

struct OutputFile {
  std::string path;    // relative to OUT, '/' separated
  std::string sha256;  // of the file's bytes
  std::uint64_t bytes = 0;
};

struct FileHash {
  std::string path;
  std::string sha256;
};

// What loading a clip found; absent from the entry of a clip that failed before it loaded.
struct ClipFacts {
  std::string sha256;  // of the input file's bytes
  std::uint64_t bytes = 0;
  std::optional<FileHash> skeleton;  // the ASF of an AMC clip
  std::string config_fingerprint;
  int frames = 0;  // after trimming and resampling
  double fps = 0.0;
  std::int64_t declared_frames = 0;
  int converter_frames_trimmed = 0;
  std::string frame_rate_source;  // core::frame_rate_source_name
  double unit_m = 1.0;
  std::string unit;
  std::string up_axis;  // core::up_axis_name
  double floor_height_m = 0.0;
  double ground_height_m = 0.0;
};

// One clip's manifest entry.
struct ClipEntry {
  std::string id;     // OUT/<id>
  std::string input;  // relative to its root
  std::string root;
  // clip.json: "converted". manifest.json: converted, failed, skipped (up to date),
  // not run (fail-fast).
  std::string status;
  std::optional<ClipFacts> facts;
  std::vector<OutputFile> outputs;
  std::vector<core::RetargetStats> rows;  // clip.json only: manifest.json leaves them to summary.csv
  std::string stage;                      // manifest.json, failed clips: the stage that failed
  std::optional<core::Error> error;       // manifest.json, failed clips
};

// OUT/<id>/clip.json: schema_version, the entry's fields (facts flat beside id and input),
// outputs, and rows, each a stats.json record without its schema_version. Not stage or
// error: only a converted clip has a clip.json.
std::string format_clip_entry_json(const ClipEntry& entry);

// Reads a clip.json back. Errors (Syntax, file = path): not JSON (line and column), another
// schema_version, a key missing, unknown or of the wrong type (the message names it).
core::Result<ClipEntry> parse_clip_entry_json(std::string_view text, const std::string& path);

struct RunCounts {
  int clips = 0, converted = 0, skipped = 0, failed = 0, not_run = 0;
  int outputs = 0;  // statistics rows (clip x target x method)
};

struct TargetRef {
  std::string name;
  std::string spec;
};

// A file an earlier run wrote that this one no longer lists and has not removed.
struct StaleFile {
  std::string path;  // relative to OUT
  std::string sha256;
  std::string clip;  // the clip id it belonged to
};

// A shard's place in a sharded run (`footfall run --shard I/N`, pipeline/shard.h): what
// `footfall merge` checks before it joins shards.
struct ShardInfo {
  int index = 0;  // I, 0-based
  int count = 1;  // N
  std::string balance;  // pipeline::kShardBalanceNames: "id" or "frames"
  int corpus_clips = 0;  // clips of the whole corpus, every shard's
  std::string corpus_sha256;  // of every clip id of the corpus, sorted, each followed by '\n'
  // How the shard was started, for the merged report's re-run commands (CorpusReport).
  std::string rerun_config;
  std::vector<std::string> rerun_inputs;
};

struct CorpusManifest {
  std::string footfall_version;
  std::string config;  // the config file's path
  std::string config_fingerprint;
  std::vector<TargetRef> targets;
  std::vector<std::string> methods;  // method folders
  RunCounts counts;
  std::vector<ClipEntry> clips;  // in clip order; their rows are not written
  std::vector<StaleFile> stale;  // written only when there are any
  std::optional<ShardInfo> shard;  // a shard's manifest only
  std::string timings = "run-log.json";
};

// OUT/manifest.json. A failed clip's entry adds stage and error {code, file, line, column,
// message, formatted}.
std::string format_manifest_json(const CorpusManifest& manifest);

// Reads a manifest.json back (an --only run merges into it). Errors as for
// parse_clip_entry_json; an error code that core does not name is refused.
core::Result<CorpusManifest> parse_manifest_json(std::string_view text, const std::string& path);

// A CSV field (RFC 4180): as it is, or double-quoted with '"' doubled when it holds a
// comma, a quote or a newline.
std::string csv_field(const std::string& s);

// OUT/summary.csv: a header, then one line per record sorted by clip, target name and
// method label (core::method_label); numbers to 6 significant digits.
std::string format_summary_csv(const std::vector<core::RetargetStats>& rows);

// The records of a summary.csv that format_summary_csv wrote, in its order, holding only
// what it prints: subject.clip and target_name, method and ground match, scale,
// ground_delta_m, unreachable_frames, and of retarget: frames, the five flags, the four
// quantities' max, foot_skating_ratio and phys_err_mm. Its 6 digits read back print as the
// same text. nullopt when the text is not such a file (another header, a malformed line,
// no final newline).
std::optional<std::vector<core::RetargetStats>> parse_summary_csv(std::string_view text);

// A clip report.md lists as failed (error set) or not run (fail-fast; error unset).
struct ReportFailure {
  std::string id;
  std::string input;  // relative to its root
  std::string path;   // the input file as the re-run command names it
  std::string stage;
  std::optional<core::Error> error;
};

struct CorpusReport {
  std::string config_path;
  std::string config_fingerprint;
  std::size_t targets = 0, methods = 0;
  RunCounts counts;
  std::vector<core::RetargetStats> rows;  // every clip's
  std::vector<ReportFailure> failures;    // in clip order
  // Each failure's re-run command: footfall run CONFIG [--input IN]... --only PATH --out OUT.
  std::string rerun_config;
  std::vector<std::string> rerun_inputs;
  std::string rerun_out;
};

// OUT/report.md: counts, a Table-2-style table (per clip and method label, frames flagged
// over all targets), the failures with their errors and re-run commands.
std::string format_report_md(const CorpusReport& report);

}  // namespace footfall::io
