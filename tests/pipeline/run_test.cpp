// `footfall run` end to end, on the bundled data/ samples and tests/data/corpus_bad/:
// damaged files among good ones, determinism over thread counts, config errors, the
// incremental re-run, and third-party readers of the outputs.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/clip.h"
#include "core/kinematics.h"
#include "io/bvh/bvh_reader.h"
#include "io/exr/exr_multipart.h"
#include "io/exr/motion_tensor.h"
#include "tests/test_support.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using test::footfall_exe;
using test::read_text;

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// A small corpus in a temp folder: two good clips from data/ (one BVH, one ASF/AMC) and
// the damaged files of tests/data/corpus_bad/.
fs::path make_corpus(const std::string& name, bool with_bad) {
  const fs::path dir = test::temp_dir(name) / "corpus";
  const fs::path data = test::source_dir() / "data";
  fs::create_directories(dir / "good");
  fs::copy_file(data / "cmu-bvh" / "07_12.bvh", dir / "good" / "07_12.bvh");
  fs::copy_file(data / "cmu-asf-amc" / "02.asf", dir / "good" / "02.asf");
  fs::copy_file(data / "cmu-asf-amc" / "02_03.amc", dir / "good" / "02_03.amc");
  if (with_bad) {
    fs::create_directories(dir / "bad");
    for (const auto& e : fs::directory_iterator(test::source_dir() / "tests" / "data" / "corpus_bad")) {
      fs::copy_file(e.path(), dir / "bad" / e.path().filename());
    }
  }
  return dir;
}

// A config next to the corpus: two targets, two methods, 30 fps, the given output layout.
fs::path write_config(const fs::path& corpus, const std::string& extra = "", const std::string& layout = "per-item") {
  const fs::path cfg = corpus.parent_path() / "run.yaml";
  write_text(cfg,
             "version: 1\n"
             "inputs: {roots: [corpus]}\n"
             "normalise: {resample_fps: 30}\n"
             "retarget:\n"
             "  targets:\n"
             "    - preset: uniform-80\n"
             "    - name: aug\n"
             "      sample: {count: 1, seed: 7}\n"
             "  methods: [root-scale, limb-vector]\n"
             "outputs: {dir: out, layout: " + layout + "}\n" +
                 extra);
  return cfg;
}

int run_footfall(const std::string& args, std::string* output = nullptr) {
  int code = -1;
  const std::string out = test::run_command(footfall_exe() + " run " + args + " 2>&1", &code);
  if (output) *output = out;
  return code;
}

#define REQUIRE_FOOTFALL_EXE() FOOTFALL_REQUIRE_EXE()

std::map<std::string, std::string> tree_bytes(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files[e.path().lexically_relative(root).generic_string()] = read_text(e.path());
  }
  return files;
}

TEST(Run, ConvertsTheGoodClipsOfADamagedCorpusAndListsTheBadOnesWithTheirErrors) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-bad", true);
  const fs::path cfg = write_config(corpus);
  std::string output;
  const int code = run_footfall("'" + cfg.string() + "' --threads 2", &output);
  EXPECT_EQ(code, 1) << output;

  const fs::path out = corpus.parent_path() / "out";
  const json manifest = json::parse(read_text(out / "manifest.json"));
  std::map<std::string, json> by_id;
  for (const json& c : manifest["clips"]) by_id[c["id"].get<std::string>()] = c;
  ASSERT_EQ(by_id.size(), 5u) << manifest.dump(1);

  for (const char* id : {"good/07_12", "good/02_03"}) {
    const json& c = by_id[id];
    EXPECT_EQ(c["status"], "converted") << c.dump(1);
    EXPECT_EQ(c["sha256"].get<std::string>().size(), 64u);
    // 2 targets x 2 methods x 4 artefacts, plus clip.json.
    ASSERT_EQ(c["outputs"].size(), 16u) << c.dump(1);
    for (const json& o : c["outputs"]) EXPECT_TRUE(fs::is_regular_file(out / o["path"].get<std::string>())) << o;
  }
  for (const char* id : {"bad/truncated", "bad/garbage", "bad/nan"}) {
    const json& c = by_id[id];
    EXPECT_EQ(c["status"], "failed") << c.dump(1);
    ASSERT_TRUE(c.contains("error")) << c.dump(1);
    const std::string file = c["error"]["file"];
    EXPECT_NE(file.find(std::string(id).substr(4)), std::string::npos) << file;
    EXPECT_FALSE(fs::exists(out / id)) << "a failed clip left outputs";
    // The error is on stderr, compiler style.
    EXPECT_NE(output.find(c["error"]["formatted"].get<std::string>()), std::string::npos) << output;
  }
  // The parsers place these two errors on a line.
  EXPECT_GT(by_id["bad/truncated"]["error"]["line"].get<int>(), 0);
  EXPECT_GT(by_id["bad/nan"]["error"]["line"].get<int>(), 186);  // in the motion section
  EXPECT_EQ(by_id["bad/nan"]["error"]["code"], "non_finite") << by_id["bad/nan"].dump(1);

  // summary.csv: one row per good clip x target x method, sorted.
  std::istringstream csv(read_text(out / "summary.csv"));
  std::string line;
  std::vector<std::string> rows;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("clip,target,method,frames", 0), 0u);
  while (std::getline(csv, line)) rows.push_back(line.substr(0, line.find(',', line.find(',', line.find(',') + 1) + 1)));
  const std::vector<std::string> expected{
      "good/02_03,aug-0,limb-vector-robust",      "good/02_03,aug-0,root-scale",
      "good/02_03,uniform-80,limb-vector-robust", "good/02_03,uniform-80,root-scale",
      "good/07_12,aug-0,limb-vector-robust",      "good/07_12,aug-0,root-scale",
      "good/07_12,uniform-80,limb-vector-robust", "good/07_12,uniform-80,root-scale"};
  EXPECT_EQ(rows, expected);

  // report.md names each failure with its location and a re-run command.
  const std::string report = read_text(out / "report.md");
  for (const char* id : {"bad/truncated", "bad/garbage", "bad/nan"}) {
    EXPECT_NE(report.find(std::string("**") + id + "**"), std::string::npos) << report;
    EXPECT_NE(report.find("--only " + (corpus / id).string() + ".bvh"), std::string::npos) << report;
  }
  EXPECT_NE(report.find("| good/07_12 | limb-vector-robust |"), std::string::npos) << report;
  fs::remove_all(corpus.parent_path());
}

