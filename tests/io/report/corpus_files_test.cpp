// The corpus files: clip.json written and read back (the incremental run's only source of
// its statistics), manifest.json, summary.csv and report.md from the same records.
#include "io/report/corpus_files.h"

#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/report/stats_json.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

using json = nlohmann::json;
constexpr auto kCopy = core::RetargetMethod::Copy;
constexpr auto kLimb = core::RetargetMethod::LimbVector;
constexpr auto kRobust = core::GroundMatch::Robust;

core::RetargetStats row(const std::string& clip, const std::string& target, core::RetargetMethod method,
                        std::optional<core::GroundMatch> ground, int distorted) {
  core::RetargetStats s;
  s.subject = {clip, clip + ".bvh", "ff00", target, "preset " + target};
  s.method = method;
  s.ground_match = ground;
  s.scale = 0.8000000000000002;
  s.ground_delta_m = -0.0018647960707082285;
  s.unreachable_frames = 1;
  s.retarget.num_frames = 100;
  s.retarget.distorted = {distorted, distorted / 100.0};
  s.retarget.sliding = {distorted, distorted / 100.0};
  s.retarget.sliding_m_s.max = 0.123456789;
  s.retarget.published.phys_err_mm = 18.192745232536794;
  s.source.num_frames = 100;
  return s;
}

ClipEntry entry() {
  ClipEntry e;
  e.id = "good/02_03";
  e.input = "good/02_03.amc";
  e.root = "corpus";
  e.status = "converted";
  ClipFacts& f = e.facts.emplace();
  f.sha256 = "aa";
  f.bytes = 202212;
  f.skeleton = FileHash{"corpus/good/02.asf", "bb"};
  f.config_fingerprint = "56ae334d013078eb";
  f.frames = 262;
  f.fps = 120.00048000192001;
  f.declared_frames = 264;
  f.converter_frames_trimmed = 2;
  f.frame_rate_source = "header";
  f.unit_m = 0.0254;
  f.unit = "inch";
  f.up_axis = "y";
  f.floor_height_m = -0.018732077210254244;
  f.ground_height_m = 0.0;
  e.outputs = {{"good/02_03/uniform-80/copy/stats.json", "cc", 3353}};
  e.rows = {row("good/02_03", "uniform-80", kCopy, std::nullopt, 4), row("good/02_03", "uniform-80", kLimb, kRobust, 0)};
  return e;
}

// A clip that failed at parse: no facts, a stage and an error.
ClipEntry failed_entry() {
  ClipEntry bad;
  bad.id = "bad/nan";
  bad.input = "bad/nan.bvh";
  bad.root = "corpus";
  bad.status = "failed";
  bad.stage = "parse";
  bad.error = core::make_error(core::ErrorCode::NonFinite, "corpus/bad/nan.bvh", 189, 29, "frame 2 holds a non-finite value");
  return bad;
}

TEST(ClipEntryJson, ReadsBackWhatItWroteWithTheRowsAsStatsRecords) {
  const ClipEntry e = entry();
  const std::string text = format_clip_entry_json(e);
  const json j = json::parse(text);
  EXPECT_EQ(j["schema_version"], kSchemaVersion);
  EXPECT_EQ(j["skeleton"], json({{"path", "corpus/good/02.asf"}, {"sha256", "bb"}}));
  EXPECT_EQ(j["frames"], 262);
  EXPECT_FALSE(j.contains("error"));
  ASSERT_EQ(j["rows"].size(), 2u);
  // A row is the stats.json record without its schema_version.
  json record = json::parse(format_stats_json(e.rows[1]));
  record.erase("schema_version");
  EXPECT_EQ(j["rows"][1], record);

  auto back = parse_clip_entry_json(text, "clip.json");
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  EXPECT_EQ(format_clip_entry_json(*back), text);
  ASSERT_TRUE(back->facts && back->facts->skeleton);
  EXPECT_EQ(back->facts->fps, 120.00048000192001);
  EXPECT_EQ(back->rows[1].scale, 0.8000000000000002);
  EXPECT_FALSE(back->rows[0].ground_match.has_value());
  EXPECT_EQ(back->rows[1].ground_match, core::GroundMatch::Robust);
}

