// Progress of a run, for a person watching it: on a terminal one line that updates within
// a clip (as its targets finish), elsewhere (a log, a batch job) one plain line every
// interval. The ETA counts only the work left: clips found up to date on an incremental
// run leave the total instead of counting as done, and work is weighed by input bytes
// (known for every clip before it is parsed), with a clip's targets credited as they
// finish.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/stages.h"

namespace footfall::pipeline {

// What the line says, from counts: pure, for tests.
struct ProgressSnapshot {
  int clips_done = 0;   // converted or failed
  int clips_total = 0;  // clips to convert: every task less those up to date
  std::uint64_t work_done = 0, work_total = 0;  // input bytes, targets credited as they finish
  std::int64_t frames = 0;                      // source frames of finished clips
  double elapsed_s = 0.0;                       // since the first clip started converting
};
// Seconds left at the rate so far; negative while nothing is done yet.
double eta_seconds(const ProgressSnapshot& s);
// "12/31 clips (40 %), 18234 frames/s, ETA 12 s".
std::string progress_text(const ProgressSnapshot& s);

class ProgressReporter {
 public:
  // task_bytes: each task's input size, in task index order.
  ProgressReporter(ProgressMode mode, double interval_s, std::vector<std::uint64_t> task_bytes,
                   std::FILE* out = stderr);
  ~ProgressReporter();  // stops the ticker
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // Thread-safe: one of a clip's items finished (items = the clip's targets x methods).
  void item_done(int task_index, int items);
  // Serial (RecordStage): a clip's outcome.
  void clip_done(int task_index, ClipStatus status, std::int64_t frames);
  ProgressSnapshot snapshot() const;
  // The last line, and on a terminal the line's end.
  void finish();

 private:
  void print(bool final_line);
  void tick();

  ProgressMode mode_;
  double interval_s_;
  std::FILE* out_;
  std::vector<std::uint64_t> bytes_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> credited_;  // per task: item credits so far
  std::atomic<std::uint64_t> work_done_{0}, work_total_{0};
  std::atomic<int> clips_done_{0}, clips_total_{0};
  std::atomic<std::int64_t> frames_{0};
  std::atomic<bool> started_{false};
  std::atomic<std::int64_t> start_ns_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool finished_ = false;
  std::thread ticker_;
};

}  // namespace footfall::pipeline
