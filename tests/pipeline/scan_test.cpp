// pipeline/scan: which files are clips, and their ids: safe as folders under OUT, unique,
// stable; symbolic link loops, the output folder, letter case, empty and --only selections.
#include "pipeline/scan.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/ascii.h"
#include "tests/test_support.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "HIERARCHY\n";
}

RunConfig config_for(const std::vector<fs::path>& roots, const fs::path& out) {
  RunConfig cfg;
  for (const fs::path& r : roots) cfg.inputs.roots.push_back({r.string(), {}});
  cfg.outputs.dir = out.string();
  return cfg;
}

std::vector<std::string> ids(const ScanResult& r) {
  std::vector<std::string> out;
  for (const ClipTask& t : r.tasks) out.push_back(t.id);
  return out;
}

std::string all_messages(const ScanResult& r) {
  std::string s;
  for (const ConfigError& e : r.errors) s += e.key_path + ": " + e.message + "\n";
  return s;
}

// OUT/<id> lies strictly inside OUT, and no component is '.', '..' or empty.
void expect_inside(const std::string& id) {
  EXPECT_FALSE(id.empty());
  EXPECT_NE(id.front(), '/') << id;
  for (const fs::path& c : fs::path(id)) {
    EXPECT_NE(c, ".") << id;
    EXPECT_NE(c, "..") << id;
    EXPECT_FALSE(c.empty()) << id;
  }
  const fs::path out("/out");
  const std::string rel = (out / id).lexically_normal().lexically_relative(out).generic_string();
  EXPECT_FALSE(rel.empty() || rel == "." || rel.starts_with("..")) << id;
}

TEST(Scan, NamesThatWouldClimbOrCollideWithFootfallsFilesGetSafeIds) {
  const fs::path dir = test::temp_dir("scan-names");
  const fs::path root = dir / "in";
  for (const char* name : {"...bvh", "..bvh", "a:b?.bvh", "tab\tname.bvh", "manifest.json.bvh", "x/clip.json.bvh",
                           "x/motion.exr.bvh", "bad\xff\xfe.bvh", "plain.bvh"}) {
    touch(root / name);
  }
  const ScanResult r = scan_inputs(config_for({root}, dir / "out"), {});
  ASSERT_TRUE(r.errors.empty()) << all_messages(r);
  const std::vector<std::string> expected{"__", "_", "a_b_", "bad__", "manifest.json_", "plain", "tab_name",
                                          "x/clip.json_", "x/motion.exr_"};
  std::vector<std::string> got = ids(r);
  std::vector<std::string> want = expected;
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
  for (const std::string& id : got) expect_inside(id);
  fs::remove_all(dir);
}

// Roots a/data (16_05, 16_05~2) and b/data (16_05): the old "~2" rule gave two clips one id.
TEST(Scan, RootsWithOneFolderNameAndSuffixLikeNamesGiveDistinctIds) {
  const fs::path dir = test::temp_dir("scan-suffix");
  touch(dir / "a" / "data" / "16_05.bvh");
  touch(dir / "a" / "data" / "16_05~2.bvh");
  touch(dir / "b" / "data" / "16_05.bvh");
  const ScanResult r = scan_inputs(config_for({dir / "a" / "data", dir / "b" / "data"}, dir / "out"), {});
  ASSERT_TRUE(r.errors.empty()) << all_messages(r);
  EXPECT_EQ(ids(r), (std::vector<std::string>{"a/data/16_05", "a/data/16_05~2", "b/data/16_05"}));
  fs::remove_all(dir);
}