TEST(ClipEntryJson, AnEntryWithoutASkeletonHasNoSkeletonKey) {
  ClipEntry e = entry();
  e.facts->skeleton.reset();
  const std::string text = format_clip_entry_json(e);
  EXPECT_FALSE(json::parse(text).contains("skeleton"));
  auto back = parse_clip_entry_json(text, "clip.json");
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  EXPECT_FALSE(back->facts->skeleton.has_value());
}

TEST(ClipEntryJson, ADamagedRowFailsTheWholeEntry) {
  json j = json::parse(format_clip_entry_json(entry()));
  j["rows"][1]["retarget"]["flags"].erase("drift");
  auto r = parse_clip_entry_json(j.dump(), "out/x/clip.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "out/x/clip.json");
  EXPECT_NE(r.error().message.find("'rows[1].retarget.flags.drift': missing"), std::string::npos)
      << r.error().message;
  auto cut = parse_clip_entry_json(format_clip_entry_json(entry()).substr(0, 200), "out/x/clip.json");
  EXPECT_FALSE(cut.ok());
}

// A clip.json of the unversioned schema (rows of 17 summary fields) is refused, so an
// incremental run converts its clip again instead of reading the rows wrongly.
TEST(ClipEntryJson, RefusesTheUnversionedSchemaOfEarlierRuns) {
  const auto path = test::source_dir() / "tests" / "data" / "report" / "v0" / "clip.json";
  auto r = parse_clip_entry_json(test::read_text(path), path.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("'schema_version': missing"), std::string::npos) << r.error().message;
}

TEST(ManifestJson, ListsClipsWithoutRowsAndFailedOnesWithStageAndError) {
  CorpusManifest m;
  m.footfall_version = "0.4.0";
  m.config = "run.yaml";
  m.config_fingerprint = "56ae";
  m.targets = {{"uniform-80", "preset uniform-80"}};
  m.methods = {"copy", "limb-vector-robust"};
  m.counts = {2, 1, 0, 1, 0, 2};
  m.clips.push_back(entry());
  m.clips.push_back(failed_entry());
  const json j = json::parse(format_manifest_json(m));
  EXPECT_EQ(j["schema_version"], kSchemaVersion);
  EXPECT_EQ(j["methods"], json({"copy", "limb-vector-robust"}));
  EXPECT_EQ(j["counts"], json({{"clips", 2}, {"converted", 1}, {"skipped", 0}, {"failed", 1}, {"not_run", 0}, {"outputs", 2}}));
  EXPECT_EQ(j["timings"], "run-log.json");
  ASSERT_EQ(j["clips"].size(), 2u);
  EXPECT_FALSE(j["clips"][0].contains("rows"));
  EXPECT_FALSE(j["clips"][0].contains("error"));
  EXPECT_EQ(j["clips"][0]["sha256"], "aa");
  const json& b = j["clips"][1];
  EXPECT_FALSE(b.contains("sha256"));  // never loaded
  EXPECT_EQ(b["stage"], "parse");
  EXPECT_EQ(b["error"]["code"], "non_finite");
  EXPECT_EQ(b["error"]["line"], 189);
  EXPECT_EQ(b["error"]["column"], 29);
  EXPECT_EQ(b["error"]["formatted"],
            "corpus/bad/nan.bvh:189:29: error: frame 2 holds a non-finite value [non_finite]");
}

TEST(ManifestJson, ReadsBackWhatItWroteWithFailuresAndStaleFiles) {
  CorpusManifest m;
  m.footfall_version = "0.4.0";
  m.config = "run.yaml";
  m.config_fingerprint = "56ae";
  m.targets = {{"uniform-80", "preset uniform-80: uniform=0.8"}};
  m.methods = {"copy"};
  m.counts = {2, 1, 0, 1, 0, 2};
  ClipEntry good = entry();
  good.rows.clear();
  m.clips.push_back(good);
  m.clips.push_back(failed_entry());
  m.stale = {{"old/uniform-80/copy/stats.json", "dd", "old"}};
  const std::string text = format_manifest_json(m);
  EXPECT_EQ(json::parse(text)["stale"][0]["clip"], "old");
  auto back = parse_manifest_json(text, "manifest.json");
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  EXPECT_EQ(format_manifest_json(*back), text);
  ASSERT_EQ(back->clips.size(), 2u);
  ASSERT_TRUE(back->clips[1].error.has_value());
  EXPECT_EQ(back->clips[1].error->code, core::ErrorCode::NonFinite);
  EXPECT_EQ(back->clips[1].error->line, 189);
  EXPECT_EQ(back->clips[1].stage, "parse");
  EXPECT_FALSE(back->clips[0].error.has_value());

  m.stale.clear();
  EXPECT_FALSE(json::parse(format_manifest_json(m)).contains("stale"));
  json j = json::parse(text);
  j["clips"][1]["error"]["code"] = "no_such_code";
  auto refused = parse_manifest_json(j.dump(), "manifest.json");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("'clips[1].error.code'"), std::string::npos) << refused.error().message;
}

