// `footfall run --shard I/N`: its options are checked before any work.
#include <unistd.h>

#include <filesystem>
#include <fstream>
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