// `limits:` turns a clip over them into a reported failure at stage "limits" that names
// the file and the limit, leaves none of its files, and keeps the other clips' work.
TEST(Run, LimitsTurnAClipOverThemIntoAReportedFailure) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-limits", false);
  const fs::path out = corpus.parent_path() / "out";
  ASSERT_EQ(run_footfall("'" + write_config(corpus).string() + "'"), 0);
  std::map<std::string, std::int64_t> frames;
  const json first = json::parse(read_text(out / "manifest.json"));
  for (const json& c : first["clips"]) frames[c["id"].get<std::string>()] = c["frames"].get<std::int64_t>();
  ASSERT_EQ(frames.size(), 2u);
  ASSERT_NE(frames["good/07_12"], frames["good/02_03"]);
  const std::string longer = frames["good/07_12"] > frames["good/02_03"] ? "good/07_12" : "good/02_03";
  const std::string shorter = longer == "good/07_12" ? "good/02_03" : "good/07_12";
  const std::int64_t limit = frames[shorter];

  fs::remove_all(out);
  std::string output;
  EXPECT_EQ(run_footfall("'" + write_config(corpus, "limits: {frames_per_clip: " + std::to_string(limit) + "}\n").string() + "'",
                         &output),
            1)
      << output;
  std::map<std::string, json> by_id;
  const json limited = json::parse(read_text(out / "manifest.json"));
  for (const json& c : limited["clips"]) by_id[c["id"].get<std::string>()] = c;
  ASSERT_EQ(by_id.size(), 2u);
  EXPECT_EQ(by_id[shorter]["status"], "converted");
  const json& failed = by_id[longer];
  EXPECT_EQ(failed["status"], "failed") << failed.dump(1);
  EXPECT_EQ(failed["stage"], "limits") << failed.dump(1);
  EXPECT_EQ(failed["error"]["code"], "limit_exceeded") << failed.dump(1);
  const std::string message = failed["error"]["formatted"];
  EXPECT_NE(message.find("above limits.frames_per_clip = " + std::to_string(limit)), std::string::npos) << message;
  EXPECT_NE(message.find(fs::path(longer).filename().string()), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out / longer)) << "a clip over the limit left files";

  // A time limit no clip can meet fails every clip the same way, with nothing written.
  fs::remove_all(out);
  EXPECT_EQ(run_footfall("'" + write_config(corpus, "limits: {seconds_per_clip: 1e-9}\n").string() + "'", &output), 1)
      << output;
  const json timed = json::parse(read_text(out / "manifest.json"));
  ASSERT_EQ(timed["clips"].size(), 2u);
  for (const json& c : timed["clips"]) {
    EXPECT_EQ(c["stage"], "limits") << c.dump(1);
    EXPECT_NE(c["error"]["formatted"].get<std::string>().find("above limits.seconds_per_clip"), std::string::npos);
    EXPECT_FALSE(fs::exists(out / c["id"].get<std::string>()));
  }
  // A negative limit is a config error, before any work.
  fs::remove_all(out);
  EXPECT_EQ(run_footfall("'" + write_config(corpus, "limits: {frames_per_clip: -1}\n").string() + "'", &output), 2)
      << output;
  EXPECT_NE(output.find("limits.frames_per_clip"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
  fs::remove_all(corpus.parent_path());
}

// Target bodies read from skeleton files of either format, for clips of either format: the
// bundled CMU ASF and the 3ds Max-named BVH, joints mapped by leg chains and arm names.
TEST(Run, TargetSkeletonFilesOfEitherFormatRetargetEveryClip) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-target-files", false);
  const fs::path data = test::source_dir() / "data";
  const fs::path cfg = corpus.parent_path() / "run.yaml";
  write_text(cfg, "version: 1\n"
                  "inputs: {roots: [corpus]}\n"
                  "normalise: {resample_fps: 30}\n"
                  "retarget:\n"
                  "  targets:\n"
                  "    - {name: asf-02, file: '" + (data / "cmu-asf-amc" / "02.asf").string() + "'}\n"
                  "    - {name: bvh-131, file: '" + (data / "cmu-bvh-alt" / "131_01_max.bvh").string() + "'}\n"
                  "  methods: [limb-vector]\n"
                  "outputs: {dir: out}\n");
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;

  const fs::path out = corpus.parent_path() / "out";
  std::istringstream csv(read_text(out / "summary.csv"));
  std::string line;
  std::vector<std::string> rows;
  std::getline(csv, line);
  while (std::getline(csv, line)) rows.push_back(line.substr(0, line.find(',', line.find(',') + 1)));
  const std::vector<std::string> expected{"good/02_03,asf-02", "good/02_03,bvh-131", "good/07_12,asf-02",
                                          "good/07_12,bvh-131"};
  EXPECT_EQ(rows, expected);
  // The two bodies differ, so the retargeted clips do (same clip, same method).
  const json manifest = json::parse(read_text(out / "manifest.json"));
  std::map<std::string, std::string> bvh_by_target;
  for (const json& c : manifest["clips"]) {
    if (c["id"] != "good/07_12") continue;
    for (const json& o : c["outputs"]) {
      const std::string path = o["path"];
      // good/07_12/<target>/<method>/retargeted.bvh
      if (path.ends_with(".bvh")) bvh_by_target[std::next(fs::path(path).begin(), 2)->string()] = path;
    }
  }
  ASSERT_EQ(bvh_by_target.size(), 2u) << manifest.dump(1);
  EXPECT_EQ(bvh_by_target.begin()->first, "asf-02");
  EXPECT_NE(read_text(out / bvh_by_target.begin()->second), read_text(out / bvh_by_target.rbegin()->second));
  fs::remove_all(corpus.parent_path());
}

