// The corpus files' content (OUT/manifest.json, OUT/summary.csv, OUT/report.md) from the
// clips' outcomes, built in one place for the two commands that write them: `footfall run`
// after its graph (pipeline/run.h) and `footfall merge` from shards (pipeline/merge.h). A
// merge of shards therefore writes what a single run writes, byte for byte.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/report/corpus_files.h"
#include "pipeline/stages.h"

namespace footfall::pipeline {

// What the corpus files say about the run as a whole.
struct CorpusHeader {
  std::string footfall_version;
  std::string config;  // the config file's path, as the run was given it
  std::string config_fingerprint;
  std::vector<io::TargetRef> targets;
  std::vector<std::string> methods;  // method folders
  // Each failure's re-run command in report.md: footfall run CONFIG [--input IN]... --only
  // PATH --out OUT.
  std::string rerun_config;
  std::vector<std::string> rerun_inputs;
  std::string rerun_out;
};

struct CorpusFiles {
  io::CorpusManifest manifest;  // no stale files, no shard: the caller adds them
  std::string summary_csv;
  std::string report_md;
};

// The corpus files of outcomes (one per clip of the corpus, in id order) and their
// manifest entries (clips, in the same order). The counts are the outcomes'.
CorpusFiles corpus_files(const CorpusHeader& header, const std::vector<OutcomePtr>& outcomes,
                         std::vector<io::ClipEntry> clips);

// The clips of a manifest (and their rows of its summary.csv) as finished outcomes, in the
// manifest's order, leaving out the ids in skip: an --only run carries over the clips it
// did not re-run, and a merge reads its shards this way. nullopt when they cannot all be
// restored (a summary.csv that does not read, a status or error that does not fit).
std::optional<std::vector<OutcomePtr>> outcomes_of_manifest(const io::CorpusManifest& manifest,
                                                            std::string_view summary_csv_text,
                                                            const std::vector<std::string>& skip = {});

}  // namespace footfall::pipeline
