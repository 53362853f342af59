// `footfall run --shard I/N` and `footfall merge`: N shards merged give the tree a single
// run gives, every file byte for byte but run-log.json (the timings), whatever the
// balance, the thread counts or the order the shards are given in; a merge refuses shards
// that do not fit together, naming them and writing nothing; a copied file must hold what
// its shard recorded and never goes through a link.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/test_support.h"

namespace footfall {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

Outcome footfall(const std::string& args) {
  Outcome o;
  o.output = test::run_command(test::footfall_exe() + " " + args + " 2>&1", &o.code);
  return o;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

void write_bytes(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

// A corpus in a temp folder: the bundled data/ samples (5 clips, BVH and ASF/AMC) and the
// damaged files of tests/data/corpus_bad (3 clips that fail), and a demo-like config.
struct Corpus {
  fs::path dir;
  fs::path inputs;
  fs::path config;
};

const char* const kFullOutputs = "{artefacts: [tensor, trajectory, bvh, stats]}";
const char* const kQuickOutputs = "{artefacts: [stats, bvh]}";

fs::path write_config(const fs::path& at, const std::string& outputs, const std::string& extra_target = "") {
  write_bytes(at,
              "version: 1\n"
              "inputs:\n"
              "  roots: [corpus]\n"
              "  files: [{match: \"**/75_*.bvh\", fps: 60}]\n"
              "normalise: {resample_fps: 30}\n"
              "retarget:\n"
              "  targets:\n"
              "    - preset: paper-table1\n"
              "    - name: augment\n"
              "      sample: {count: 1, seed: 2012}\n" +
                  extra_target +
                  "  methods: [copy, limb-vector]\n"
                  "outputs: " + outputs + "\n");
  return at;
}

Corpus make_corpus(const std::string& name, const std::string& outputs) {
  Corpus c;
  c.dir = test::temp_dir(name);
  c.inputs = c.dir / "corpus";
  fs::copy(test::source_dir() / "data", c.inputs, fs::copy_options::recursive);
  fs::copy(test::source_dir() / "tests" / "data" / "corpus_bad", c.inputs / "bad", fs::copy_options::recursive);
  c.config = write_config(c.dir / "run.yaml", outputs);
  return c;
}

// Every regular file under root, relative to it, with its bytes.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (fs::is_regular_file(e.symlink_status())) files[e.path().lexically_relative(root).generic_string()] = test::read_text(e.path());
  }
  return files;
}

// The same files, with the same bytes, but for run-log.json.
void expect_same_tree_but_timings(const fs::path& single, const fs::path& merged) {
  const auto a = tree(single), b = tree(merged);
  std::set<std::string> names_a, names_b;
  for (const auto& [name, bytes] : a) names_a.insert(name);
  for (const auto& [name, bytes] : b) names_b.insert(name);
  ASSERT_EQ(names_a, names_b);
  ASSERT_TRUE(names_a.count("run-log.json"));
  for (const auto& [name, bytes] : a) {
    if (name == "run-log.json") continue;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs";
  }
}

// The shard folders dir/0 .. dir/(n-1), run with extra options; each run must finish (exit
// 0, or 1 for a shard with failed clips).
std::vector<fs::path> run_shards(const Corpus& c, const fs::path& dir, int n, const std::string& extra) {
  std::vector<fs::path> folders;
  for (int i = 0; i < n; ++i) {
    folders.push_back(dir / std::to_string(i));
    const Outcome o = footfall("run " + q(c.config) + " --shard " + std::to_string(i) + "/" + std::to_string(n) +
                               " --out " + q(folders.back()) + " " + extra);
    EXPECT_TRUE(o.code == 0 || o.code == 1) << o.output;
  }
  return folders;
}

Outcome merge(const fs::path& out, const std::vector<fs::path>& shards) {
  std::string args = "merge " + q(out);
  for (const fs::path& s : shards) args += " " + q(s);
  return footfall(args);
}

json manifest_of(const fs::path& folder) { return json::parse(test::read_text(folder / "manifest.json")); }

// A single run into c.dir/out, moved to c.dir/single: the merges then write c.dir/out, the
// same folder, so the re-run commands of report.md name the same --out.
fs::path single_run(const Corpus& c, const std::string& extra, int code) {
  const Outcome o = footfall("run " + q(c.config) + " --out " + q(c.dir / "out") + " " + extra);
  EXPECT_EQ(o.code, code) << o.output;
  fs::rename(c.dir / "out", c.dir / "single");
  return c.dir / "single";
}

TEST(Merge, FourShardsMergedEqualASingleRunButForTheTimings) {
  FOOTFALL_REQUIRE_EXE();
  const Corpus c = make_corpus("merge-equal", kFullOutputs);
  const fs::path single = single_run(c, "", 1);  // the damaged clips fail: exit 1
  // Shards on one thread each, given to the merge in reverse order.
  std::vector<fs::path> shards = run_shards(c, c.dir / "shards", 4, "--threads 1");
  std::set<std::string> ids;
  int clips = 0;
  for (int i = 0; i < 4; ++i) {
    const json m = manifest_of(shards[i]);
    EXPECT_EQ(m["shard"]["index"], i);
    EXPECT_EQ(m["shard"]["count"], 4);
    EXPECT_EQ(m["shard"]["corpus_clips"], 8);
    EXPECT_EQ(m["footfall_version"], manifest_of(single)["footfall_version"]);
    EXPECT_EQ(m["config_fingerprint"], manifest_of(single)["config_fingerprint"]);
    clips += m["counts"]["clips"].get<int>();
    for (const json& e : m["clips"]) ids.insert(e["id"].get<std::string>());
  }
  EXPECT_EQ(clips, 8);
  EXPECT_EQ(ids.size(), 8u);
  std::vector<fs::path> reversed(shards.rbegin(), shards.rend());
  Outcome o = merge(c.dir / "out", reversed);
  EXPECT_EQ(o.code, 1) << o.output;  // as the single run: some clips failed
  EXPECT_NE(o.output.find("8 clips: 5 converted, 0 up to date, 3 failed"), std::string::npos) << o.output;
  expect_same_tree_but_timings(single, c.dir / "out");
  const json log = json::parse(test::read_text(c.dir / "out" / "run-log.json"));
  EXPECT_EQ(log["shards"].size(), 4u);

  // Again into the same folder: nothing to copy, the same tree.
  o = merge(c.dir / "out", shards);
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find(" 0 files copied"), std::string::npos) << o.output;
  expect_same_tree_but_timings(single, c.dir / "out");
  fs::remove_all(c.dir);
}