class RunLayouts : public ::testing::TestWithParam<const char*> {};

TEST_P(RunLayouts, OutputsAreByteIdenticalWithOneAndTwoThreads) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus(std::string("run-determinism-") + GetParam(), true);
  const fs::path cfg = write_config(corpus, "", GetParam());
  // The same output folder for both runs (the report's re-run commands name it).
  const fs::path out = corpus.parent_path() / "out", out1 = corpus.parent_path() / "out1",
                 out2 = corpus.parent_path() / "out2";
  std::string o1, o2;
  EXPECT_EQ(run_footfall("'" + cfg.string() + "' --threads 1", &o1), 1) << o1;
  fs::rename(out, out1);
  EXPECT_EQ(run_footfall("'" + cfg.string() + "' --threads 2", &o2), 1) << o2;
  fs::rename(out, out2);
  auto a = tree_bytes(out1), b = tree_bytes(out2);
  ASSERT_TRUE(a.count("run-log.json") && b.count("run-log.json"));
  EXPECT_EQ(json::parse(a["run-log.json"])["threads"], 1);
  EXPECT_EQ(json::parse(b["run-log.json"])["threads"], 2);
  a.erase("run-log.json");
  b.erase("run-log.json");
  // Corpus files + 2 clips x (clip.json + 4 BVH + 3 clip files | 16 item files).
  EXPECT_GT(a.size(), std::string(GetParam()) == "per-clip" ? 15u : 30u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    EXPECT_TRUE(bytes == b[path]) << path << " differs between 1 and 2 threads";
  }
  fs::remove_all(corpus.parent_path());
}

INSTANTIATE_TEST_SUITE_P(Run, RunLayouts, ::testing::Values("per-clip", "per-item"),
                         [](const auto& p) { return std::string(p.param) == "per-clip" ? "PerClip" : "PerItem"; });

TEST(Run, AConfigErrorExitsTwoAndWritesNothing) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-config-error", false);
  const fs::path out = corpus.parent_path() / "out";
  // An unknown key.
  const fs::path cfg = write_config(corpus, "run: {threds: 2}\n");
  std::string output;
  EXPECT_EQ(run_footfall("'" + cfg.string() + "'", &output), 2) << output;
  EXPECT_NE(output.find("run.threds"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out));
  // A missing input root (found after the text validated).
  const fs::path cfg2 = write_config(corpus);
  EXPECT_EQ(run_footfall("'" + cfg2.string() + "' --input '" + (corpus / "absent").string() + "'", &output), 2)
      << output;
  EXPECT_FALSE(fs::exists(out));
  // A target file that does not load.
  write_text(corpus.parent_path() / "broken.bvh", "HIERARCHY\nROOT {\n");
  write_text(cfg2, "inputs: {roots: [corpus]}\nretarget: {targets: [{file: broken.bvh}]}\noutputs: {dir: out}\n");
  EXPECT_EQ(run_footfall("'" + cfg2.string() + "'", &output), 2) << output;
  EXPECT_NE(output.find("retarget.targets[0].file"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(corpus.parent_path());
}

TEST(Run, AnIncrementalReRunSkipsUnchangedClipsAndRedoesChangedOnes) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-incremental", false);
  const fs::path cfg = write_config(corpus, "run: {incremental: true}\n");
  const fs::path out = corpus.parent_path() / "out";
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  const std::string summary1 = read_text(out / "summary.csv");
  // Damage one output: that clip must be redone, the other skipped.
  const fs::path victim = out / "good/07_12/uniform-80/root-scale/stats.json";
  ASSERT_TRUE(fs::exists(victim));
  write_text(victim, "{}");
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  json manifest = json::parse(read_text(out / "manifest.json"));
  std::map<std::string, std::string> status;
  for (const json& c : manifest["clips"]) status[c["id"]] = c["status"];
  EXPECT_EQ(status["good/07_12"], "converted");
  EXPECT_EQ(status["good/02_03"], "skipped (up to date)");
  EXPECT_EQ(read_text(out / "summary.csv"), summary1);
  EXPECT_NE(read_text(victim), "{}");
  fs::remove_all(corpus.parent_path());
}

