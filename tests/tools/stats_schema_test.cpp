// One stats.json schema for every command: `footfall retarget --stats` and `footfall run`
// write the same record for the same clip, target and method, and `footfall stats --json`
// prints the record's metrics object.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/test_support.h"

namespace footfall {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using test::footfall_exe;
using test::read_text;

int footfall(const std::string& args, std::string* output) {
  int code = -1;
  *output = test::run_command(footfall_exe() + " " + args + " 2>&1", &code);
  return code;
}

// Compares a and b key by key at every depth: the same keys, numbers within tol, other
// values equal. Keys in `skip` (dotted paths) may hold different values, not different types.
void expect_same_record(const json& a, const json& b, const std::set<std::string>& skip, double tol,
                        const std::string& where = "") {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
    for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
    for (const std::string& k : keys) {
      const std::string path = where.empty() ? k : where + "." + k;
      if (!a.contains(k) || !b.contains(k)) {
        ADD_FAILURE() << "key '" << path << "' is only in " << (a.contains(k) ? "the first" : "the second");
        continue;
      }
      expect_same_record(a[k], b[k], skip, tol, path);
    }
    return;
  }
  if (a.is_number() && b.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), tol) << where;
    return;
  }
  EXPECT_EQ(a.type(), b.type()) << where << ": " << a << " vs " << b;
  if (!skip.count(where)) {
    EXPECT_EQ(a, b) << where;
  }
}

TEST(StatsSchema, RetargetStatsAndRunWriteTheSameRecordForTheSameClipTargetAndMethod) {
  FOOTFALL_REQUIRE_EXE();
  const fs::path dir = test::temp_dir("stats-schema");
  const fs::path clip = test::source_dir() / "data" / "cmu-bvh" / "16_05.bvh";
  fs::create_directories(dir / "corpus");
  fs::copy_file(clip, dir / "corpus" / "16_05.bvh");
  std::ofstream(dir / "run.yaml") << "version: 1\n"
                                     "inputs: {roots: [corpus]}\n"
                                     "retarget:\n"
                                     "  targets: [{preset: paper-table1}]\n"
                                     "  methods: [limb-vector]\n"
                                     "  ground_match: [robust]\n"
                                     "outputs: {dir: out, artefacts: [stats], layout: per-item}\n";
  std::string output;
  ASSERT_EQ(footfall("run '" + (dir / "run.yaml").string() + "' --threads 1", &output), 0) << output;
  ASSERT_EQ(footfall("retarget '" + clip.string() + "' --target paper-table1 --method limb-vector "
                     "--ground-match robust -q -o '" + (dir / "r.bvh").string() + "' --stats '" +
                     (dir / "r.json").string() + "'",
                     &output),
            0)
      << output;
  const json run = json::parse(read_text(dir / "out" / "16_05" / "paper-table1" / "limb-vector-robust" / "stats.json"));
  const json cli = json::parse(read_text(dir / "r.json"));
  ASSERT_TRUE(run.contains("schema_version")) << run.dump(1);
  // The input path is relative to the run's root, as given to retarget; the target spec is
  // the run's description ("preset paper-table1"), retarget's --target value.
  expect_same_record(run, cli, {"input", "target.spec"}, 1e-12);
  EXPECT_EQ(run["input"], "16_05.bvh");
  EXPECT_EQ(cli["input"], clip.string());
  EXPECT_EQ(run["target"]["name"], "paper-table1");
  EXPECT_EQ(run["method"], "limb-vector");
  EXPECT_EQ(run["ground_match"], "robust");

  // `footfall stats --json` prints the record's metrics objects: the source's own, the
  // same numbers as the record's source; the result against its source, the same keys.
  ASSERT_EQ(footfall("stats '" + clip.string() + "' --json", &output), 0) << output;
  const json own = json::parse(output);
  EXPECT_EQ(own["schema_version"], run["schema_version"]);
  expect_same_record(own["source"], run["source"], {}, 1e-12, "source");
  ASSERT_EQ(footfall("stats '" + (dir / "r.bvh").string() + "' --reference '" + clip.string() + "' --json", &output),
            0)
      << output;
  const json against = json::parse(output);
  // Keys alike; the values are measured on the BVH's printed numbers, so not compared.
  expect_same_record(against["retarget"], run["retarget"], {}, std::numeric_limits<double>::infinity(), "retarget");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace footfall
