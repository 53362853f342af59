// RecordStage (serial) and what every stage shares: the clip outcome, status names and
// the output-file helpers.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "io/file_bytes.h"
#include "io/hash.h"
#include "pipeline/progress.h"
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

void RecordStage::operator()(OutcomePtr outcome) const {
  try {
    if (outcome->status == ClipStatus::Failed && fail_fast) stop->store(true);
    progress->clip_done(outcome->task.index, outcome->status, outcome->frames);
    if (log_json != nullptr) {
      // One line per clip as it finishes (record order, which depends on threads): a log
      // to follow, not an output; OUT/manifest.json is the sorted record.
      nlohmann::json e = {{"event", "clip"},
                          {"clip", outcome->task.id},
                          {"input", outcome->task.path},
                          {"status", status_name(outcome->status)},
                          {"stage", outcome->stage},
                          {"frames", outcome->frames},
                          {"outputs", outcome->entry.outputs.size()},
                          {"seconds", seconds_since(outcome->started)}};
      if (outcome->error) e["error"] = core::format_error(*outcome->error);
      const std::string line = e.dump() + "\n";
      std::fwrite(line.data(), 1, line.size(), log_json);
      std::fflush(log_json);
    }
    results->push_back(std::move(outcome));
  } catch (...) {
    // push_back can only fail on allocation; the outcome is lost but the slot returns.
  }
}

}  // namespace footfall::pipeline