// Files that give one id: the first keeps it, the others get a suffix from their own name,
// which does not change when more clips appear or when --only picks one.
TEST(Scan, ClashingIdsGetASuffixThatDependsOnlyOnTheFilesOwnName) {
  const fs::path dir = test::temp_dir("scan-clash");
  const fs::path root = dir / "in";
  touch(root / "Walk.bvh");
  touch(root / "walk.bvh");
  touch(root / "walk.amc");
  const RunConfig cfg = config_for({root}, dir / "out");
  const ScanResult first = scan_inputs(cfg, {});
  ASSERT_TRUE(first.errors.empty()) << all_messages(first);
  ASSERT_EQ(first.tasks.size(), 3u);
  std::map<std::string, std::string> id_of;
  std::set<std::string> folded;
  for (const ClipTask& t : first.tasks) {
    id_of[t.rel_path] = t.id;
    folded.insert(core::ascii_lowercase(t.id));
  }
  EXPECT_EQ(folded.size(), 3u) << "ids must differ ignoring case";
  EXPECT_EQ(id_of["Walk.bvh"], "Walk");  // first by relative path
  EXPECT_TRUE(id_of["walk.amc"].starts_with("walk~")) << id_of["walk.amc"];
  EXPECT_EQ(id_of["walk.amc"].size(), std::string("walk~").size() + 8);

  // More clips, one of them clashing too (after Walk.bvh in byte order): the ids stay.
  touch(root / "walk.BVH");
  touch(root / "zz" / "other.bvh");
  const ScanResult second = scan_inputs(cfg, {});
  ASSERT_TRUE(second.errors.empty()) << all_messages(second);
  for (const ClipTask& t : second.tasks) {
    if (id_of.count(t.rel_path)) {
      EXPECT_EQ(t.id, id_of[t.rel_path]) << t.rel_path;
    }
  }
  // --only picks a clip with the id it has in the whole corpus.
  const ScanResult only = scan_inputs(cfg, {(root / "walk.amc").string()});
  ASSERT_TRUE(only.errors.empty()) << all_messages(only);
  ASSERT_EQ(only.tasks.size(), 1u);
  EXPECT_EQ(only.tasks[0].id, id_of["walk.amc"]);
  EXPECT_EQ(only.tasks[0].index, 0);
  fs::remove_all(dir);
}

TEST(Scan, AnIdStillTakenAfterItsSuffixIsAnErrorNamingBothFiles) {
  const fs::path dir = test::temp_dir("scan-taken");
  const fs::path root = dir / "in";
  touch(root / "a.bvh");
  touch(root / "a.amc");
  // Find the suffix a.bvh gets, then add a file that already has that name.
  const RunConfig cfg = config_for({root}, dir / "out");
  const ScanResult before = scan_inputs(cfg, {});
  ASSERT_EQ(before.tasks.size(), 2u);
  const std::string suffixed = before.tasks[1].id;
  ASSERT_TRUE(suffixed.starts_with("a~")) << suffixed;
  touch(root / (suffixed + ".bvh"));
  const ScanResult r = scan_inputs(cfg, {});
  ASSERT_EQ(r.errors.size(), 1u) << all_messages(r);
  EXPECT_TRUE(r.tasks.empty());
  EXPECT_NE(r.errors[0].message.find((root / "a.bvh").string()), std::string::npos) << r.errors[0].message;
  EXPECT_NE(r.errors[0].message.find((root / (suffixed + ".bvh")).string()), std::string::npos)
      << r.errors[0].message;
  fs::remove_all(dir);
}

TEST(Scan, SymbolicLinkLoopsAndRepeatedFoldersAreVisitedOnce) {
  const fs::path dir = test::temp_dir("scan-loop");
  const fs::path root = dir / "in";
  touch(root / "a" / "1.bvh");
  touch(root / "a" / "b" / "2.bvh");
  touch(root / "c" / "3.bvh");
  touch(root / "c" / "4.bvh");
  fs::create_symlink("../..", root / "a" / "b" / "up");   // a loop back to the root
  fs::create_symlink("..", root / "c" / "parent");         // another
  fs::create_symlink("a", root / "0-alias");               // a folder scanned already
  touch(dir / "elsewhere" / "5.bvh");
  fs::create_symlink(dir / "elsewhere", root / "ext");     // a folder reached only by a link
  const ScanResult r = scan_inputs(config_for({root}, dir / "out"), {});
  ASSERT_TRUE(r.errors.empty()) << all_messages(r);
  EXPECT_EQ(ids(r), (std::vector<std::string>{"a/1", "a/b/2", "c/3", "c/4", "ext/5"}));
  fs::remove_all(dir);
}

