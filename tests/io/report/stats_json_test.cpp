// The stats.json record: every field of core::RetargetStats under its documented key, read
// back to the same values, and what the reader refuses (another schema version, a missing,
// unknown or mistyped key, text that is not JSON, the files of the unversioned schemas).
#include "io/report/stats_json.h"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/test_support.h"

namespace footfall::io {
namespace {

using json = nlohmann::json;

// Every number distinct, so a field written under another field's key shows.
core::MetricsSummary metrics(double base) {
  core::MetricsSummary m;
  m.num_frames = static_cast<int>(base) + 1;
  m.frame_time_s = base + 0.01;
  m.scale = base + 0.02;
  m.penetration = {static_cast<int>(base) + 3, base + 0.03};
  m.floating = {static_cast<int>(base) + 4, base + 0.04};
  m.sliding = {static_cast<int>(base) + 5, base + 0.05};
  m.drift = {static_cast<int>(base) + 6, base + 0.06};
  m.distorted = {static_cast<int>(base) + 7, base + 0.07};
  m.penetration_m = {static_cast<int>(base) + 8, base + 0.081, base + 0.082, base + 0.083};
  m.floating_m = {static_cast<int>(base) + 9, base + 0.091, base + 0.092, base + 0.093};
  m.sliding_m_s = {static_cast<int>(base) + 10, base + 0.101, base + 0.102, base + 0.103};
  m.drift_m = {static_cast<int>(base) + 11, base + 0.111, base + 0.112, base + 0.113};
  m.published = {base + 0.121, base + 0.122, base + 0.123, base + 0.124, base + 0.125,
                 base + 0.126, base + 0.127, base + 0.128};
  m.root_path_ratio = base + 0.131;
  m.foot_path_ratio = base + 0.132;
  m.contact_frames = {static_cast<int>(base) + 14, static_cast<int>(base) + 15};
  return m;
}

core::RetargetStats sample_stats() {
  core::RetargetStats s;
  s.subject = {"good/07_12", "good/07_12.bvh", "ab12", "uniform-80", "preset uniform-80"};
  s.method = core::RetargetMethod::LimbVector;
  s.ground_match = core::GroundMatch::Robust;
  s.ground_height_m = -0.25;
  s.scale = 0.8000000000000002;  // needs all 17 digits to read back
  s.ground_delta_m = -0.0018647960707082285;
  s.unreachable_frames = 3;
  s.source_leg_m = 0.91;
  s.target_leg_m = 0.728;
  s.source = metrics(100.0);
  s.retarget = metrics(200.0);
  s.invariants = {300, 301, 302, 303.1, 303.2, 303.3, 303.4, 303.5, 303.6, 303.7, 303.8, 303.91, 303.92, 303.93, 303.94};
  return s;
}

TEST(StatsJson, WritesEveryFieldUnderItsDocumentedKey) {
  const core::RetargetStats s = sample_stats();
  const json j = json::parse(format_stats_json(s));
  EXPECT_EQ(j["schema_version"], kSchemaVersion);
  EXPECT_EQ(j["clip"], "good/07_12");
  EXPECT_EQ(j["input"], "good/07_12.bvh");
  EXPECT_EQ(j["input_sha256"], "ab12");
  EXPECT_EQ(j["target"], json({{"name", "uniform-80"}, {"spec", "preset uniform-80"}}));
  EXPECT_EQ(j["method"], "limb-vector");
  EXPECT_EQ(j["ground_match"], "robust");
  EXPECT_EQ(j["ground_height_m"], -0.25);
  EXPECT_EQ(j["scale"], 0.8000000000000002);
  EXPECT_EQ(j["ground_delta_m"], -0.0018647960707082285);
  EXPECT_EQ(j["unreachable_frames"], 3);
  EXPECT_EQ(j["source_leg_m"], 0.91);
  EXPECT_EQ(j["target_leg_m"], 0.728);
  const json& r = j["retarget"];
  EXPECT_EQ(r["frames"], 201);
  EXPECT_EQ(r["frame_time_s"], 200.01);
  EXPECT_EQ(r["scale"], 200.02);
  EXPECT_EQ(r["flags"]["penetration"], json({{"frames", 203}, {"share", 200.03}}));
  EXPECT_EQ(r["flags"]["floating"], json({{"frames", 204}, {"share", 200.04}}));
  EXPECT_EQ(r["flags"]["sliding"], json({{"frames", 205}, {"share", 200.05}}));
  EXPECT_EQ(r["flags"]["drift"], json({{"frames", 206}, {"share", 200.06}}));
  EXPECT_EQ(r["flags"]["distorted"], json({{"frames", 207}, {"share", 200.07}}));
  EXPECT_EQ(r["quantities"]["penetration_m"], json({{"samples", 208}, {"mean", 200.081}, {"p99", 200.082}, {"max", 200.083}}));
  EXPECT_EQ(r["quantities"]["floating_m"], json({{"samples", 209}, {"mean", 200.091}, {"p99", 200.092}, {"max", 200.093}}));
  EXPECT_EQ(r["quantities"]["sliding_m_s"], json({{"samples", 210}, {"mean", 200.101}, {"p99", 200.102}, {"max", 200.103}}));
  EXPECT_EQ(r["quantities"]["drift_m"], json({{"samples", 211}, {"mean", 200.111}, {"p99", 200.112}, {"max", 200.113}}));
  EXPECT_EQ(r["published"], json({{"foot_skating_ratio", 200.121},
                                  {"penetrate_mm", 200.122},
                                  {"float_mm", 200.123},
                                  {"skate_mm", 200.124},
                                  {"phys_err_mm", 200.125},
                                  {"foot_skating_ratio_leg_scaled", 200.126},
                                  {"skate_leg_scaled_mm", 200.127},
                                  {"skate_planted_leg_scaled_mm", 200.128}}));
  EXPECT_EQ(r["root_path_ratio"], 200.131);
  EXPECT_EQ(r["foot_path_ratio"], 200.132);
  EXPECT_EQ(r["contact_frames"], json({{"left", 214}, {"right", 215}}));
  EXPECT_EQ(j["source"]["flags"]["sliding"]["frames"], 105);
  EXPECT_EQ(j["invariants"], json({{"frames", 300},
                                   {"unreachable_frames", 301},
                                   {"unreachable_leg_frames", 302},
                                   {"max_direction_error_deg", 303.1},
                                   {"mean_direction_error_deg", 303.2},
                                   {"max_length_ratio_error", 303.3},
                                   {"max_foot_orientation_error_deg", 303.4},
                                   {"mean_foot_orientation_error_deg", 303.5},
                                   {"max_direction_error_all_deg", 303.6},
                                   {"source_min_toe_height_m", 303.7},
                                   {"target_min_toe_height_m", 303.8},
                                   {"source_knee_peak_acceleration_deg_s2", 303.91},
                                   {"source_knee_p99_acceleration_deg_s2", 303.92},
                                   {"target_knee_peak_acceleration_deg_s2", 303.93},
                                   {"target_knee_p99_acceleration_deg_s2", 303.94}}));
  // Nothing else: 16 top-level keys (no `lock` for limb-vector), 9 per metrics object.
  EXPECT_EQ(j.size(), 16u) << j.dump(1);
  EXPECT_EQ(r.size(), 9u) << r.dump(1);
}

TEST(StatsJson, ContactLockRecordsTheLockAndReadsItBack) {
  core::RetargetStats s = sample_stats();
  s.method = core::RetargetMethod::ContactLock;
  s.lock = core::LockSummary{400, 401, 402, 403, 404.1, 404.2};
  const std::string text = format_stats_json(s);
  const json j = json::parse(text);
  EXPECT_EQ(j["method"], "contact-lock");
  EXPECT_EQ(j["lock"], json({{"leg_frames", 400},
                             {"held_leg_frames", 401},
                             {"released_frames", 402},
                             {"released_leg_frames", 403},
                             {"max_turn_deg", 404.1},
                             {"p99_turn_deg", 404.2}}));
  EXPECT_EQ(j.size(), 17u);
  auto back = parse_stats_json(text, "stats.json");
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  ASSERT_TRUE(back->lock.has_value());
  EXPECT_EQ(back->lock->p99_turn_deg, 404.2);
  EXPECT_EQ(back->method, core::RetargetMethod::ContactLock);
  EXPECT_EQ(format_stats_json(*back), text);
}

TEST(StatsJson, ReadsBackWhatItWroteBitForBit) {
  const core::RetargetStats s = sample_stats();
  const std::string text = format_stats_json(s);
  auto back = parse_stats_json(text, "stats.json");
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  EXPECT_EQ(format_stats_json(*back), text);
  EXPECT_EQ(back->scale, s.scale);
  EXPECT_EQ(back->ground_delta_m, s.ground_delta_m);
  EXPECT_EQ(back->retarget.sliding_m_s.p99, s.retarget.sliding_m_s.p99);
  EXPECT_EQ(back->invariants.target_min_toe_height_m, s.invariants.target_min_toe_height_m);
  EXPECT_EQ(back->subject.target_spec, "preset uniform-80");
}

TEST(StatsJson, UnsetPathRatiosAndNoGroundMatchAreNullAndReadBackUnset) {
  core::RetargetStats s = sample_stats();
  s.method = core::RetargetMethod::Copy;
  s.ground_match.reset();
  s.source.root_path_ratio.reset();
  s.source.foot_path_ratio.reset();
  const std::string text = format_stats_json(s);
  const json j = json::parse(text);
  EXPECT_TRUE(j["ground_match"].is_null());
  EXPECT_TRUE(j["source"]["root_path_ratio"].is_null());
  EXPECT_TRUE(j["source"]["foot_path_ratio"].is_null());
  auto back = parse_stats_json(text, "stats.json");
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  EXPECT_EQ(back->method, core::RetargetMethod::Copy);
  EXPECT_FALSE(back->ground_match.has_value());
  EXPECT_FALSE(back->source.root_path_ratio.has_value());
  EXPECT_EQ(back->retarget.root_path_ratio, s.retarget.root_path_ratio);
}

// Rewrites one key of a written record and parses the result.
core::Result<core::RetargetStats> parse_edited(void (*edit)(json&)) {
  json j = json::parse(format_stats_json(sample_stats()));
  edit(j);
  return parse_stats_json(j.dump(1), "x/stats.json");
}

void expect_refused(const core::Result<core::RetargetStats>& r, const std::string& key) {
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::Syntax);
  EXPECT_EQ(r.error().file, "x/stats.json");
  EXPECT_NE(r.error().message.find("'" + key + "'"), std::string::npos) << r.error().message;
}

TEST(StatsJson, RefusesAnotherSchemaVersion) {
  expect_refused(parse_edited([](json& j) { j["schema_version"] = kSchemaVersion + 1; }), "schema_version");
  expect_refused(parse_edited([](json& j) { j.erase("schema_version"); }), "schema_version");
}

TEST(StatsJson, RefusesAMissingKeyAndNamesIt) {
  expect_refused(parse_edited([](json& j) { j["retarget"]["quantities"]["sliding_m_s"].erase("p99"); }),
                 "retarget.quantities.sliding_m_s.p99");
  expect_refused(parse_edited([](json& j) { j.erase("invariants"); }), "invariants");
}

TEST(StatsJson, RefusesAnUnknownKeyAndNamesIt) {
  expect_refused(parse_edited([](json& j) { j["source"]["flags"]["sliding"]["speed"] = 1; }),
                 "source.flags.sliding.speed");
  expect_refused(parse_edited([](json& j) { j["output"] = "x.bvh"; }), "output");
}

TEST(StatsJson, RefusesAMistypedValueAndNamesIt) {
  expect_refused(parse_edited([](json& j) { j["scale"] = "0.8"; }), "scale");
  expect_refused(parse_edited([](json& j) { j["retarget"]["frames"] = 1.5; }), "retarget.frames");
  expect_refused(parse_edited([](json& j) { j["unreachable_frames"] = 1e12; }), "unreachable_frames");
  expect_refused(parse_edited([](json& j) { j["ground_match"] = "lowest"; }), "ground_match");
  expect_refused(parse_edited([](json& j) { j["method"] = "limb-vector-robust"; }), "method");
  expect_refused(parse_edited([](json& j) { j["target"] = "uniform-80"; }), "target");
}

TEST(StatsJson, TextThatIsNotJsonFailsAtItsLineAndColumn) {
  auto r = parse_stats_json("{\n \"scale\": 0.8,\n \"clip\": x\n}\n", "x/stats.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::Syntax);
  EXPECT_EQ(r.error().line, 3);
  EXPECT_EQ(r.error().column, 10);
  auto cut = parse_stats_json(format_stats_json(sample_stats()).substr(0, 100), "x/stats.json");
  ASSERT_FALSE(cut.ok());
  EXPECT_GT(cut.error().line, 1);
}

// The two schemas before schema_version (footfall run's and footfall retarget's) are
// refused, not misread.
TEST(StatsJson, RefusesTheUnversionedSchemasOfEarlierFiles) {
  for (const char* name : {"run_stats.json", "retarget_stats.json"}) {
    const auto path = test::source_dir() / "tests" / "data" / "report" / "v0" / name;
    auto r = parse_stats_json(test::read_text(path), path.string());
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_NE(r.error().message.find("'schema_version': missing"), std::string::npos) << r.error().message;
  }
}

TEST(StatsJson, TheMetricsReportUsesTheRecordsMetricsObject) {
  MetricsReport own;
  own.file = "a.bvh";
  own.floor_height_m = -0.02;
  own.metrics = metrics(100.0);
  const json j = json::parse(format_metrics_report_json(own));
  const json record = json::parse(format_stats_json(sample_stats()));
  EXPECT_EQ(j["schema_version"], kSchemaVersion);
  EXPECT_EQ(j["file"], "a.bvh");
  EXPECT_EQ(j["floor_height_m"], -0.02);
  EXPECT_EQ(j["source"], record["source"]);
  EXPECT_FALSE(j.contains("retarget"));

  MetricsReport against = own;
  against.reference = "src.bvh";
  against.ground_height_m = 0.1;
  against.metrics = metrics(200.0);
  const json k = json::parse(format_metrics_report_json(against));
  EXPECT_EQ(k["reference"], "src.bvh");
  EXPECT_EQ(k["ground_height_m"], 0.1);
  EXPECT_EQ(k["retarget"], record["retarget"]);
  EXPECT_FALSE(k.contains("source"));
  EXPECT_FALSE(k.contains("floor_height_m"));
}

}  // namespace
}  // namespace footfall::io