TEST(ManifestJson, AShardsManifestRecordsItsPlaceAndReadsItBack) {
  CorpusManifest m;
  m.footfall_version = "0.4.0";
  m.config = "run.yaml";
  m.config_fingerprint = "56ae";
  m.clips.push_back(entry());
  const std::string whole = format_manifest_json(m);
  EXPECT_FALSE(json::parse(whole).contains("shard"));  // a single run's manifest is as before
  ASSERT_TRUE(parse_manifest_json(whole, "manifest.json").ok());
  EXPECT_FALSE(parse_manifest_json(whole, "manifest.json")->shard.has_value());

  m.shard = ShardInfo{2, 4, "frames", 9, "ee", "configs/run.yaml", {"data/a", "data/b"}};
  const std::string text = format_manifest_json(m);
  EXPECT_EQ(json::parse(text)["shard"],
            json({{"index", 2}, {"count", 4}, {"balance", "frames"}, {"corpus_clips", 9}, {"corpus_sha256", "ee"},
                  {"rerun_config", "configs/run.yaml"}, {"rerun_inputs", {"data/a", "data/b"}}}));
  auto back = parse_manifest_json(text, "manifest.json");
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  ASSERT_TRUE(back->shard.has_value());
  EXPECT_EQ(back->shard->index, 2);
  EXPECT_EQ(back->shard->rerun_inputs, (std::vector<std::string>{"data/a", "data/b"}));
  EXPECT_EQ(format_manifest_json(*back), text);

  json j = json::parse(text);
  j["shard"].erase("count");
  auto refused = parse_manifest_json(j.dump(), "manifest.json");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("'shard.count'"), std::string::npos) << refused.error().message;
}

TEST(SummaryCsv, ReadsBackWhatItPrints) {
  const std::vector<core::RetargetStats> rows = {row("a", "uniform-80", kLimb, core::GroundMatch::Paper, 1),
                                                 row("a", "uniform-80", kCopy, std::nullopt, 2),
                                                 row("b,\"q\"", "x", core::RetargetMethod::RootScale, std::nullopt, 3)};
  const std::string csv = format_summary_csv(rows);
  auto back = parse_summary_csv(csv);
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->size(), 3u);
  EXPECT_EQ(format_summary_csv(*back), csv);
  EXPECT_EQ((*back)[0].method, kCopy);
  EXPECT_FALSE((*back)[0].ground_match.has_value());
  EXPECT_EQ((*back)[1].ground_match, core::GroundMatch::Paper);
  EXPECT_EQ((*back)[2].subject.clip, "b,\"q\"");
  EXPECT_FALSE(parse_summary_csv(csv.substr(0, csv.size() - 1)).has_value());  // no final newline
  std::string other = csv;
  other.replace(other.find("a,uniform-80,copy,"), 18, "a,uniform-80,copy-paper,");
  EXPECT_FALSE(parse_summary_csv(other).has_value());  // copy has no ground match
  EXPECT_FALSE(parse_summary_csv("clip,target\n").has_value());
}