// An incremental run reads a clip's statistics back from its clip.json only when that file
// has this footfall's schema_version; any other (or none, as before versioning) converts
// the clip again instead of misreading its rows.
TEST(Run, AnIncrementalReRunConvertsAgainAClipWhoseClipJsonHasAnotherSchemaVersion) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-incremental-schema", false);
  const fs::path cfg = write_config(corpus, "run: {incremental: true}\n");
  const fs::path out = corpus.parent_path() / "out";
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  const std::string summary1 = read_text(out / "summary.csv");
  const fs::path clip_json = out / "good/07_12/clip.json";
  json entry = json::parse(read_text(clip_json));
  ASSERT_EQ(entry["schema_version"], 2) << entry.dump(1);
  entry["schema_version"] = 0;
  write_text(clip_json, entry.dump(1) + "\n");
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  const json manifest = json::parse(read_text(out / "manifest.json"));
  std::map<std::string, std::string> status;
  for (const json& c : manifest["clips"]) status[c["id"]] = c["status"];
  EXPECT_EQ(status["good/07_12"], "converted");
  EXPECT_EQ(status["good/02_03"], "skipped (up to date)");
  EXPECT_EQ(json::parse(read_text(clip_json))["schema_version"], 2);
  EXPECT_EQ(read_text(out / "summary.csv"), summary1);
  fs::remove_all(corpus.parent_path());
}

// The manifest's clip entries by id.
std::map<std::string, json> clips_by_id(const fs::path& out) {
  const json manifest = json::parse(read_text(out / "manifest.json"));
  std::map<std::string, json> by_id;
  for (const json& c : manifest["clips"]) by_id[c["id"].get<std::string>()] = c;
  return by_id;
}

// Every file under root that is an artefact of a clip (not a folder, not a blocker).
std::vector<std::string> artefacts_under(const fs::path& root) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::exists(root, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name != "blocker") out.push_back(e.path().lexically_relative(root).generic_string());
  }
  return out;
}

// Files with values no motion file plausibly holds, or no frames: each fails at the
// number, path:line:col with the frame as the file counts it, before anything is written
// for it; the good clip beside them converts.
TEST(Run, AbsurdValuesAndEmptyClipsFailAtTheNumberAndLeaveNoArtefacts) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-absurd", false);
  const fs::path fixtures = test::source_dir() / "tests" / "data";
  fs::create_directories(corpus / "bad");
  for (const char* f : {"value_range_root_1e300.bvh", "value_range_offset_2e6.bvh", "value_range_motion_2e6.bvh",
                        "non_finite_offset_nan.bvh", "empty_zero_frames.bvh"}) {
    fs::copy_file(fixtures / "bvh" / "bad" / f, corpus / "bad" / f);
  }
  fs::copy_file(test::source_dir() / "data" / "cmu-asf-amc" / "02.asf", corpus / "bad" / "02.asf");
  fs::copy_file(fixtures / "asf_amc" / "02_root_1e300.amc", corpus / "bad" / "02_root_1e300.amc");
  const fs::path cfg = write_config(corpus);
  std::string output;
  EXPECT_EQ(run_footfall("'" + cfg.string() + "' --threads 2", &output), 1) << output;

  const fs::path out = corpus.parent_path() / "out";
  std::map<std::string, json> by_id = clips_by_id(out);
  struct Expected {
    const char* id;
    const char* file;
    const char* code;
    int line, column;
    const char* says;
  };
  for (const Expected& e :
       {Expected{"bad/value_range_root_1e300", "value_range_root_1e300.bvh", "value_range", 194, 1,
                 "frame 7, Hips Xposition is '1e300'"},
        Expected{"bad/value_range_offset_2e6", "value_range_offset_2e6.bvh", "value_range", 16, 20, "'LeftLeg'"},
        Expected{"bad/value_range_motion_2e6", "value_range_motion_2e6.bvh", "value_range", 190, 68, "frame 3, "},
        Expected{"bad/non_finite_offset_nan", "non_finite_offset_nan.bvh", "non_finite", 45, 21, "'RightLeg'"},
        Expected{"bad/empty_zero_frames", "empty_zero_frames.bvh", "empty_clip", 186, 9, "no frames"},
        Expected{"bad/02_root_1e300", "02_root_1e300.amc", "value_range", 185, 6, "frame 7, root Xposition"}}) {
    SCOPED_TRACE(e.id);
    ASSERT_EQ(by_id.count(e.id), 1u) << e.id;
    const json& c = by_id[e.id];
    EXPECT_EQ(c["status"], "failed") << c.dump(1);
    EXPECT_EQ(c["error"]["file"], (corpus / "bad" / e.file).string());
    EXPECT_EQ(c["error"]["code"], e.code) << c.dump(1);
    EXPECT_EQ(c["error"]["line"], e.line) << c.dump(1);
    EXPECT_EQ(c["error"]["column"], e.column) << c.dump(1);
    EXPECT_NE(c["error"]["message"].get<std::string>().find(e.says), std::string::npos) << c.dump(1);
    EXPECT_NE(output.find(c["error"]["formatted"].get<std::string>()), std::string::npos) << output;
    EXPECT_TRUE(c.value("outputs", json::array()).empty()) << c.dump(1);
    EXPECT_EQ(artefacts_under(out / e.id), std::vector<std::string>{}) << "a failed clip left outputs";
  }
  for (const char* id : {"good/07_12", "good/02_03"}) {
    EXPECT_EQ(by_id[id]["status"], "converted") << by_id[id].dump(1);
    EXPECT_EQ(artefacts_under(out / id).size(), 17u);  // 2 targets x 2 methods x 4, and clip.json
  }
  fs::remove_all(corpus.parent_path());
}

