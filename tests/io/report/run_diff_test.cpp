// footfall diff's comparison (io/report/run_diff.h) and report.html's formatting
// (io/report/report_html.h) on hand-made records. The CLI on real runs: tests/tools/nightly_test.py.
#include "io/report/run_diff.h"

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "io/report/report_html.h"

namespace footfall::io {
namespace {

core::RetargetStats row(const std::string& clip, const std::string& target, core::RetargetMethod method,
                        double share) {
  core::RetargetStats s;
  s.subject = {clip, clip + ".bvh", "", target, ""};
  s.method = method;
  if (method == core::RetargetMethod::LimbVector) s.ground_match = core::GroundMatch::Robust;
  s.retarget.num_frames = 64;
  s.retarget.distorted = {static_cast<int>(share * 64), share};
  return s;
}

ClipEntry clip(const std::string& id, const std::string& status, const std::string& sha = "aa") {
  ClipEntry c;
  c.id = id;
  c.input = id + ".bvh";
  c.status = status;
  if (status != "failed" && status != "not run") {
    c.facts.emplace();
    c.facts->sha256 = sha;
  } else if (status == "failed") {
    c.stage = "parse";
    c.error = core::make_error(core::ErrorCode::Syntax, id + ".bvh", 3, 4, "bad");
  }
  c.outputs.push_back({id + "/motion.exr", "00", 1});
  return c;
}

RunRecords run(std::vector<ClipEntry> clips, std::vector<core::RetargetStats> rows,
               std::vector<TargetRef> targets = {{"t", "preset t"}}) {
  RunRecords r;
  r.manifest.config_fingerprint = "f";
  r.manifest.targets = std::move(targets);
  r.manifest.methods = {"copy", "limb-vector-robust"};
  r.manifest.clips = std::move(clips);
  r.rows = std::move(rows);
  return r;
}

constexpr auto kCopy = core::RetargetMethod::Copy;
constexpr auto kLimb = core::RetargetMethod::LimbVector;

TEST(RunDiff, ARiseCountsOnlyAboveTheThreshold) {
  // Shares that are exact in binary, so "equal to the threshold" is exact too.
  const RunRecords before = run({clip("a", "converted"), clip("b", "converted")},
                                {row("a", "t", kCopy, 0.25), row("a", "t", kLimb, 0.5), row("b", "t", kCopy, 0.5)});
  const RunRecords after = run({clip("a", "converted"), clip("b", "converted")},
                               {row("a", "t", kCopy, 0.5), row("a", "t", kLimb, 0.75), row("b", "t", kCopy, 0.25),
                                row("b", "u", kCopy, 1.0)});  // target u only in the new run: not compared
  RunDiff d = diff_runs(before, after, 0.25);
  EXPECT_TRUE(d.rises.empty());  // both rises are exactly 0.25
  EXPECT_FALSE(d.regressed());
  d = diff_runs(before, after, 0.125);
  ASSERT_EQ(d.rises.size(), 2u);
  EXPECT_EQ(d.rises[0].clip, "a");
  EXPECT_EQ(d.rises[0].method, "copy");
  EXPECT_EQ(d.rises[1].method, "limb-vector-robust");
  EXPECT_DOUBLE_EQ(d.rises[1].old_share, 0.5);
  EXPECT_DOUBLE_EQ(d.rises[1].new_share, 0.75);
  EXPECT_TRUE(d.regressed());
}

TEST(RunDiff, ClipsNewRemovedNewlyFailingAndChangedInputs) {
  const RunRecords before = run({clip("a", "converted"), clip("b", "converted"), clip("c", "failed"),
                                 clip("d", "converted"), clip("e", "skipped", "e1")},
                                {});
  const RunRecords after = run({clip("e", "converted", "e2"), clip("a", "converted"), clip("b", "failed"),
                                clip("c", "failed"), clip("f", "not run"), clip("g", "converted")},
                               {});
  const RunDiff d = diff_runs(before, after, 0.01);
  ASSERT_EQ(d.new_failures.size(), 2u);  // not c: it failed before too
  EXPECT_EQ(d.new_failures[0].id, "b");
  EXPECT_TRUE(d.new_failures[0].existed);
  EXPECT_EQ(d.new_failures[0].stage, "parse");
  EXPECT_EQ(d.new_failures[0].error, "b.bvh:3:4: error: bad [syntax]");
  EXPECT_EQ(d.new_failures[1].id, "f");
  EXPECT_EQ(d.new_failures[1].status, "not run");
  EXPECT_FALSE(d.new_failures[1].existed);
  EXPECT_EQ(d.new_clips, (std::vector<std::string>{"f", "g"}));
  EXPECT_EQ(d.removed_clips, (std::vector<std::string>{"d"}));
  ASSERT_EQ(d.changed_inputs.size(), 1u);
  EXPECT_EQ(d.changed_inputs[0].id, "e");
  EXPECT_EQ(d.changed_inputs[0].old_sha256, "e1");
  EXPECT_EQ(d.changed_inputs[0].new_sha256, "e2");
  EXPECT_EQ(d.unhashed_inputs, (std::vector<std::string>{"b"}));
  EXPECT_TRUE(d.regressed());
}

TEST(RunDiff, TargetsChangedNewAndRemoved) {
  const RunRecords before = run({}, {}, {{"a", "thigh=0.9"}, {"b", "preset b"}, {"c", "preset c"}});
  const RunRecords after = run({}, {}, {{"c", "preset c"}, {"a", "thigh=0.8"}, {"d", "preset d"}});
  const RunDiff d = diff_runs(before, after, 0.01);
  ASSERT_EQ(d.changed_targets.size(), 1u);
  EXPECT_EQ(d.changed_targets[0].name, "a");
  EXPECT_EQ(d.changed_targets[0].old_spec, "thigh=0.9");
  EXPECT_EQ(d.changed_targets[0].new_spec, "thigh=0.8");
  EXPECT_EQ(d.new_targets, (std::vector<std::string>{"d"}));
  EXPECT_EQ(d.removed_targets, (std::vector<std::string>{"b"}));
  EXPECT_FALSE(d.regressed());  // a change of target is listed, not a regression by itself
}

TEST(RunDiff, MarkdownIsSortedWhateverTheRecordOrder) {
  RunRecords before = run({clip("a", "converted"), clip("b", "converted")},
                          {row("a", "t", kCopy, 0.0), row("b", "t", kCopy, 0.0)});
  RunRecords after = run({clip("b", "failed"), clip("a", "converted"), clip("c|x", "converted")},
                         {row("a", "t", kCopy, 0.5)});
  const std::string md = format_diff_md(diff_runs(before, after, 0.01), "old", "new");
  std::reverse(before.rows.begin(), before.rows.end());
  std::reverse(after.manifest.clips.begin(), after.manifest.clips.end());
  EXPECT_EQ(format_diff_md(diff_runs(before, after, 0.01), "old", "new"), md);
  EXPECT_NE(md.find("| a | t | copy | 0.00 % | 50.00 % | +50.00 % |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("## Newly failing clips (1)\n\n- b (b.bvh): failed at stage parse"), std::string::npos) << md;
  EXPECT_NE(md.find("## New clips (1)\n\n- c\\|x\n"), std::string::npos) << md;  // a table bar escaped
  EXPECT_NE(md.find("Verdict: **regressions**"), std::string::npos);
}

TEST(ReportHtml, EscapesEveryDataStringAndLinksRelatively) {
  EXPECT_EQ(html_escape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  const std::string evil = "<script>alert(1)</script>";
  RunRecords r = run({clip(evil, "converted"), clip("b c", "failed")}, {row(evil, evil, kCopy, 0.5)});
  r.manifest.config = evil;
  ReportPage page;
  page.manifest = &r.manifest;
  page.rows = &r.rows;
  FootPlot plot;
  plot.clip = evil;
  plot.target = evil;
  plot.motion_file = evil + "/motion.exr";
  plot.fps = 30;
  plot.tracks.push_back({evil, true, false, {0.1f, 0.0f, 0.2f}});
  plot.distorted = {false, true, true};
  page.worst.push_back(plot);
  FootPlot none;
  none.clip = "b c";
  none.note = evil;  // a clip whose heights could not be read: a note, no SVG
  page.worst.push_back(none);
  const std::string html = format_report_html(page);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  // One SVG for the bar chart and one per plot with heights.
  std::size_t svgs = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, 2u);
  EXPECT_NE(html.find("No foot heights: &lt;script&gt;"), std::string::npos);
  // Links: percent-encoded relative paths.
  EXPECT_NE(html.find("href=\"%3Cscript%3Ealert%281%29%3C/script%3E/motion.exr\""), std::string::npos);
  EXPECT_NE(html.find("href=\"b%20c/motion.exr\""), std::string::npos);
  // The failing clip's error is shown.
  EXPECT_NE(html.find("parse: b c.bvh:3:4: error: bad [syntax]"), std::string::npos);
  EXPECT_EQ(format_report_html(page), html);
}

TEST(ReportHtml, WorstRowsOnePerClipLargestFirst) {
  const std::vector<core::RetargetStats> rows = {row("a", "t", kCopy, 0.25), row("a", "u", kCopy, 0.75),
                                                 row("b", "t", kLimb, 0.75), row("b", "t", kCopy, 0.75),
                                                 row("c", "t", kCopy, 0.5), row("d", "t", kCopy, 0.0)};
  const std::vector<const core::RetargetStats*> w = worst_rows(rows, 3);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0]->subject.clip, "a");
  EXPECT_EQ(w[0]->subject.target_name, "u");
  EXPECT_EQ(w[1]->subject.clip, "b");
  EXPECT_EQ(w[1]->method, kCopy);  // a tie: copy sorts before limb-vector-robust
  EXPECT_EQ(w[2]->subject.clip, "c");
}

}  // namespace
}  // namespace footfall::io