TEST(Merge, ShardsBalancedByFramesAreDeterministicAndMergeToTheSameTree) {
  FOOTFALL_REQUIRE_EXE();
  const Corpus c = make_corpus("merge-frames", kQuickOutputs);
  const fs::path single = single_run(c, "", 1);
  const std::vector<fs::path> shards = run_shards(c, c.dir / "shards", 3, "--balance frames");
  const std::vector<fs::path> again = run_shards(c, c.dir / "again", 3, "--balance frames --threads 1");
  // The greedy of pipeline/shard.h on the frames the single run converted (a failed clip
  // weighs 1): data/'s clips are 249, 172, 74, 66 and 44 frames at 30 fps, far from ties.
  std::vector<std::pair<long, std::string>> clips;  // weight, id
  const json whole = manifest_of(single);
  for (const json& e : whole["clips"]) clips.emplace_back(e.value("frames", 1), e["id"]);
  std::sort(clips.begin(), clips.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<long> load(3, 0);
  std::vector<std::vector<std::string>> expected(3);
  for (const auto& [weight, id] : clips) {
    const auto lightest = std::min_element(load.begin(), load.end()) - load.begin();
    load[lightest] += weight;
    expected[lightest].push_back(id);
  }
  for (int i = 0; i < 3; ++i) {
    const json m = manifest_of(shards[i]);
    EXPECT_EQ(m["shard"]["balance"], "frames");
    EXPECT_EQ(m["clips"], manifest_of(again[i])["clips"]) << "shard " << i;
    std::vector<std::string> ids;
    for (const json& e : m["clips"]) ids.push_back(e["id"]);
    std::sort(expected[i].begin(), expected[i].end());
    EXPECT_EQ(ids, expected[i]) << "shard " << i;
  }
  const Outcome o = merge(c.dir / "out", shards);
  EXPECT_EQ(o.code, 1) << o.output;
  expect_same_tree_but_timings(single, c.dir / "out");
  fs::remove_all(c.dir);
}

TEST(Merge, OneFailFastShardMergedEqualsAFailFastRun) {
  FOOTFALL_REQUIRE_EXE();
  const Corpus c = make_corpus("merge-fail-fast", kQuickOutputs);
  // One clip at a time in id order: bad/garbage fails first, the other 7 are never started.
  write_bytes(c.config, test::read_text(c.config) + "run: {max_clips_in_flight: 1}\n");
  const fs::path single = single_run(c, "--fail-fast --threads 1", 1);
  ASSERT_EQ(manifest_of(single)["counts"]["not_run"], 7);
  const std::vector<fs::path> shards = run_shards(c, c.dir / "shards", 1, "--fail-fast --threads 1");
  const Outcome o = merge(c.dir / "out", shards);
  EXPECT_EQ(o.code, 1) << o.output;
  expect_same_tree_but_timings(single, c.dir / "out");
  fs::remove_all(c.dir);
}

// The merge's refusal: exit 2, each message, "nothing written" and no OUT.
void expect_refused(const fs::path& out, const std::vector<fs::path>& shards, const std::vector<std::string>& says) {
  const Outcome o = merge(out, shards);
  EXPECT_EQ(o.code, 2) << o.output;
  for (const std::string& s : says) EXPECT_NE(o.output.find(s), std::string::npos) << "no '" << s << "' in\n" << o.output;
  EXPECT_NE(o.output.find("nothing written"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
}

// A copy of a shard folder whose manifest.json edit() changed.
fs::path edited_copy(const fs::path& shard, const fs::path& to, const std::function<void(json&)>& edit) {
  fs::copy(shard, to, fs::copy_options::recursive);
  json m = manifest_of(to);
  edit(m);
  write_bytes(to / "manifest.json", m.dump(1) + "\n");
  return to;
}

TEST(Merge, RefusesShardsThatDoNotFitTogetherNamingThemAndWritesNothing) {
  FOOTFALL_REQUIRE_EXE();
  const Corpus c = make_corpus("merge-refusals", kQuickOutputs);
  const std::vector<fs::path> s = run_shards(c, c.dir / "s", 2, "");
  const fs::path out = c.dir / "out";
  const std::string s0 = s[0].string(), s1 = s[1].string();

  expect_refused(out, {s[0]}, {"shards missing: 1/2", s0 + " (0/2)"});
  expect_refused(out, {s[0], s[0], s[1]}, {"shard 0/2 is given 2 times: " + s0 + ", " + s0});

  // A shard of another count, of another config, of another version.
  const std::vector<fs::path> three = run_shards(c, c.dir / "three", 3, "");
  expect_refused(out, {s[0], three[1]}, {"different shard counts", s0 + " (0/2)", three[1].string() + " (1/3)"});
  const fs::path other_cfg = write_config(c.dir / "other.yaml", kQuickOutputs, "    - preset: uniform-60\n");
  Outcome o = footfall("run " + q(other_cfg) + " --shard 1/2 --out " + q(c.dir / "other"));
  ASSERT_EQ(o.code, 1) << o.output;
  expect_refused(out, {s[0], c.dir / "other"}, {"different configs (config fingerprints)", (c.dir / "other").string()});
  const fs::path old = edited_copy(s[1], c.dir / "old", [](json& m) { m["footfall_version"] = "0.0.1"; });
  expect_refused(out, {s[0], old}, {"different Footfall versions: 0.0.1 (" + old.string() + " (1/2))"});

  // A clip in two shards; a shard cut from another corpus (a clip added in between).
  const json first = manifest_of(s[0])["clips"][0];
  const fs::path twice = edited_copy(s[1], c.dir / "twice", [&](json& m) { m["clips"].push_back(first); });
  expect_refused(out, {s[0], twice},
                 {"clip " + first["id"].get<std::string>() + " is in two shards: " + s0 + " (0/2) and " +
                  twice.string() + " (1/2)"});
  fs::copy_file(c.inputs / "cmu-bvh" / "16_05.bvh", c.inputs / "cmu-bvh" / "16_06.bvh");
  o = footfall("run " + q(c.config) + " --shard 1/2 --out " + q(c.dir / "grown"));
  fs::remove(c.inputs / "cmu-bvh" / "16_06.bvh");
  expect_refused(out, {s[0], c.dir / "grown"}, {"parts of different corpora", "8 clips", "9 clips"});

  // Not a shard; a merge into a shard folder or around one.
  o = footfall("run " + q(c.config) + " --out " + q(c.dir / "whole"));
  expect_refused(out, {s[0], c.dir / "whole"}, {(c.dir / "whole" / "manifest.json").string() + ": not a shard's manifest"});
  expect_refused(s[0] / "merged", s, {"would be in shard folder " + s0});
  expect_refused(c.dir / "s", s, {"shard folder " + s1 + " lies inside the merged folder"});
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(c.dir);
}

TEST(Merge, ACopiedFileMustHoldWhatItsShardRecordedAndNeverGoesThroughALink) {
  FOOTFALL_REQUIRE_EXE();
  const Corpus c = make_corpus("merge-copies", kQuickOutputs);
  const std::vector<fs::path> s = run_shards(c, c.dir / "s", 2, "");
  const json clip = manifest_of(s[0])["clips"].back();  // a converted clip (the bad ones sort first)
  ASSERT_EQ(clip["status"], "converted");
  const std::string output = clip["outputs"][0]["path"];

  // Damaged after the shard wrote it: refused, and no corpus files.
  const fs::path damaged = c.dir / "damaged";
  fs::copy(s[0], damaged, fs::copy_options::recursive);
  write_bytes(damaged / output, test::read_text(damaged / output) + " ");
  Outcome o = merge(c.dir / "out", {damaged, s[1]});
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find((damaged / output).string() + ": error: changed since the shard wrote it"), std::string::npos)
      << o.output;
  EXPECT_FALSE(fs::exists(c.dir / "out" / "manifest.json"));

  // A symbolic link where a file goes, to a file outside OUT: left alone, and so is its target.
  const fs::path out = c.dir / "linked";
  const fs::path outside = c.dir / "outside.txt";
  write_bytes(outside, "a user's file");
  fs::create_directories((out / output).parent_path());
  fs::create_symlink(outside, out / output);
  o = merge(out, s);
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find((out / output).string() + ": error: a symbolic link"), std::string::npos) << o.output;
  EXPECT_EQ(test::read_text(outside), "a user's file");
  EXPECT_TRUE(fs::is_symlink(out / output));
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
  fs::remove_all(c.dir);
}

TEST(RunShard, BadShardOptionsAreUsageErrorsBeforeAnyWork) {
  FOOTFALL_REQUIRE_EXE();
  const Corpus c = make_corpus("shard-options", kQuickOutputs);
  const fs::path out = c.dir / "out";
  const std::string clip = (c.inputs / "cmu-bvh" / "16_05.bvh").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--shard 4/4", "I must be less than N"},
      {"--shard 1/0", "N must be 1 to"},
      {"--shard -1/4", "--shard takes I/N"},
      {"--shard 1", "--shard takes I/N"},
      {"--shard 1/4x", "--shard takes I/N"},
      {"--shard ' 1/4'", "--shard takes I/N"},
      {"--balance frames", "--balance needs --shard"},
      {"--shard 0/2 --balance weight", "--balance must be one of id, frames"},
      {"--shard 0/2 --only " + q(clip), "--only and --shard do not go together"},
  };
  for (const auto& [args, says] : cases) {
    const Outcome o = footfall("run " + q(c.config) + " --out " + q(out) + " " + args);
    EXPECT_EQ(o.code, 2) << args << "\n" << o.output;
    EXPECT_NE(o.output.find(says), std::string::npos) << args << "\n" << o.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // An --only run into a shard's folder would drop the shard from its manifest.
  const std::vector<fs::path> s = run_shards(c, c.dir / "s", 1, "");
  const std::string manifest = test::read_text(s[0] / "manifest.json");
  const json shard = json::parse(manifest)["shard"];
  EXPECT_EQ(shard["index"], 0);
  EXPECT_EQ(shard["count"], 1);
  EXPECT_EQ(shard["balance"], "id");
  EXPECT_EQ(shard["corpus_clips"], 8);
  EXPECT_EQ(shard["rerun_config"], c.config.string());
  const Outcome o = footfall("run " + q(c.config) + " --out " + q(s[0]) + " --only " + q(clip));
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("is shard 0/1's"), std::string::npos) << o.output;
  EXPECT_EQ(test::read_text(s[0] / "manifest.json"), manifest);
  fs::remove_all(c.dir);
}

}  // namespace
}  // namespace footfall