// A failure discovered after other targets of the clip wrote their files (here: one output
// path is taken by a folder) fails the clip and takes every file of it away.
TEST(Run, AClipThatFailsLateLeavesNoArtefactsOfAnyTarget) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-late-failure", false);
  const fs::path cfg = write_config(corpus);
  const fs::path out = corpus.parent_path() / "out";
  write_text(out / "good/07_12/aug-0/limb-vector-robust/stats.json/blocker", "not a stats file");
  std::string output;
  EXPECT_EQ(run_footfall("'" + cfg.string() + "' --threads 2", &output), 1) << output;
  std::map<std::string, json> by_id = clips_by_id(out);
  EXPECT_EQ(by_id["good/07_12"]["status"], "failed") << by_id["good/07_12"].dump(1);
  EXPECT_EQ(by_id["good/07_12"]["error"]["file"].get<std::string>().find((out / "good/07_12").string()), 0u)
      << by_id["good/07_12"].dump(1);
  EXPECT_EQ(artefacts_under(out / "good/07_12"), std::vector<std::string>{});
  EXPECT_TRUE(by_id["good/07_12"].value("outputs", json::array()).empty()) << by_id["good/07_12"].dump(1);
  EXPECT_TRUE(fs::exists(out / "good/07_12/aug-0/limb-vector-robust/stats.json/blocker"));  // not ours
  EXPECT_EQ(by_id["good/02_03"]["status"], "converted");
  EXPECT_EQ(artefacts_under(out / "good/02_03").size(), 17u);
  fs::remove_all(corpus.parent_path());
}

// Outputs of an earlier run describe other input: a clip that now fails loses them.
TEST(Run, AClipThatNowFailsLosesTheArtefactsOfAnEarlierRun) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-now-fails", false);
  const fs::path cfg = write_config(corpus);
  const fs::path out = corpus.parent_path() / "out";
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  ASSERT_EQ(artefacts_under(out / "good/07_12").size(), 17u);
  fs::copy_file(test::source_dir() / "tests/data/bvh/bad/value_range_root_1e300.bvh", corpus / "good/07_12.bvh",
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(run_footfall("'" + cfg.string() + "'", &output), 1) << output;
  EXPECT_NE(output.find((corpus / "good/07_12.bvh").string() + ":194:1: error: frame 7,"), std::string::npos)
      << output;
  EXPECT_EQ(artefacts_under(out / "good/07_12"), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(out / "good/07_12"));
  EXPECT_EQ(artefacts_under(out / "good/02_03").size(), 17u);
  fs::remove_all(corpus.parent_path());
}

// Positions of a tensor, read by OpenImageIO's Python binding, against forward
// kinematics of the retargeted BVH read back by Footfall's BVH reader.
TEST(Run, TensorJointPositionsMatchForwardKinematicsOfTheRetargetedBvh) {
  REQUIRE_FOOTFALL_EXE();
  if (::access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "/usr/bin/python3 is absent";
  const fs::path corpus = make_corpus("run-tensor", false);
  const fs::path cfg = write_config(corpus, "", "per-clip");
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  // The clip's one tensor file; OpenImageIO reads the item's part by its name.
  const fs::path clip_dir = corpus.parent_path() / "out/good/07_12";
  const fs::path dir = clip_dir / "aug-0/limb-vector-robust";
  int code = -1;
  const std::string dump = test::run_command("/usr/bin/python3 '" +
                                           (test::source_dir() / "tests/io/exr/read_tensor_oiio.py").string() +
                                           "' '" + (clip_dir / "motion.exr").string() + "' aug-0/limb-vector-robust",
                                       &code);
  if (code == 77) GTEST_SKIP() << "/usr/bin/python3 lacks OpenImageIO (Debian python3-openimageio)";
  ASSERT_EQ(code, 0) << dump;

  auto raw = io::read_bvh((dir / "retargeted.bvh").string());
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  core::BuildOptions build;
  build.translation_convention = core::TranslationConvention::AddToOffset;
  auto clip = core::build_clip(*raw, build);
  ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
  const core::GlobalPoses fk = core::forward_kinematics(clip->skeleton, clip->motion);

  std::istringstream in(dump);
  std::string line;
  int compared = 0, frames = 0, joints = 0;
  std::vector<std::string> names;
  double worst = 0.0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "size") ls >> frames >> joints;
    if (tag == "joints") {
      for (std::string n; ls >> n;) names.push_back(n);
    }
    if (tag != "pos") continue;
    int f = 0, j = 0;
    double x = 0, y = 0, z = 0;
    ls >> f >> j >> x >> y >> z;
    ASSERT_LT(j, fk.num_joints);
    ASSERT_LT(f, fk.num_frames);
    worst = std::max(worst, (fk.position(f, j) - Eigen::Vector3d(x, y, z)).norm());
    ++compared;
  }
  ASSERT_EQ(frames, fk.num_frames);
  ASSERT_EQ(joints, fk.num_joints);
  for (int j = 0; j < fk.num_joints; ++j) {
    const core::Joint& joint = clip->skeleton.joints[static_cast<size_t>(j)];
    if (!joint.end_site) {
      EXPECT_EQ(names[static_cast<size_t>(j)], joint.name);
    }
  }
  EXPECT_EQ(compared, frames * joints);
  EXPECT_LT(worst, 1e-5) << "largest distance between tensor and BVH joint positions, metres";
  std::printf("tensor vs FK of the retargeted BVH: %d positions, largest distance %.3g m\n", compared, worst);
  fs::remove_all(corpus.parent_path());
}

