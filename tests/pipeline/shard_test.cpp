// Which clips a shard converts (pipeline/shard.h): the I/N syntax, the id hash (stable as
// the corpus grows, even across shards), the frame-count greedy, and that the N shards of
// a corpus are a partition of it.
#include "pipeline/shard.h"

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace footfall::pipeline {
namespace {

TEST(ParseShard, AcceptsIOfNFromZero) {
  ShardSpec s;
  EXPECT_EQ(parse_shard("0/1", &s), std::nullopt);
  EXPECT_EQ(s.index, 0);
  EXPECT_EQ(s.count, 1);
  EXPECT_EQ(parse_shard("3/4", &s), std::nullopt);
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(parse_shard("99999/100000", &s), std::nullopt);
  EXPECT_EQ(s.count, kMaxShards);
}

TEST(ParseShard, RefusesAnythingElseAndLeavesTheSpecAlone) {
  for (const char* bad : {"", "4/4", "5/4", "1/0", "0/0", "-1/4", "1/-4", "+1/4", "1", "1/", "/4", "1//4", "1/4/",
                          "1.0/4", "1/4x", " 1/4", "1/4 ", "a/b", "0/100001", "99999999999999999999/4", "0x1/4"}) {
    ShardSpec s{7, 9, ShardBalance::Frames};
    const auto problem = parse_shard(bad, &s);
    ASSERT_TRUE(problem.has_value()) << "'" << bad << "'";
    EXPECT_NE(problem->find("--shard takes I/N"), std::string::npos) << *problem;
    EXPECT_EQ(s.index, 7);
    EXPECT_EQ(s.count, 9);
  }
}

TEST(ShardOfId, IsTheSha256OfTheIdModuloN) {
  // Python: int(hashlib.sha256(id.encode()).hexdigest()[:16], 16) % n
  EXPECT_EQ(shard_of_id("cmu-bvh/16_05", 4), 1);
  EXPECT_EQ(shard_of_id("cmu-bvh/16_05", 7), 5);
  EXPECT_EQ(shard_of_id("cmu-bvh/16_05", 1000), 501);
  EXPECT_EQ(shard_of_id("walk/01", 4), 3);
  EXPECT_EQ(shard_of_id("walk/01", 1), 0);
}

TEST(ShardOfId, SpreadsIdsEvenly) {
  std::vector<int> per_shard(4, 0);
  for (int i = 0; i < 4000; ++i) ++per_shard[shard_of_id("subject" + std::to_string(i / 40) + "/take_" + std::to_string(i), 4)];
  for (int n : per_shard) {
    EXPECT_GT(n, 900);
    EXPECT_LT(n, 1100);
  }
}

TEST(ShardsByWeight, IsTheGreedyOnDecreasingWeightAndDoesNotDependOnInputOrder) {
  // 10 -> 0; 9 -> 1; 8 -> 1 (9 < 10); then 1, 1, 1 (by id) -> 0 (10 < 17), 0, 0.
  std::vector<std::int64_t> w{1, 10, 8, 1, 9, 1};
  std::vector<std::string> ids{"e", "a", "c", "d", "b", "f"};
  const std::vector<int> got = shards_by_weight(w, ids, 2);
  const std::map<std::string, int> expected{{"a", 0}, {"b", 1}, {"c", 1}, {"d", 0}, {"e", 0}, {"f", 0}};
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(got[i], expected.at(ids[i])) << ids[i];

  std::mt19937 rng(11);
  std::vector<std::size_t> perm{0, 1, 2, 3, 4, 5};
  for (int round = 0; round < 10; ++round) {
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<std::int64_t> pw;
    std::vector<std::string> pid;
    for (std::size_t p : perm) {
      pw.push_back(w[p]);
      pid.push_back(ids[p]);
    }
    const std::vector<int> again = shards_by_weight(pw, pid, 2);
    for (std::size_t i = 0; i < pid.size(); ++i) EXPECT_EQ(again[i], expected.at(pid[i])) << pid[i];
  }
}

TEST(ShardsByWeight, KeepsLoadsWithinTheLargestWeight) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::int64_t> frames(30, 20000);
  std::vector<std::int64_t> w;
  std::vector<std::string> ids;
  for (int i = 0; i < 500; ++i) {
    w.push_back(frames(rng));
    ids.push_back("clip" + std::to_string(i));
  }
  const std::vector<int> shard = shards_by_weight(w, ids, 8);
  std::vector<std::int64_t> load(8, 0);
  for (std::size_t i = 0; i < w.size(); ++i) load[shard[i]] += w[i];
  const auto [lo, hi] = std::minmax_element(load.begin(), load.end());
  EXPECT_LE(*hi - *lo, *std::max_element(w.begin(), w.end()));
}

TEST(CorpusDigest, IsTheSha256OfTheSortedIdsEachOnALine) {
  EXPECT_EQ(corpus_digest({"b", "a"}), "911169ddaaf146aff539f58c26c489af3b892dff0fe283c1c264c65ae5aa59a2");
  EXPECT_EQ(corpus_digest({"a", "b"}), corpus_digest({"b", "a"}));
  EXPECT_NE(corpus_digest({"a", "b"}), corpus_digest({"a", "b", "c"}));
  EXPECT_NE(corpus_digest({"ab"}), corpus_digest({"a", "b"}));
}

std::vector<ClipTask> tasks_of(const std::vector<std::string>& ids) {
  std::vector<ClipTask> tasks;
  for (const std::string& id : ids) tasks.push_back({static_cast<int>(tasks.size()), id, "/corpus/" + id + ".bvh", id + ".bvh", 0});
  return tasks;
}

TEST(SelectShard, TheShardsOfACorpusPartitionItAndAddingClipsMovesNoOther) {
  std::vector<std::string> ids;
  for (int i = 0; i < 60; ++i) ids.push_back("s" + std::to_string(i % 7) + "/take" + std::to_string(i));
  std::sort(ids.begin(), ids.end());
  const RunConfig cfg;
  std::map<std::string, int> owner;
  std::string digest;
  for (int i = 0; i < 5; ++i) {
    const ShardSelection s = select_shard(cfg, tasks_of(ids), {i, 5, ShardBalance::Id});
    EXPECT_EQ(s.info.index, i);
    EXPECT_EQ(s.info.count, 5);
    EXPECT_EQ(s.info.balance, "id");
    EXPECT_EQ(s.info.corpus_clips, 60);
    if (i == 0) digest = s.info.corpus_sha256;
    EXPECT_EQ(s.info.corpus_sha256, digest);
    for (std::size_t k = 0; k < s.tasks.size(); ++k) {
      EXPECT_EQ(s.tasks[k].index, static_cast<int>(k));
      EXPECT_TRUE(owner.emplace(s.tasks[k].id, i).second) << s.tasks[k].id << " in two shards";
      if (k > 0) {
        EXPECT_LT(s.tasks[k - 1].id, s.tasks[k].id);
      }
    }
  }
  EXPECT_EQ(owner.size(), 60u);

  // Twice the corpus: the first 60 clips stay where they were.
  std::vector<std::string> grown = ids;
  for (int i = 0; i < 60; ++i) grown.push_back("new/take" + std::to_string(i));
  std::sort(grown.begin(), grown.end());
  for (int i = 0; i < 5; ++i) {
    const ShardSelection s = select_shard(cfg, tasks_of(grown), {i, 5, ShardBalance::Id});
    EXPECT_NE(s.info.corpus_sha256, digest);
    for (const ClipTask& t : s.tasks) {
      if (owner.count(t.id)) {
        EXPECT_EQ(owner.at(t.id), i) << t.id << " moved";
      }
    }
  }
}

}  // namespace
}  // namespace footfall::pipeline