TEST(Scan, TheOutputFolderAndOtherRunsOutputFoldersInsideARootAreSkipped) {
  const fs::path dir = test::temp_dir("scan-out");
  const fs::path root = dir / "in";
  touch(root / "walk.bvh");
  touch(root / "out" / "walk" / "t" / "copy" / "retargeted.bvh");
  // An older run's output folder elsewhere in the root: it holds a Footfall manifest.
  touch(root / "old-out" / "walk" / "t" / "copy" / "retargeted.bvh");
  std::ofstream(root / "old-out" / "manifest.json")
      << R"({"footfall_version": "0.1.0", "config_fingerprint": "abc", "clips": []})";
  // A folder with some other manifest.json is data.
  touch(root / "session" / "jog.bvh");
  std::ofstream(root / "session" / "manifest.json") << R"({"take": 3})";
  const ScanResult r = scan_inputs(config_for({root}, root / "out"), {});
  ASSERT_TRUE(r.errors.empty()) << all_messages(r);
  EXPECT_EQ(ids(r), (std::vector<std::string>{"session/jog", "walk"}));

  // The output folder cannot be the input folder itself.
  const ScanResult same = scan_inputs(config_for({root}, root), {});
  ASSERT_EQ(same.errors.size(), 1u);
  EXPECT_EQ(same.errors[0].key_path, "outputs.dir");
  fs::remove_all(dir);
}

TEST(Scan, ExtensionsAndGlobsMatchIgnoringCase) {
  const fs::path dir = test::temp_dir("scan-case");
  const fs::path root = dir / "in";
  touch(root / "WALK.BVH");
  touch(root / "Run.Bvh");
  touch(root / "SUB" / "02_01.AMC");
  touch(root / "notes.txt");
  RunConfig cfg = config_for({root}, dir / "out");
  ScanResult r = scan_inputs(cfg, {});
  ASSERT_TRUE(r.errors.empty()) << all_messages(r);
  EXPECT_EQ(ids(r), (std::vector<std::string>{"Run", "SUB/02_01", "WALK"}));
  cfg.inputs.globs = {"sub/**/*.amc", "**/walk.*"};
  r = scan_inputs(cfg, {});
  ASSERT_TRUE(r.errors.empty()) << all_messages(r);
  EXPECT_EQ(ids(r), (std::vector<std::string>{"SUB/02_01", "WALK"}));
  fs::remove_all(dir);
}

TEST(Scan, NoMatchingClipIsAnErrorNamingRootsAndGlobs) {
  const fs::path dir = test::temp_dir("scan-none");
  const fs::path root = dir / "in";
  touch(root / "walk.bvh");
  RunConfig cfg = config_for({root}, dir / "out");
  cfg.inputs.globs = {"**/run*.bvh"};
  const ScanResult r = scan_inputs(cfg, {});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_TRUE(r.tasks.empty());
  EXPECT_NE(r.errors[0].message.find(root.string()), std::string::npos) << r.errors[0].message;
  EXPECT_NE(r.errors[0].message.find("**/run*.bvh"), std::string::npos) << r.errors[0].message;
  fs::remove_all(dir);
}

TEST(Scan, OnlyFilesOutsideTheCorpusAreErrors) {
  const fs::path dir = test::temp_dir("scan-only");
  const fs::path root = dir / "in";
  touch(root / "walk.bvh");
  touch(root / "readme.bvh.txt");
  touch(dir / "elsewhere.bvh");
  RunConfig cfg = config_for({root}, dir / "out");
  ScanResult r = scan_inputs(cfg, {(dir / "elsewhere.bvh").string()});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_TRUE(r.tasks.empty());
  EXPECT_EQ(r.errors[0].key_path, "--only");
  EXPECT_NE(r.errors[0].message.find("under no input root"), std::string::npos) << r.errors[0].message;
  cfg.inputs.globs = {"**/run*.bvh", "**/walk.bvh"};
  r = scan_inputs(cfg, {(root / "readme.bvh.txt").string()});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("not a clip of the corpus"), std::string::npos) << r.errors[0].message;
  // A file under the root, reached by a relative path with '..' in it.
  r = scan_inputs(cfg, {(root / ".." / "in" / "walk.bvh").string()});
  ASSERT_TRUE(r.errors.empty()) << all_messages(r);
  EXPECT_EQ(ids(r), (std::vector<std::string>{"walk"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace footfall::pipeline