TEST(Run, ExrheaderListsTheChannelsAndAttributesOfAnOutputTensor) {
  REQUIRE_FOOTFALL_EXE();
  if (::access("/usr/bin/exrheader", X_OK) != 0) GTEST_SKIP() << "exrheader is absent (Debian package openexr)";
  const fs::path corpus = make_corpus("run-exrheader", false);
  const fs::path cfg = write_config(corpus);
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  const fs::path tensor = corpus.parent_path() / "out/good/02_03/uniform-80/limb-vector-robust/motion.exr";
  int code = -1;
  const std::string header = test::run_command("/usr/bin/exrheader '" + tensor.string() + "' 2>&1", &code);
  ASSERT_EQ(code, 0) << header;
  for (const char* needle :
       {"pos.x, 32-bit floating-point", "rot.w, 32-bit floating-point", "contact.left, 32-bit floating-point",
        "distorted, 32-bit floating-point", "reachable.right, 32-bit floating-point",
        "footfall:jointNames (type stringvector)", "footfall:parents (type floatvector)",
        "footfall:units (type string): \"m\"", "footfall:upAxis (type string): \"Y\"",
        "footfall:fps (type double): 30", "footfall:source (type string): \"good/02_03.amc\"",
        "footfall:sourceSha256 (type string)", "footfall:target (type string): \"preset uniform-80: uniform=0.8\"",
        "footfall:method (type string): \"limb-vector-robust\"", "footfall:footfallVersion",
        "footfall:channelOrder", "compression (type compression): zip"}) {
    EXPECT_NE(header.find(needle), std::string::npos) << "missing: " << needle << "\n" << header;
  }
  // Footfall's own reader agrees on the scale recorded.
  auto t = io::read_motion_tensor(tensor.string());
  ASSERT_TRUE(t.ok()) << core::format_error(t.error());
  EXPECT_NEAR(t->scale, 0.8, 1e-9);
  EXPECT_EQ(t->string_attributes["targetName"], "uniform-80");
  fs::remove_all(corpus.parent_path());
}

// ---------------------------------------------------------------------------------------
// The file system: what a run reads, what it writes, what it leaves behind.

// A quick config: one target (two with extra_target), one method, stats and BVH only.
fs::path write_quick_config(const fs::path& corpus, const std::string& roots, const std::string& out,
                            bool extra_target = false, const std::string& extra = "") {
  const fs::path cfg = corpus.parent_path() / "quick.yaml";
  write_text(cfg, "version: 1\n"
                  "inputs: {roots: [" + roots + "]}\n"
                  "normalise: {resample_fps: 30}\n"
                  "retarget:\n"
                  "  targets: [{preset: uniform-80}" + std::string(extra_target ? ", {preset: long-legs}" : "") + "]\n"
                  "  methods: [root-scale]\n"
                  "outputs: {dir: '" + out + "', artefacts: [stats, bvh], layout: per-item}\n" + extra);
  return cfg;
}

std::vector<std::string> manifest_ids(const fs::path& out) {
  std::vector<std::string> ids;
  const json manifest = json::parse(read_text(out / "manifest.json"));
  for (const json& c : manifest["clips"]) ids.push_back(c["id"]);
  return ids;
}

TEST(Run, ARunThatMatchesNoClipExitsTwoNamingRootsAndGlobsAndWritesNothing) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-no-clip", false);
  const fs::path out = corpus.parent_path() / "out";
  const fs::path cfg = write_quick_config(corpus, "corpus", "out");
  std::string output;
  const fs::path empty = corpus.parent_path() / "empty";
  fs::create_directories(empty);
  EXPECT_EQ(run_footfall("'" + cfg.string() + "' --input '" + empty.string() + "'", &output), 2) << output;
  EXPECT_NE(output.find("no input file matched"), std::string::npos) << output;
  EXPECT_NE(output.find(empty.string()), std::string::npos) << output;
  EXPECT_NE(output.find("**/*.bvh"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(corpus.parent_path());
}

// The re-run of one clip merges into the manifest: the corpus files come out as the full
// run wrote them (one clip failed, so failures are restored too), never emptied.
TEST(Run, AnOnlyReRunMergesIntoTheCorpusFilesAndAnOnlyOutsideTheCorpusExitsTwo) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-only", true);
  const fs::path cfg = write_quick_config(corpus, "corpus", "out");
  const fs::path out = corpus.parent_path() / "out";
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 1) << output;
  const std::string manifest = read_text(out / "manifest.json"), summary = read_text(out / "summary.csv"),
                    report = read_text(out / "report.md");
  ASSERT_EQ(manifest_ids(out).size(), 5u);

  EXPECT_EQ(run_footfall("'" + cfg.string() + "' --only '" + (corpus / "good" / "07_12.bvh").string() + "'", &output), 0)
      << output;
  EXPECT_EQ(read_text(out / "manifest.json"), manifest);
  EXPECT_EQ(read_text(out / "summary.csv"), summary);
  EXPECT_EQ(read_text(out / "report.md"), report);
  // The failed clip's own re-run: exit 1, and still the same corpus files.
  EXPECT_EQ(run_footfall("'" + cfg.string() + "' --only '" + (corpus / "bad" / "nan.bvh").string() + "'", &output), 1)
      << output;
  EXPECT_EQ(read_text(out / "manifest.json"), manifest);
  EXPECT_EQ(read_text(out / "report.md"), report);

  // Files that are not clips of the corpus: usage errors, nothing rewritten.
  write_text(corpus.parent_path() / "stray.bvh", read_text(corpus / "good" / "07_12.bvh"));
  write_text(corpus / "good" / "notes.txt", "not a clip");
  for (const fs::path& stray : {corpus.parent_path() / "stray.bvh", corpus / "good" / "notes.txt"}) {
    EXPECT_EQ(run_footfall("'" + cfg.string() + "' --only '" + stray.string() + "'", &output), 2) << output;
    EXPECT_NE(output.find("--only"), std::string::npos) << output;
    EXPECT_EQ(read_text(out / "manifest.json"), manifest);
    EXPECT_EQ(read_text(out / "summary.csv"), summary);
  }

  // Into a folder with no manifest: the clip's outputs, no corpus files.
  EXPECT_EQ(run_footfall("'" + cfg.string() + "' --only '" + (corpus / "good" / "07_12.bvh").string() + "' --out '" +
                             (out / "rerun").string() + "'",
                         &output),
            0)
      << output;
  EXPECT_TRUE(fs::exists(out / "rerun" / "good" / "07_12" / "clip.json"));
  EXPECT_FALSE(fs::exists(out / "rerun" / "manifest.json"));
  EXPECT_FALSE(fs::exists(out / "rerun" / "summary.csv"));
  EXPECT_NE(output.find("not written"), std::string::npos) << output;
  fs::remove_all(corpus.parent_path());
}

