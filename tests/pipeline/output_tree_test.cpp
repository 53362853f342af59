// pipeline/output_tree: temporary files of interrupted runs and outputs the manifest no
// longer lists are removed; nothing Footfall did not write ever is.
#include "pipeline/output_tree.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/hash.h"
#include "tests/test_support.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

TEST(OutputTree, RemovesOnlyFootfallsOwnTemporaryFiles) {
  const fs::path out = test::temp_dir("tree-tmp");
  const std::vector<std::string> footfalls{"walk/t/copy/motion.exr.tmp-123", "walk/t/copy/trajectory.exr.tmp-9",
                                           "manifest.json.tmp-123456789", "walk/clip.json.tmp-0",
                                           "walk/t/copy/motion.npz.tmp-3",
                                           // The humanml3d artefact's folder holds only Footfall's files.
                                           "humanml3d/joints/walk+t+copy.npy.tmp-77", "humanml3d/Mean.npy.tmp-1"};
  const std::vector<std::string> users{"notes.txt.tmp-5",  "walk/t/copy/motion.exr.tmp-12a", "walk/motion.exr",
                                       "mine.tmp-1",       "walk/t/copy/motion.exr.tmp-1234567890",
                                       "inputs/stats.json.tmp-4", "walk/humanml3d/x.npy.tmp-2"};
  for (const std::string& f : footfalls) write(out / f, "partial");
  for (const std::string& f : users) write(out / f, "mine");
  // A link to a folder outside OUT is not followed.
  const fs::path outside = test::temp_dir("tree-tmp-outside");
  write(outside / "stats.json.tmp-7", "not under OUT");
  fs::create_symlink(outside, out / "linked");

  EXPECT_EQ(remove_temp_files(out, {out / "inputs"}), static_cast<int>(footfalls.size()));
  for (const std::string& f : footfalls) EXPECT_FALSE(fs::exists(out / f)) << f;
  for (const std::string& f : users) EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_TRUE(fs::exists(outside / "stats.json.tmp-7"));
  fs::remove_all(out);
  fs::remove_all(outside);
}

TEST(OutputTree, ListedFilesLeavePathsThatCouldClimbOut) {
  const json m = {{"footfall_version", "1"},
                  {"clips",
                   {{{"id", "walk"},
                     {"status", "converted"},
                     {"outputs",
                      {{{"path", "walk/t/copy/stats.json"}, {"sha256", "aa"}},
                       {{"path", "../escape"}, {"sha256", "bb"}},
                       {{"path", "/etc/passwd"}, {"sha256", "cc"}},
                       {{"path", "walk/./x"}, {"sha256", "dd"}},
                       {{"path", "walk//x"}, {"sha256", "ee"}},
                       {{"path", "walk\\..\\x"}, {"sha256", "ff"}}}}},
                    {{"id", ".."}, {"status", "converted"}},
                    {{"id", "bad"}, {"status", "failed"}}}},
                  {"stale",
                   {{{"path", "old/t/copy/motion.exr"}, {"sha256", "11"}, {"clip", "old"}},
                    {{"path", "old/clip.json"}, {"sha256", ""}, {"clip", "old"}},
                    {{"path", "../../up"}, {"sha256", "22"}, {"clip", "old"}}}}};
  const auto files = listed_files(m.dump());
  ASSERT_TRUE(files);
  ASSERT_EQ(files->size(), 4u);
  EXPECT_EQ((*files)[0].path, "walk/t/copy/stats.json");
  EXPECT_EQ((*files)[1].path, "walk/clip.json");
  EXPECT_EQ((*files)[2].path, "old/t/copy/motion.exr");
  EXPECT_EQ((*files)[3].path, "old/clip.json");
  EXPECT_EQ((*files)[3].clip_id, "old");
  EXPECT_FALSE(listed_files("{\"clips\": []}"));  // not a Footfall manifest
  EXPECT_FALSE(listed_files("not json"));
}

// A target dropped from the config: its outputs go, with the folders that held only them;
// a changed output, a user's file beside them and a path behind a link stay.
TEST(OutputTree, RemovesStaleOutputsButNeverAUsersFile) {
  const fs::path out = test::temp_dir("tree-stale");
  const auto listed = [&](const std::string& path, const std::string& text) {
    write(out / path, text);
    return ListedFile{path, io::sha256_hex(text), "walk"};
  };
  std::vector<ListedFile> previous{
      listed("walk/kept/copy/stats.json", "{}"),         // still listed
      listed("walk/dropped/copy/stats.json", "{\"a\":1}"),
      listed("walk/dropped/copy/motion.exr", "exr"),
      listed("walk/dropped/limb/motion.exr", "exr2"),
      listed("walk/edited/copy/stats.json", "{\"b\":2}"),
      listed("walk/mixed/copy/stats.json", "{\"c\":3}"),
      {"gone/clip.json", "", "gone"},
  };
  write(out / "gone" / "clip.json", R"({"id": "gone", "status": "converted"})");
  write(out / "walk" / "edited" / "copy" / "stats.json", "a user's edit");
  write(out / "walk" / "mixed" / "copy" / "notes.txt", "a user's file");
  // A listed path reached through a link the user made: not Footfall's folder.
  const fs::path elsewhere = test::temp_dir("tree-stale-elsewhere");
  write(elsewhere / "copy" / "stats.json", "{}");
  fs::create_symlink(elsewhere, out / "walk" / "linked");
  previous.push_back({"walk/linked/copy/stats.json", io::sha256_hex("{}"), "walk"});
  const std::vector<ListedFile> current{{"walk/kept/copy/stats.json", io::sha256_hex("{}"), "walk"}};

  // What a run that may not remove them tracks instead.
  std::vector<std::string> changed;
  const std::vector<ListedFile> stale = stale_files(out, previous, current, &changed);
  ASSERT_EQ(stale.size(), 5u);
  EXPECT_EQ(stale[0].path, "gone/clip.json");
  EXPECT_EQ(changed, std::vector<std::string>{"walk/edited/copy/stats.json"});

  const StaleRemoval r = remove_stale_outputs(out, previous, current);
  EXPECT_EQ(r.files, 5);  // dropped x3, mixed's stats.json, gone/clip.json
  EXPECT_EQ(r.kept, std::vector<std::string>{"walk/edited/copy/stats.json"});
  EXPECT_TRUE(fs::exists(out / "walk" / "kept" / "copy" / "stats.json"));
  EXPECT_FALSE(fs::exists(out / "walk" / "dropped"));  // emptied folders go
  EXPECT_FALSE(fs::exists(out / "gone"));
  EXPECT_EQ(std::ifstream(out / "walk" / "edited" / "copy" / "stats.json").get(), 'a');
  EXPECT_TRUE(fs::exists(out / "walk" / "mixed" / "copy" / "notes.txt"));
  EXPECT_TRUE(fs::exists(elsewhere / "copy" / "stats.json"));
  EXPECT_TRUE(fs::is_directory(out));
  fs::remove_all(out);
  fs::remove_all(elsewhere);
}

}  // namespace
}  // namespace footfall::pipeline
