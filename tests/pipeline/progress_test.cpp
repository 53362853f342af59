#include "pipeline/progress.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace footfall::pipeline {
namespace {

TEST(Progress, EtaCountsOnlyTheWorkLeftAtTheRateSoFar) {
  ProgressSnapshot s;
  EXPECT_LT(eta_seconds(s), 0.0);  // nothing done yet: no estimate
  s.work_done = 100;
  s.work_total = 400;
  s.elapsed_s = 2.0;
  EXPECT_DOUBLE_EQ(eta_seconds(s), 6.0);  // 300 left at 50 per second
  s.clips_done = 1;
  s.clips_total = 4;
  s.frames = 1000;
  EXPECT_EQ(progress_text(s), "1/4 clips (25 %), 500 frames/s, ETA 6 s");
}

// A resumed run: clips found up to date leave the total instead of counting as done, so
// they neither shorten the ETA nor make the rate look faster than the work being done.
TEST(Progress, UpToDateClipsLeaveTheTotalAndItemsAreCreditedAsTheyFinish) {
  ProgressReporter p(ProgressMode::Off, 10.0, {1000, 1000, 1000, 1000});
  p.clip_done(0, ClipStatus::Skipped, 0);
  p.clip_done(1, ClipStatus::Skipped, 0);
  ProgressSnapshot s = p.snapshot();
  EXPECT_EQ(s.work_total, 2000u);
  EXPECT_EQ(s.work_done, 0u);
  EXPECT_EQ(s.clips_total, 2);
  EXPECT_LT(eta_seconds(s), 0.0);
  // Within clip 2: two of its four targets x methods finish.
  p.item_done(2, 4);
  p.item_done(2, 4);
  s = p.snapshot();
  EXPECT_EQ(s.work_done, 500u);
  EXPECT_EQ(s.clips_done, 0);
  // The clip finishes: its remaining credit, once.
  p.clip_done(2, ClipStatus::Converted, 120);
  s = p.snapshot();
  EXPECT_EQ(s.work_done, 1000u);
  EXPECT_EQ(s.clips_done, 1);
  EXPECT_EQ(s.frames, 120);
  // Half the work of this run is done: the ETA is about the time spent so far.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  s = p.snapshot();
  EXPECT_NEAR(eta_seconds(s), s.elapsed_s, 1e-9 + s.elapsed_s * 1e-6);
  p.clip_done(3, ClipStatus::Failed, 0);
  s = p.snapshot();
  EXPECT_EQ(s.work_done, s.work_total);
  EXPECT_EQ(s.clips_done, 2);
  EXPECT_DOUBLE_EQ(eta_seconds(s), 0.0);
}

TEST(Progress, LinesModePrintsAPlainLineEveryInterval) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressReporter p(ProgressMode::Lines, 0.05, {10, 10}, f);
    p.item_done(0, 1);
    p.clip_done(0, ClipStatus::Converted, 5);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    p.finish();
  }
  std::rewind(f);
  std::string text(4096, '\0');
  text.resize(std::fread(text.data(), 1, text.size(), f));
  std::fclose(f);
  EXPECT_NE(text.find("footfall run: 1/2 clips (50 %)"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << "no carriage returns outside a terminal";
  int lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_GE(lines, 2) << text;
}

}  // namespace
}  // namespace footfall::pipeline
