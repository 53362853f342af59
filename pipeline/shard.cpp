#include "pipeline/shard.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>

#include <oneapi/tbb/parallel_for.h>

#include "io/hash.h"
#include "pipeline/config_to_core.h"
#include "pipeline/load_clip.h"

namespace footfall::pipeline {
namespace {

// A whole decimal number (digits only), or nullopt.
std::optional<long long> whole_number(std::string_view s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string_view::npos) return std::nullopt;
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// The frames the run converts of the clip, or 1 when it does not load.
std::int64_t clip_weight(const RunConfig& cfg, const ClipTask& task) {
  const ClipSettings settings = resolve_clip_settings(cfg.inputs, task.root_index, task.rel_path);
  const auto loaded = load_clip_report(task.path, to_load_options(settings), /*with_sha256=*/false);
  if (!loaded.ok()) return 1;
  const core::Motion& m = loaded->clip.motion;
  double frames = static_cast<double>(m.num_frames);
  if (cfg.normalise.resample_fps) frames *= m.frame_time_s * *cfg.normalise.resample_fps;
  return std::max<std::int64_t>(1, std::llround(frames));
}

}  // namespace

std::optional<std::string> parse_shard(std::string_view text, ShardSpec* spec) {
  const std::string usage = "--shard takes I/N, shard I (0 to N-1) of N, e.g. 0/4; got '" + std::string(text) + "'";
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return usage;
  const auto i = whole_number(text.substr(0, slash));
  const auto n = whole_number(text.substr(slash + 1));
  if (!i || !n) return usage;
  if (*n < 1 || *n > kMaxShards) return usage + ": N must be 1 to " + std::to_string(kMaxShards);
  if (*i >= *n) return usage + ": I must be less than N (shards are numbered from 0)";
  spec->index = static_cast<int>(*i);
  spec->count = static_cast<int>(*n);
  return std::nullopt;
}

int shard_of_id(std::string_view id, int count) {
  const std::string hex = io::sha256_hex(id);
  std::uint64_t h = 0;
  std::from_chars(hex.data(), hex.data() + 16, h, 16);
  return static_cast<int>(h % static_cast<std::uint64_t>(count));
}

std::vector<int> shards_by_weight(const std::vector<std::int64_t>& weights, const std::vector<std::string>& ids,
                                  int count) {
  std::vector<std::size_t> order(weights.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return weights[a] != weights[b] ? weights[a] > weights[b] : ids[a] < ids[b];
  });
  std::vector<std::int64_t> load(static_cast<std::size_t>(count), 0);
  std::vector<int> shard(weights.size(), 0);
  for (const std::size_t c : order) {
    // min_element returns the first of equal loads: the lowest index.
    const auto lightest = std::min_element(load.begin(), load.end());
    *lightest += weights[c];
    shard[c] = static_cast<int>(lightest - load.begin());
  }
  return shard;
}

std::string corpus_digest(std::vector<std::string> ids) {
  std::sort(ids.begin(), ids.end());
  std::string text;
  for (const std::string& id : ids) text += id + '\n';
  return io::sha256_hex(text);
}

ShardSelection select_shard(const RunConfig& cfg, const std::vector<ClipTask>& corpus, const ShardSpec& spec) {
  std::vector<std::string> ids;
  ids.reserve(corpus.size());
  for (const ClipTask& t : corpus) ids.push_back(t.id);
  std::vector<int> shard(corpus.size(), 0);
  if (spec.balance == ShardBalance::Frames) {
    std::vector<std::int64_t> weights(corpus.size(), 1);
    tbb::parallel_for(std::size_t{0}, corpus.size(), [&](std::size_t i) { weights[i] = clip_weight(cfg, corpus[i]); });
    shard = shards_by_weight(weights, ids, spec.count);
  } else {
    for (std::size_t i = 0; i < corpus.size(); ++i) shard[i] = shard_of_id(ids[i], spec.count);
  }
  ShardSelection s;
  for (std::size_t i = 0; i < corpus.size(); ++i) {
    if (shard[i] != spec.index) continue;
    s.tasks.push_back(corpus[i]);
    s.tasks.back().index = static_cast<int>(s.tasks.size()) - 1;
  }
  s.info.index = spec.index;
  s.info.count = spec.count;
  s.info.balance = std::string(core::enum_name<ShardBalance>(kShardBalanceNames, spec.balance));
  s.info.corpus_clips = static_cast<int>(corpus.size());
  s.info.corpus_sha256 = corpus_digest(std::move(ids));
  return s;
}

}  // namespace footfall::pipeline