TEST(SummaryCsv, OneLinePerRecordSortedByClipTargetAndMethodLabel) {
  const std::vector<core::RetargetStats> rows = {
      row("b", "uniform-80", kLimb, kRobust, 0), row("b", "aug", kCopy, std::nullopt, 7),
      row("a", "uniform-80", kLimb, core::GroundMatch::Paper, 1), row("a", "uniform-80", kCopy, std::nullopt, 2),
      row("a,c", "x", core::RetargetMethod::RootScale, std::nullopt, 3)};
  const std::string csv = format_summary_csv(rows);
  std::istringstream in(csv);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 6u) << csv;
  EXPECT_EQ(lines[0].substr(0, 40), "clip,target,method,frames,scale,ground_d");
  EXPECT_EQ(lines[1].substr(0, lines[1].find(',', 14)), "a,uniform-80,copy");
  EXPECT_EQ(lines[2].substr(0, lines[2].find(',', 14)), "a,uniform-80,limb-vector-paper");
  EXPECT_EQ(lines[3].substr(0, 12), "\"a,c\",x,root");
  EXPECT_EQ(lines[4].substr(0, 10), "b,aug,copy");
  EXPECT_EQ(lines[1],
            "a,uniform-80,copy,100,0.8,-0.0018648,1,0,0,0,0,2,0.02,0,0,2,0.02,0,0,0.123457,0,0,18.1927");
}

TEST(ReportMd, AggregatesEachClipsMethodsAndQuotesTheReRunCommands) {
  CorpusReport r;
  r.config_path = "run.yaml";
  r.config_fingerprint = "56ae";
  r.targets = 2;
  r.methods = 1;
  r.counts = {3, 1, 0, 1, 1, 2};
  r.rows = {row("a", "y", kCopy, std::nullopt, 3), row("a", "x", kCopy, std::nullopt, 1)};
  r.failures.push_back({"bad/nan", "bad/nan.bvh", "/c/bad/nan.bvh", "parse",
                        core::make_error(core::ErrorCode::NonFinite, "/c/bad/nan.bvh", 9, 2, "non-finite")});
  r.failures.push_back({"z", "z.bvh", "/c/it's.bvh", "scan", std::nullopt});
  r.rerun_config = "my run.yaml";
  r.rerun_inputs = {"/c"};
  r.rerun_out = "out/rerun";
  const std::string md = format_report_md(r);
  EXPECT_NE(md.find("Clips: 3 scanned, 1 converted, 0 up to date, 1 failed, 1 not run."), std::string::npos) << md;
  EXPECT_NE(md.find("| a | copy | 200 | 0 (0.0 %) | 0 (0.0 %) | 4 (2.0 %) | 0 (0.0 %) | 4 (2.0 %) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("- **bad/nan** (bad/nan.bvh), stage `parse`: `/c/bad/nan.bvh:9:2: error: non-finite "
                    "[non_finite]`\n  re-run: `footfall run 'my run.yaml' --input /c --only /c/bad/nan.bvh "
                    "--out out/rerun`"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("stage `scan`: not run (fail-fast)\n  re-run: `footfall run 'my run.yaml' --input /c --only "
                    "'/c/it'\\''s.bvh' --out out/rerun`"),
            std::string::npos)
      << md;
  r.failures.clear();
  EXPECT_NE(format_report_md(r).find("## Failures\n\nNone.\n"), std::string::npos);
}

}  // namespace
}  // namespace footfall::io