// Every regular file under OUT, relative to it.
std::set<std::string> files_under(const fs::path& out) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (e.is_regular_file()) files.insert(e.path().lexically_relative(out).generic_string());
  }
  return files;
}

// What the manifest lists, plus the corpus files themselves.
std::set<std::string> manifest_files(const fs::path& out) {
  std::set<std::string> files{"manifest.json", "summary.csv", "report.md", "run-log.json"};
  const json manifest = json::parse(read_text(out / "manifest.json"));
  for (const json& c : manifest["clips"]) {
    if (c["status"] == "converted" || c["status"] == "skipped (up to date)")
      files.insert(c["id"].get<std::string>() + "/clip.json");
    for (const json& o : c.value("outputs", json::array())) files.insert(o["path"].get<std::string>());
  }
  for (const json& o : manifest.value("stale", json::array())) files.insert(o["path"].get<std::string>());
  return files;
}

TEST(Run, AFullRunRemovesWhatTheManifestNoLongerListsButNeverAUsersFile) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-stale", false);
  const fs::path out = corpus.parent_path() / "out";
  std::string output;
  ASSERT_EQ(run_footfall("'" + write_quick_config(corpus, "corpus", "out", true).string() + "'", &output), 0) << output;
  ASSERT_TRUE(fs::exists(out / "good/07_12/long-legs/root-scale/retargeted.bvh"));
  write_text(out / "notes.txt", "mine");
  write_text(out / "good/07_12/long-legs/root-scale/mine.txt", "mine too");

  const auto footfalls_files = [&] {
    std::set<std::string> on_disk = files_under(out);
    on_disk.erase("notes.txt");
    on_disk.erase("good/07_12/long-legs/root-scale/mine.txt");
    return on_disk;
  };
  // The target dropped, with --keep-stale: everything stays, listed as stale.
  const fs::path one = write_quick_config(corpus, "corpus", "out", false);
  ASSERT_EQ(run_footfall("'" + one.string() + "' --keep-stale", &output), 0) << output;
  EXPECT_TRUE(fs::exists(out / "good/02_03/long-legs/root-scale/stats.json"));
  EXPECT_EQ(json::parse(read_text(out / "manifest.json"))["stale"].size(), 4u);
  EXPECT_EQ(footfalls_files(), manifest_files(out)) << "the manifest is the truth about the tree";
  // Without: the dropped target's outputs and emptied folders go; the user's files stay.
  ASSERT_EQ(run_footfall("'" + one.string() + "'", &output), 0) << output;
  EXPECT_NE(output.find("removed 4 stale outputs"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out / "good/02_03/long-legs"));
  EXPECT_FALSE(fs::exists(out / "good/07_12/long-legs/root-scale/retargeted.bvh"));
  EXPECT_TRUE(fs::exists(out / "good/07_12/long-legs/root-scale/mine.txt"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_FALSE(json::parse(read_text(out / "manifest.json")).contains("stale"));
  EXPECT_EQ(footfalls_files(), manifest_files(out)) << "the manifest is the truth about the tree";

  // A dropped artefact and a removed input go the same way.
  fs::remove(corpus / "good" / "02_03.amc");
  const std::string bvh_only = read_text(one);
  write_text(one, bvh_only.substr(0, bvh_only.find("artefacts")) + "artefacts: [bvh]}\n");
  ASSERT_EQ(run_footfall("'" + one.string() + "'", &output), 0) << output;
  EXPECT_EQ(footfalls_files(), manifest_files(out));
  EXPECT_FALSE(fs::exists(out / "good/02_03"));
  fs::remove_all(corpus.parent_path());
}

TEST(Run, TemporaryFilesOfAKilledRunAreRemovedByTheNextRun) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-tmp", false);
  const fs::path out = corpus.parent_path() / "out";
  const fs::path cfg = write_quick_config(corpus, "corpus", "out");
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  // What kill -9 leaves: temporary files beside outputs.
  write_text(out / "good/07_12/uniform-80/root-scale/retargeted.bvh.tmp-42", "half");
  write_text(out / "good/new/uniform-80/root-scale/motion.exr.tmp-123456", "half");
  write_text(out / "summary.csv.tmp-7", "half");
  write_text(out / "backup.tmp-3", "a user's file");
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  EXPECT_FALSE(fs::exists(out / "good/07_12/uniform-80/root-scale/retargeted.bvh.tmp-42"));
  EXPECT_FALSE(fs::exists(out / "good/new/uniform-80/root-scale/motion.exr.tmp-123456"));
  EXPECT_FALSE(fs::exists(out / "summary.csv.tmp-7"));
  EXPECT_TRUE(fs::exists(out / "backup.tmp-3"));
  fs::remove_all(corpus.parent_path());
}

