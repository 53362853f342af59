#include "pipeline/corpus.h"

#include <filesystem>
#include <map>
#include <set>

namespace footfall::pipeline {

namespace fs = std::filesystem;

CorpusFiles corpus_files(const CorpusHeader& header, const std::vector<OutcomePtr>& outcomes,
                         std::vector<io::ClipEntry> clips) {
  io::RunCounts counts;
  counts.clips = static_cast<int>(outcomes.size());
  io::CorpusReport report;
  for (const OutcomePtr& j : outcomes) {
    switch (j->status) {
      case ClipStatus::Converted: ++counts.converted; break;
      case ClipStatus::Skipped: ++counts.skipped; break;
      case ClipStatus::Failed: ++counts.failed; break;
      case ClipStatus::NotRun: ++counts.not_run; break;
    }
    counts.outputs += static_cast<int>(j->rows.size());
    report.rows.insert(report.rows.end(), j->rows.begin(), j->rows.end());
    if (j->status == ClipStatus::Failed || j->status == ClipStatus::NotRun) {
      report.failures.push_back({j->task.id, j->task.rel_path, j->task.path, j->stage, j->error});
    }
  }
  CorpusFiles files;
  io::CorpusManifest& m = files.manifest;
  m.footfall_version = header.footfall_version;
  m.config = header.config;
  m.config_fingerprint = header.config_fingerprint;
  m.targets = header.targets;
  m.methods = header.methods;
  m.counts = counts;
  m.clips = std::move(clips);

  report.config_path = header.config;
  report.config_fingerprint = header.config_fingerprint;
  report.targets = header.targets.size();
  report.methods = header.methods.size();
  report.counts = counts;
  report.rerun_config = header.rerun_config;
  report.rerun_inputs = header.rerun_inputs;
  report.rerun_out = header.rerun_out;
  files.summary_csv = io::format_summary_csv(report.rows);
  files.report_md = io::format_report_md(report);
  return files;
}

std::optional<std::vector<OutcomePtr>> outcomes_of_manifest(const io::CorpusManifest& manifest,
                                                            std::string_view summary_csv_text,
                                                            const std::vector<std::string>& skip) {
  auto rows = io::parse_summary_csv(summary_csv_text);
  if (!rows) return std::nullopt;
  std::map<std::string, std::vector<core::RetargetStats>> rows_by_clip;
  for (core::RetargetStats& r : *rows) rows_by_clip[r.subject.clip].push_back(std::move(r));
  const std::set<std::string> skipped(skip.begin(), skip.end());
  std::vector<OutcomePtr> out;
  for (const io::ClipEntry& e : manifest.clips) {
    if (skipped.count(e.id)) continue;
    auto job = std::make_shared<ClipOutcome>();
    job->task.id = e.id;
    job->task.rel_path = e.input;
    job->task.path = (fs::path(e.root) / e.input).lexically_normal().string();
    const auto status = status_from(e.status);
    if (!status) return std::nullopt;
    job->status = *status;
    // The stage the run gave: the failing one; "scan" for a clip fail-fast never started.
    job->stage = e.error ? e.stage : job->status == ClipStatus::NotRun ? "scan" : "record";
    if (job->status == ClipStatus::Failed) {
      if (!e.error) return std::nullopt;
      job->error = e.error;
    }
    if (auto it = rows_by_clip.find(e.id); it != rows_by_clip.end()) job->rows = std::move(it->second);
    job->entry = e;
    out.push_back(std::move(job));
  }
  return out;
}

}  // namespace footfall::pipeline
