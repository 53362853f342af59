// `footfall diff OLD_OUT NEW_OUT`: what changed between two runs, from their manifest.json
// and summary.csv (docs/nightly.md). Comparison and formatting only: the caller reads the
// files. Deterministic: the same records give the same bytes.
#pragma once

#include <string>
#include <vector>

#include "core/clip_stats.h"
#include "io/report/corpus_files.h"

namespace footfall::io {

// One run as its corpus files describe it.
struct RunRecords {
  CorpusManifest manifest;
  std::vector<core::RetargetStats> rows;  // summary.csv
};

// A clip x target x method whose distorted share rose.
struct ShareRise {
  std::string clip, target, method;  // method: core::method_label
  double old_share = 0.0, new_share = 0.0;
};

// A clip that fails (or was not run) in the new run and did not fail in the old one.
struct NewFailure {
  std::string id;
  std::string input;
  std::string status;   // failed | not run
  std::string stage;    // failed clips: the stage that failed
  std::string error;    // core::format_error, or empty
  bool existed = false; // the old run had the clip
};

// An input whose content hash differs (both runs loaded it and recorded its sha256).
struct InputChange {
  std::string id, input;
  std::string old_sha256, new_sha256;
};

// A target of both runs (same name) given by another spec.
struct TargetChange {
  std::string name, old_spec, new_spec;
};

struct RunDiff {
  double threshold = 0.01;
  std::string old_fingerprint, new_fingerprint;  // config fingerprints
  std::vector<ShareRise> rises;              // rose by more than threshold; by clip, target, method
  std::vector<NewFailure> new_failures;      // by id
  std::vector<std::string> new_clips;        // in the new run only; sorted
  std::vector<std::string> removed_clips;    // in the old run only; sorted
  std::vector<InputChange> changed_inputs;   // by id
  // Clips in both whose input hash the new run did not record (they failed before loading).
  std::vector<std::string> unhashed_inputs;  // sorted
  std::vector<TargetChange> changed_targets; // by name
  std::vector<std::string> new_targets, removed_targets;  // sorted
  // A regression: a share rose above the threshold or a clip newly fails.
  bool regressed() const { return !rises.empty() || !new_failures.empty(); }
};

// Compares two runs. A share rose when new - old > threshold (shares are fractions: 0.01 is
// one percentage point); rows present in one run only are not compared (their clip or
// target is listed as new or removed).
RunDiff diff_runs(const RunRecords& old_run, const RunRecords& new_run, double threshold);

// diff.md: the runs compared (as labelled), then every list of the diff, each sorted.
std::string format_diff_md(const RunDiff& diff, const std::string& old_label, const std::string& new_label);

// A few lines for the terminal: the counts of each list and the verdict.
std::string format_diff_summary(const RunDiff& diff);

}  // namespace footfall::io