TEST(Run, AnOutputFolderInsideAnInputRootIsNeverReadBack) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-out-in-root", false);
  const fs::path cfg = write_quick_config(corpus, "corpus", "corpus/out");
  std::string output;
  for (int run = 0; run < 3; ++run) {
    ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
    EXPECT_EQ(manifest_ids(corpus / "out"), (std::vector<std::string>{"good/02_03", "good/07_12"})) << "run " << run;
  }
  fs::remove_all(corpus.parent_path());
}

// Roots a/data (16_05, 16_05~2) and b/data (16_05): three clips, three ids, so an
// incremental re-run finds all three up to date (two shared an id and overwrote each other).
TEST(Run, ClipsWithClashingNamesAreAllUpToDateOnAnIncrementalReRun) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path base = test::temp_dir("run-clash");
  const fs::path clip = test::source_dir() / "data" / "cmu-bvh" / "07_12.bvh";
  fs::create_directories(base / "a" / "data");
  fs::create_directories(base / "b" / "data");
  fs::copy_file(clip, base / "a" / "data" / "16_05.bvh");
  fs::copy_file(clip, base / "a" / "data" / "16_05~2.bvh");
  fs::copy_file(clip, base / "b" / "data" / "16_05.bvh");
  const fs::path cfg = write_quick_config(base / "x", "a/data, b/data", "out", false, "run: {incremental: true}\n");
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  EXPECT_EQ(manifest_ids(base / "out"), (std::vector<std::string>{"a/data/16_05", "a/data/16_05~2", "b/data/16_05"}));
  ASSERT_EQ(run_footfall("'" + cfg.string() + "'", &output), 0) << output;
  EXPECT_NE(output.find("3 clips: 0 converted, 3 up to date"), std::string::npos) << output;
  fs::remove_all(base);
}

// The per-clip layout holds what the per-item layout writes, item for item: each tensor
// part reads back equal to the item's own file (every value and attribute), each stats
// record is the item's stats.json, each trajectory part is there by name, and the BVH files
// are the same. Three files per clip (and clip.json) hold every target x method.
TEST(Run, PerClipFilesHoldEveryTargetAndMethodAsThePerItemFilesDo) {
  REQUIRE_FOOTFALL_EXE();
  const fs::path corpus = make_corpus("run-per-clip", false);
  const fs::path cfg_item = write_config(corpus, "", "per-item");
  std::string output;
  ASSERT_EQ(run_footfall("'" + cfg_item.string() + "' --threads 2", &output), 0) << output;
  const fs::path item = corpus.parent_path() / "out-item";
  fs::rename(corpus.parent_path() / "out", item);
  const fs::path cfg_clip = write_config(corpus, "", "per-clip");
  ASSERT_EQ(run_footfall("'" + cfg_clip.string() + "' --threads 2", &output), 0) << output;
  const fs::path out = corpus.parent_path() / "out";

  const std::vector<std::string> names{"uniform-80/root-scale", "uniform-80/limb-vector-robust", "aug-0/root-scale",
                                       "aug-0/limb-vector-robust"};
  for (const char* id : {"good/07_12", "good/02_03"}) {
    const fs::path clip = out / id;
    std::vector<std::string> files = artefacts_under(clip);
    std::sort(files.begin(), files.end());
    std::vector<std::string> expected{"clip.json", "motion.exr", "stats.json", "trajectory.exr"};
    for (const std::string& n : names) expected.push_back(n + "/retargeted.bvh");
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(files, expected) << id;

    auto listed = io::list_motion_tensors((clip / "motion.exr").string());
    ASSERT_TRUE(listed.ok()) << core::format_error(listed.error());
    EXPECT_EQ(*listed, names);
    auto parts = io::list_exr_parts((clip / "trajectory.exr").string());
    ASSERT_TRUE(parts.ok()) << core::format_error(parts.error());
    EXPECT_EQ(*parts, names);
    const json records = json::parse(read_text(clip / "stats.json"));
    ASSERT_EQ(records["records"].size(), names.size());
    for (size_t i = 0; i < names.size(); ++i) {
      const fs::path dir = item / id / names[i];
      auto whole = io::read_motion_tensor((dir / "motion.exr").string());
      auto part = io::read_motion_tensor((clip / "motion.exr").string(), names[i]);
      ASSERT_TRUE(whole.ok() && part.ok()) << names[i];
      EXPECT_EQ(part->num_frames, whole->num_frames);
      EXPECT_EQ(part->joint_names, whole->joint_names);
      EXPECT_EQ(part->parents, whole->parents);
      EXPECT_TRUE(part->rotations == whole->rotations) << names[i];
      EXPECT_TRUE(part->positions == whole->positions) << names[i];
      EXPECT_EQ(part->frame_channel_names, whole->frame_channel_names);
      EXPECT_TRUE(part->frame_channels == whole->frame_channels) << names[i];
      EXPECT_EQ(part->fps, whole->fps);
      EXPECT_EQ(part->scale, whole->scale);
      // Same attributes but the config fingerprint (the configs differ in the layout).
      auto a = part->string_attributes, b = whole->string_attributes;
      EXPECT_NE(a.at("configFingerprint"), b.at("configFingerprint"));
      a.erase("configFingerprint");
      b.erase("configFingerprint");
      EXPECT_EQ(a, b) << names[i];
      json record = json::parse(read_text(dir / "stats.json"));
      record.erase("schema_version");
      EXPECT_EQ(records["records"][i], record) << names[i];
      EXPECT_EQ(read_text(clip / names[i] / "retargeted.bvh"), read_text(dir / "retargeted.bvh")) << names[i];
    }
  }
  fs::remove_all(corpus.parent_path());
}

}  // namespace
}  // namespace footfall::pipeline
