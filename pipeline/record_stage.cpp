// RecordStage (serial) and what every stage shares: the clip outcome, status names and
// the output-file helpers.
#include <cstdio>

#include "io/file_bytes.h"
#include "io/hash.h"
#include "pipeline/stages.h"

namespace footfall::pipeline {

namespace fs = std::filesystem;

void ClipOutcome::fail(std::string at, core::Error e) {
  if (e.file.empty()) e.file = task.path;
  status = ClipStatus::Failed;
  stage = std::move(at);
  error = std::move(e);
}

const char* status_name(ClipStatus s) {
  switch (s) {
    case ClipStatus::Converted: return "converted";
    case ClipStatus::Failed: return "failed";
    case ClipStatus::Skipped: return "skipped (up to date)";
    case ClipStatus::NotRun: return "not run (fail-fast)";
  }
  return "failed";
}

std::optional<ClipStatus> status_from(const std::string& name) {
  for (ClipStatus s : {ClipStatus::Converted, ClipStatus::Failed, ClipStatus::Skipped, ClipStatus::NotRun}) {
    if (name == status_name(s)) return s;
  }
  return std::nullopt;
}

core::Result<io::OutputFile> write_output(const RunContext& ctx, const std::string& rel, const std::string& bytes,
                                          double* write_s) {
  const auto t0 = Clock::now();
  const fs::path p = ctx.out_dir / rel;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (auto st = io::write_file_atomic(p.string(), bytes); !st.ok()) return st.error();
  io::OutputFile f{rel, io::sha256_hex(bytes), bytes.size()};
  *write_s += seconds_since(t0);
  return f;
}

core::Result<io::OutputFile> hash_output(const RunContext& ctx, const std::string& rel) {
  auto bytes = io::read_file_bytes((ctx.out_dir / rel).string());
  if (!bytes.ok()) return bytes.error();
  return io::OutputFile{rel, io::sha256_hex(*bytes), bytes->size()};
}

void Progress::update(std::int64_t clip_frames) {
  ++done;
  frames += clip_frames;
  if (!enabled) return;
  const double t = seconds_since(start);
  const double eta = done > 0 ? t / done * (total - done) : 0.0;
  std::fprintf(stderr, "\r[%d/%d clips] %.0f frames/s, ETA %.0f s   ", done, total,
               t > 0 ? static_cast<double>(frames) / t : 0.0, eta);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void RecordStage::operator()(OutcomePtr outcome) const {
  try {
    if (outcome->status == ClipStatus::Failed && fail_fast) stop->store(true);
    progress->update(outcome->frames);
    results->push_back(std::move(outcome));
  } catch (...) {
    // push_back can only fail on allocation; the outcome is lost but the slot returns.
  }
}

}  // namespace footfall::pipeline
