// Sharded runs: `footfall run CONFIG --shard I/N` converts a deterministic part of the
// corpus, so N machines (a Slurm array, a Kubernetes Indexed Job: docs/cluster.md) can
// share it, and `footfall merge` (pipeline/merge.h) joins their output folders into one
// tree equal to a single run's.
//
// Every shard scans the whole corpus (the same ids as a single run: pipeline/scan.h) and
// keeps the clips assigned to it:
//  - balance "id" (the default): clip id -> shard by the SHA-256 of the id (io/hash.h),
//    its first 16 hex digits as an unsigned number, modulo N. A clip's shard depends on
//    its id and N alone: adding or removing clips never moves another clip (unless the
//    scan gives it another id: a clash, pipeline/scan.h step 3).
//  - balance "frames": for a fixed corpus, shards of about equal frame counts. Each clip
//    weighs about the frames the run converts: its frames after trimming, times its frame
//    time x normalise.resample_fps when that is set, rounded (at least 1); a clip that
//    does not load weighs 1. Greedy, deterministic: clips in
//    decreasing weight (then id), each to the shard with the least weight so far (then
//    the lowest index). Adding a clip can move any other. Every shard loads every clip of
//    the corpus once to weigh it (the reading and parsing of a run, none of its
//    retargeting or writing).
// The shard's manifest records its place (io::ShardInfo): I, N, the balance, and the
// corpus it is a part of (clip count and a digest of every clip id), which is how the
// merge knows that the shards cover the corpus.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/schema.h"
#include "io/report/corpus_files.h"
#include "pipeline/config.h"
#include "pipeline/scan.h"

namespace footfall::pipeline {

enum class ShardBalance { Id, Frames };
inline constexpr core::EnumName<ShardBalance> kShardBalanceNames[] = {{ShardBalance::Id, "id"},
                                                                      {ShardBalance::Frames, "frames"}};

struct ShardSpec {
  int index = 0;  // I, 0-based: a Slurm array task id, a Kubernetes completion index
  int count = 1;  // N
  ShardBalance balance = ShardBalance::Id;
};

// Reads "I/N" (decimal, 0 <= I < N, 1 <= N <= kMaxShards) into spec's index and count.
// Returns the problem as one sentence, or nullopt when text is valid.
inline constexpr int kMaxShards = 100000;
std::optional<std::string> parse_shard(std::string_view text, ShardSpec* spec);

// The shard of clip id among count (balance "id").
int shard_of_id(std::string_view id, int count);

// The shard of each weight's clip (balance "frames"): the greedy above. weights[i] and
// ids[i] belong to one clip; ids break ties, so the result does not depend on the order
// of the input.
std::vector<int> shards_by_weight(const std::vector<std::int64_t>& weights, const std::vector<std::string>& ids,
                                  int count);

// SHA-256 of the ids, sorted, each followed by '\n': the corpus a shard belongs to.
std::string corpus_digest(std::vector<std::string> ids);

struct ShardSelection {
  std::vector<ClipTask> tasks;  // the shard's clips, in id order, re-indexed from 0
  io::ShardInfo info;           // without the re-run fields (the caller knows them)
};

// The clips of corpus (every clip the scan found, in id order) that spec's shard converts.
ShardSelection select_shard(const RunConfig& cfg, const std::vector<ClipTask>& corpus, const ShardSpec& spec);

}  // namespace footfall::pipeline
