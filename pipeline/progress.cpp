#include "pipeline/progress.h"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

namespace footfall::pipeline {
namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

}  // namespace

double eta_seconds(const ProgressSnapshot& s) {
  if (s.work_done == 0 || s.elapsed_s <= 0.0) return -1.0;
  const double rate = static_cast<double>(s.work_done) / s.elapsed_s;
  const std::uint64_t left = s.work_total > s.work_done ? s.work_total - s.work_done : 0;
  return static_cast<double>(left) / rate;
}

std::string progress_text(const ProgressSnapshot& s) {
  const double share = s.work_total > 0 ? 100.0 * static_cast<double>(s.work_done) / static_cast<double>(s.work_total)
                                        : 100.0;
  const double fps = s.elapsed_s > 0.0 ? static_cast<double>(s.frames) / s.elapsed_s : 0.0;
  const double eta = eta_seconds(s);
  return fmt::format("{}/{} clips ({:.0f} %), {:.0f} frames/s, ETA {}", s.clips_done, s.clips_total, share, fps,
                     eta < 0.0 ? std::string("-") : fmt::format("{:.0f} s", std::ceil(eta)));
}

ProgressReporter::ProgressReporter(ProgressMode mode, double interval_s, std::vector<std::uint64_t> task_bytes,
                                   std::FILE* out)
    : mode_(mode), interval_s_(interval_s), out_(out), bytes_(std::move(task_bytes)) {
  credited_ = std::make_unique<std::atomic<std::uint64_t>[]>(bytes_.size());
  std::uint64_t total = 0;
  for (size_t i = 0; i < bytes_.size(); ++i) {
    credited_[i] = 0;
    total += bytes_[i];
  }
  work_total_ = total;
  clips_total_ = static_cast<int>(bytes_.size());
  if (mode_ != ProgressMode::Off) ticker_ = std::thread([this] { tick(); });
}

ProgressReporter::~ProgressReporter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

void ProgressReporter::item_done(int task_index, int items) {
  if (task_index < 0 || static_cast<size_t>(task_index) >= bytes_.size() || items <= 0) return;
  const std::uint64_t credit = bytes_[static_cast<size_t>(task_index)] / static_cast<std::uint64_t>(items);
  credited_[static_cast<size_t>(task_index)] += credit;
  work_done_ += credit;
  bool expected = false;
  if (started_.compare_exchange_strong(expected, true)) start_ns_ = now_ns();
}

void ProgressReporter::clip_done(int task_index, ClipStatus status, std::int64_t frames) {
  if (task_index < 0 || static_cast<size_t>(task_index) >= bytes_.size()) return;
  const size_t i = static_cast<size_t>(task_index);
  const std::uint64_t credited = credited_[i].exchange(0);
  if (status == ClipStatus::Skipped || status == ClipStatus::NotRun) {
    // Not work of this run: it leaves the total instead of counting as done.
    work_done_ -= credited;
    work_total_ -= bytes_[i];
    --clips_total_;
  } else {
    work_done_ += bytes_[i] - credited;
    ++clips_done_;
    frames_ += frames;
    bool expected = false;
    if (started_.compare_exchange_strong(expected, true)) start_ns_ = now_ns();
  }
  if (mode_ == ProgressMode::Terminal) print(false);
}

ProgressSnapshot ProgressReporter::snapshot() const {
  ProgressSnapshot s;
  s.clips_done = clips_done_;
  s.clips_total = clips_total_;
  s.work_done = work_done_;
  s.work_total = work_total_;
  s.frames = frames_;
  s.elapsed_s = started_ ? static_cast<double>(now_ns() - start_ns_) * 1e-9 : 0.0;
  return s;
}

void ProgressReporter::print(bool final_line) {
  const std::string text = progress_text(snapshot());
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  if (mode_ == ProgressMode::Terminal) {
    std::fprintf(out_, "\r[%s]   %s", text.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(out_, "footfall run: %s\n", text.c_str());
  }
  std::fflush(out_);
  if (final_line) finished_ = true;
}

void ProgressReporter::tick() {
  const auto every = std::chrono::duration<double>(mode_ == ProgressMode::Terminal ? 0.5 : interval_s_);
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    if (wake_.wait_for(lock, every, [this] { return stopping_; })) break;
    lock.unlock();
    print(false);
    lock.lock();
  }
}

void ProgressReporter::finish() {
  if (mode_ == ProgressMode::Terminal) print(true);
}

}  // namespace footfall::pipeline
