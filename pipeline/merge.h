// `footfall merge OUT SHARD_OUT...`: the output folders of the N shards of a sharded run
// (`footfall run --shard I/N`, pipeline/shard.h) joined into OUT, one tree equal to a
// single run's (docs/cluster.md).
//
// First every shard is read and checked against the others; nothing is written unless
// they fit together. Each problem is an error naming the shard folders concerned:
//  - a folder without a shard's manifest.json (missing, unreadable, written without
//    --shard) or whose summary.csv does not belong to it;
//  - shards written by different Footfall versions, or by another version than this
//    footfall (the merged files would be this version's);
//  - different config fingerprints, config paths or --input folders;
//  - different shard counts or balances, or scans of different corpora;
//  - a shard missing or given twice, or a folder more than the count;
//  - a clip in two shards, a clip in a shard the id hash does not assign it to (balance
//    "id"), or shards that together do not list every clip of the corpus;
//  - a path a manifest lists that would leave its folder;
//  - OUT being a shard folder, inside one, or holding one.
// Then every clip's files (its outputs and, converted or up to date, its clip.json) are
// copied from its shard into OUT under the same relative path: the bytes read are checked
// against the SHA-256 the shard's manifest records (clip.json: that it names its clip)
// before they are written, through io::write_file_atomic. A source reached through a
// symbolic link, or a destination that is a symbolic link, device or folder (or lies under
// a symbolic link inside OUT), is an error: nothing is read or written outside the shard
// folders and OUT. A destination already holding the bytes is left alone. Temporary files
// of interrupted merges are removed first, and outputs an earlier manifest in OUT listed
// that the new one does not are removed as a full run removes them (pipeline/output_tree.h).
// Last, OUT/manifest.json, summary.csv and report.md are written from the same function as
// a run's (pipeline/corpus.h): byte-identical to those of a single run of the corpus into
// OUT with the same config. OUT/run-log.json holds the merge's timings and each shard's
// run-log.json: the only file of OUT that differs from a single run's.
// If a file cannot be copied, the corpus files are not written.
#pragma once

#include <string>
#include <vector>

#include "core/error.h"

namespace footfall::pipeline {

struct MergeRequest {
  std::string out;                  // as given on the command line
  std::vector<std::string> shards;  // the shard output folders, as given
  std::string footfall_version;     // this footfall's
};

struct MergeOutcome {
  std::vector<std::string> errors;       // the shards do not fit together: nothing was written
  std::vector<core::Error> file_errors;  // copying or writing failed: corpus files not written
  int clips = 0, converted = 0, skipped = 0, failed = 0, not_run = 0;
  int files_copied = 0;
  int files_unchanged = 0;  // already in OUT with the same bytes
  int temp_files_removed = 0;
  int stale_files_removed = 0;
  std::vector<std::string> stale_files_kept;  // stale, but changed since Footfall wrote them
  double wall_s = 0.0;
  std::string out_dir;  // absolute
};

// Never throws (an internal failure is an error).
MergeOutcome run_merge(const MergeRequest& request);

// 2: errors (nothing written); 1: a file error, or clips failed or not run; 0: otherwise.
int merge_exit_code(const MergeOutcome& outcome);

}  // namespace footfall::pipeline
