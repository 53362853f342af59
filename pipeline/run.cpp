#include "pipeline/run.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string_view>
#include <thread>

#include <nlohmann/json.hpp>
#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include "io/file_bytes.h"
#include "io/report/corpus_files.h"
#include "pipeline/artefacts.h"
#include "pipeline/corpus.h"
#include "pipeline/output_tree.h"
#include "pipeline/progress.h"
#include "pipeline/scan.h"
#include "pipeline/stages.h"
#include "pipeline/targets.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;
namespace flow = tbb::flow;
using json = nlohmann::json;

// ---------------------------------------------------------------------------------------
// Before the graph: everything that can be a config error, so that nothing is written
// unless the whole run can start.

// The previous run's corpus files, read before anything is written: stale outputs are
// what it lists and this run does not; an --only run merges into it.
struct PreviousRun {
  core::Result<std::string> manifest_text = core::Result<std::string>(core::Error{});
  core::Result<io::CorpusManifest> manifest = core::Result<io::CorpusManifest>(core::Error{});
};

struct PreparedRun {
  RunContext ctx;
  std::vector<ClipTask> tasks;
  PreviousRun previous;
  std::optional<io::ShardInfo> shard;  // a --shard run's place
};

void check_targets_and_only(const RunRequest& req, RunContext& ctx, std::vector<ConfigError>& errors) {
  const RunConfig& cfg = req.config;
  ctx.targets = resolve_targets(cfg, &errors);
  ctx.variants = resolve_variants(cfg.retarget);
  if (ctx.targets.empty() && errors.empty()) errors.push_back({"retarget.targets", 0, 0, "no targets"});
  if (ctx.variants.empty() && errors.empty()) errors.push_back({"retarget.methods", 0, 0, "no methods"});
  for (const std::string& o : req.only) {
    std::error_code ec;
    if (!fs::is_regular_file(o, ec)) errors.push_back({"--only", 0, 0, "no such file: " + o});
  }
}

PreviousRun read_previous_run(const fs::path& out_dir) {
  PreviousRun p;
  const std::string path = (out_dir / "manifest.json").string();
  p.manifest_text = io::read_file_bytes(path);
  // A manifest of another schema_version does not read: an --only run then leaves the
  // corpus files as they are.
  p.manifest = p.manifest_text.ok() ? io::parse_manifest_json(*p.manifest_text, path)
                                    : core::Result<io::CorpusManifest>(p.manifest_text.error());
  return p;
}

// The run's context, its clips and the previous run; nullopt with outcome.config_errors
// set when the run cannot start.
std::optional<PreparedRun> prepare_run(const RunRequest& req, RunOutcome& outcome) {
  const RunConfig& cfg = req.config;
  PreparedRun run;
  RunContext& ctx = run.ctx;
  outcome.config_errors = check_paths(cfg);
  ctx.cfg = &cfg;
  check_targets_and_only(req, ctx, outcome.config_errors);
  prepare_artefacts(ctx, &outcome.config_errors);
  if (!outcome.config_errors.empty()) return std::nullopt;
  ctx.thresholds = cfg.metrics;
  ctx.out_dir = fs::path(cfg.outputs.dir);
  ctx.fingerprint = config_fingerprint(cfg);
  ctx.version = req.footfall_version;
  ScanResult scanned = scan_inputs(cfg, req.only);
  if (!scanned.errors.empty()) {
    outcome.config_errors = std::move(scanned.errors);
    return std::nullopt;
  }
  run.tasks = std::move(scanned.tasks);
  if (req.shard) {
    ShardSelection selected = select_shard(cfg, run.tasks, *req.shard);
    run.tasks = std::move(selected.tasks);
    run.shard = std::move(selected.info);
  }
  run.previous = read_previous_run(ctx.out_dir);
  const auto& previous = run.previous.manifest;
  if (!req.only.empty() && previous.ok() && previous->config_fingerprint != ctx.fingerprint) {
    outcome.config_errors.push_back(
        {"--only", 0, 0,
         ctx.out_dir.string() + "/manifest.json was written with another config (fingerprint " +
             previous->config_fingerprint + ", this run " + ctx.fingerprint +
             "): re-run the whole corpus, or give --out another folder"});
    return std::nullopt;
  }
  if (!req.only.empty() && previous.ok() && previous->shard) {
    outcome.config_errors.push_back(
        {"--only", 0, 0,
         ctx.out_dir.string() + "/manifest.json is shard " + std::to_string(previous->shard->index) + "/" +
             std::to_string(previous->shard->count) +
             "'s: re-run the clip in the folder the shards were merged into, or re-run the shard"});
    return std::nullopt;
  }
  std::error_code ec;
  fs::create_directories(ctx.out_dir, ec);
  if (ec) {
    outcome.config_errors.push_back({"outputs.dir", 0, 0, "cannot create " + ctx.out_dir.string() + ": " + ec.message()});
    return std::nullopt;
  }
  std::vector<fs::path> roots;
  for (const InputRoot& r : cfg.inputs.roots) roots.emplace_back(r.path);
  outcome.summary.temp_files_removed = remove_temp_files(ctx.out_dir, roots);
  return run;
}

// ---------------------------------------------------------------------------------------
// The graph

// One outcome per task, in task order; tasks fail-fast never started are NotRun.
std::vector<OutcomePtr> run_graph(const RunContext& ctx, const std::vector<ClipTask>& tasks, const RunRequest& req,
                                  std::FILE* log_json, bool* interrupted) {
  const RunConfig& cfg = *ctx.cfg;
  std::vector<OutcomePtr> results;
  results.reserve(tasks.size());
  std::vector<std::uint64_t> bytes;
  bytes.reserve(tasks.size());
  for (const ClipTask& t : tasks) {
    std::error_code ec;
    const auto size = fs::file_size(t.path, ec);
    bytes.push_back(ec ? 0 : static_cast<std::uint64_t>(size));
  }
  ProgressReporter progress(req.progress, req.progress_interval_s, std::move(bytes));
  std::atomic<bool> stop{false};
  std::size_t next = 0;

  // scan -> limiter -> parse -> convert -> record -> the limiter's decrementer.
  flow::graph g;
  flow::input_node<ClipTask> scan(g, [&](tbb::flow_control& fc) -> ClipTask {
    if (req.interrupt != nullptr && req.interrupt->load()) *interrupted = true;
    if (next >= tasks.size() || stop.load() || *interrupted) {
      fc.stop();
      return {};
    }
    return tasks[next++];
  });
  flow::limiter_node<ClipTask> in_flight(g, static_cast<size_t>(std::max(1, cfg.run.max_clips_in_flight)));
  flow::function_node<ClipTask, ParsedPtr> parse(g, flow::unlimited, ParseStage{&ctx});
  ItemBufferStore item_buffers;
  flow::function_node<ParsedPtr, OutcomePtr> convert(g, flow::unlimited, ConvertStage{&ctx, &item_buffers, &progress});
  flow::function_node<OutcomePtr, flow::continue_msg> record(
      g, flow::serial, [stage = RecordStage{&results, &progress, &stop, cfg.run.fail_fast, log_json}](OutcomePtr o) {
        stage(std::move(o));
        return flow::continue_msg{};
      });
  flow::make_edge(scan, in_flight);
  flow::make_edge(in_flight, parse);
  flow::make_edge(parse, convert);
  flow::make_edge(convert, record);
  flow::make_edge(record, in_flight.decrementer());
  scan.activate();
  g.wait_for_all();
  progress.finish();

  for (std::size_t i = next; i < tasks.size(); ++i) {
    auto o = std::make_shared<ClipOutcome>();
    o->task = tasks[i];
    o->status = ClipStatus::NotRun;
    results.push_back(std::move(o));
  }
  std::sort(results.begin(), results.end(),
            [](const OutcomePtr& a, const OutcomePtr& b) { return a->task.index < b->task.index; });
  return results;
}

// ---------------------------------------------------------------------------------------
// After the graph: the summary and the corpus files

void count_status(RunSummary& s, ClipStatus status) {
  switch (status) {
    case ClipStatus::Converted: ++s.converted; break;
    case ClipStatus::Skipped: ++s.skipped; break;
    case ClipStatus::Failed: ++s.failed; break;
    case ClipStatus::NotRun: ++s.not_run; break;
  }
}


// Counts the outcomes into s and returns their manifest entries.
std::vector<io::ClipEntry> summarise(const RunConfig& cfg, const std::vector<OutcomePtr>& results, RunSummary& s) {
  std::vector<io::ClipEntry> clips;
  for (const OutcomePtr& j : results) {
    count_status(s, j->status);
    if (j->status == ClipStatus::Failed) s.failures.push_back({j->task.id, j->task.path, j->stage, *j->error});
    s.outputs += static_cast<int>(j->rows.size());
    if (j->status == ClipStatus::Converted) {
      s.frames += j->frames;
      for (const core::RetargetStats& r : j->rows) s.target_frames += r.retarget.num_frames;
    }
    s.times += j->times;
    io::ClipEntry e = j->entry;
    e.id = j->task.id;
    e.input = j->task.rel_path;
    e.root = cfg.inputs.roots[j->task.root_index].path;
    e.status = status_name(j->status);
    if (j->status == ClipStatus::Failed) {
      e.stage = j->stage;
      e.error = *j->error;
    }
    e.rows.clear();  // the statistics are summary.csv's
    clips.push_back(std::move(e));
  }
  return clips;
}

// The clips the corpus files describe: this run's, and for an --only run the previous
// manifest's others too. nullopt: the corpus files cannot be written.
struct Corpus {
  std::vector<OutcomePtr> outcomes;
  std::vector<io::ClipEntry> clips;
};
std::optional<Corpus> corpus_of(const RunRequest& req, const PreparedRun& run, const std::vector<OutcomePtr>& results,
                                std::vector<io::ClipEntry> clips) {
  Corpus c{results, std::move(clips)};
  if (req.only.empty()) return c;
  const auto csv = io::read_file_bytes((run.ctx.out_dir / "summary.csv").string());
  const auto& previous = run.previous.manifest;
  std::vector<std::string> rerun_ids;
  for (const OutcomePtr& j : results) rerun_ids.push_back(j->task.id);
  const auto carried = previous.ok() && csv.ok() ? outcomes_of_manifest(*previous, *csv, rerun_ids) : std::nullopt;
  if (!carried) return std::nullopt;
  for (const OutcomePtr& j : *carried) {
    c.clips.push_back(j->entry);
    c.outcomes.push_back(j);
  }
  std::sort(c.outcomes.begin(), c.outcomes.end(), [](const OutcomePtr& a, const OutcomePtr& b) { return a->task.id < b->task.id; });
  std::sort(c.clips.begin(), c.clips.end(), [](const io::ClipEntry& a, const io::ClipEntry& b) { return a.id < b.id; });
  return c;
}

// manifest.json, summary.csv and report.md; stale outputs removed (a full run) or listed.
std::vector<core::Status> write_corpus_files(const RunRequest& req, const PreparedRun& run, Corpus corpus, RunSummary& s) {
  const RunContext& ctx = run.ctx;
  CorpusHeader header{ctx.version, req.config.source.path, ctx.fingerprint, {}, {},
                      req.config_arg.empty() ? req.config.source.path : req.config_arg, req.input_args,
                      ctx.out_dir.string()};
  for (const ResolvedTarget& t : ctx.targets) header.targets.push_back({t.name, t.spec});
  for (const Variant& v : ctx.variants) header.methods.push_back(v.label);
  CorpusFiles files = corpus_files(header, corpus.outcomes, std::move(corpus.clips));
  io::CorpusManifest& manifest = files.manifest;
  manifest.shard = run.shard;
  if (manifest.shard) {
    manifest.shard->rerun_config = header.rerun_config;
    manifest.shard->rerun_inputs = header.rerun_inputs;
  }
  std::string manifest_text = io::format_manifest_json(manifest);
  // What the previous manifest listed and this one does not: a full run removes it, before
  // writing the new manifest (killed in between, the old one still lists what is left);
  // any other run lists it under "stale", so a later full run can.
  const auto& previous_text = run.previous.manifest_text;
  const auto before = previous_text.ok() ? listed_files(*previous_text) : std::nullopt;
  const auto now = listed_files(manifest_text);
  if (before && now && req.only.empty() && !req.keep_stale && s.not_run == 0) {
    const StaleRemoval removed = remove_stale_outputs(ctx.out_dir, *before, *now);
    s.stale_files_removed = removed.files;
    s.stale_files_kept = removed.kept;
  } else if (before && now) {
    for (const ListedFile& f : stale_files(ctx.out_dir, *before, *now)) manifest.stale.push_back({f.path, f.sha256, f.clip_id});
    if (!manifest.stale.empty()) manifest_text = io::format_manifest_json(manifest);
  }
  return {io::write_file_atomic((ctx.out_dir / "manifest.json").string(), manifest_text),
          io::write_file_atomic((ctx.out_dir / "summary.csv").string(), files.summary_csv),
          io::write_file_atomic((ctx.out_dir / "report.md").string(), files.report_md)};
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

// run-log.json: timings, threads, host; the only file that differs between runs.
core::Status write_run_log(const RunContext& ctx, const RunSummary& s, int threads) {
  json log;
  log["wall_s"] = s.wall_s;
  log["threads"] = threads;
  log["hardware_threads"] = std::thread::hardware_concurrency();
  log["host"] = host_name();
  log["max_clips_in_flight"] = ctx.cfg->run.max_clips_in_flight;
  log["frames"] = s.frames;
  log["target_frames"] = s.target_frames;
  log["target_frames_per_s"] = s.wall_s > 0 ? static_cast<double>(s.target_frames) / s.wall_s : 0.0;
  log["stage_thread_seconds"] = {{"parse", s.times.parse_s},       {"resample", s.times.resample_s},
                                 {"source_metrics", s.times.source_metrics_s},
                                 {"retarget", s.times.retarget_s}, {"metrics", s.times.metrics_s},
                                 {"export_fk", s.times.export_fk_s},
                                 {"tensor_encode", s.times.encode_s}, {"trajectory", s.times.trajectory_s},
                                 {"assemble", s.times.assemble_s},
                                 {"bvh", s.times.bvh_s},          {"stats", s.times.stats_s},
                                 {"npz", s.times.npz_s},  {"humanml3d", s.times.humanml3d_s},
                                 {"write", s.times.write_s},
                                 {"incremental_check", s.times.hash_check_s}};
  return io::write_file_atomic((ctx.out_dir / "run-log.json").string(), log.dump(1) + "\n");
}

RunOutcome run(const RunRequest& req) {
  RunOutcome outcome;
  const auto wall0 = Clock::now();
  if (!req.log_json.empty()) {
    std::error_code ec;
    const auto st = fs::symlink_status(req.log_json, ec);
    if (!ec && fs::exists(st) && !fs::is_regular_file(st)) {
      outcome.config_errors.push_back(
          {"--log-json", 0, 0, "'" + req.log_json + "' is not a regular file (a link, a folder or a device): not replaced"});
      return outcome;
    }
  }
  std::optional<PreparedRun> prepared = prepare_run(req, outcome);
  if (!prepared) return outcome;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(nullptr, &std::fclose);
  if (!req.log_json.empty()) {
    log.reset(std::fopen(req.log_json.c_str(), "wb"));
    if (!log) {
      outcome.config_errors.push_back({"--log-json", 0, 0, "cannot write '" + req.log_json + "': " + std::strerror(errno)});
      return outcome;
    }
  }
  bool interrupted = false;
  const RunConfig& cfg = req.config;
  const int threads = cfg.run.threads > 0 ? cfg.run.threads : tbb::info::default_concurrency();
  std::vector<OutcomePtr> results;
  {
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    results = run_graph(prepared->ctx, prepared->tasks, req, log.get(), &interrupted);
  }
  RunSummary& s = outcome.summary;
  s.interrupted = interrupted;
  s.out_dir = prepared->ctx.out_dir.string();
  s.clips = static_cast<int>(prepared->tasks.size());
  std::vector<io::ClipEntry> clips = summarise(cfg, results, s);
  // Interrupted: the clips that finished have their clip.json (--incremental resumes from
  // them); the corpus files stay as the last complete run left them.
  std::optional<Corpus> corpus =
      interrupted ? std::nullopt : corpus_of(req, *prepared, results, std::move(clips));
  std::vector<core::Status> written;
  if (corpus) {
    written = finish_artefacts(prepared->ctx, corpus->outcomes, &s.times);  // corpus-level artefact files
    for (core::Status& st : write_corpus_files(req, *prepared, std::move(*corpus), s)) written.push_back(std::move(st));
  } else {
    s.corpus_files_written = false;  // interrupted, or --only without a previous run to merge into
  }
  s.wall_s = seconds_since(wall0);
  if (corpus) written.push_back(write_run_log(prepared->ctx, s, threads));
  for (const core::Status& st : written) {
    if (st.ok()) continue;
    s.failures.push_back({"", "", "record", st.error()});
    ++s.failed;
  }
  return outcome;
}

}  // namespace

StageTimes& operator+=(StageTimes& t, const StageTimes& j) {
  t.parse_s += j.parse_s;
  t.resample_s += j.resample_s;
  t.source_metrics_s += j.source_metrics_s;
  t.retarget_s += j.retarget_s;
  t.metrics_s += j.metrics_s;
  t.export_fk_s += j.export_fk_s;
  t.encode_s += j.encode_s;
  t.assemble_s += j.assemble_s;
  t.trajectory_s += j.trajectory_s;
  t.bvh_s += j.bvh_s;
  t.stats_s += j.stats_s;
  t.npz_s += j.npz_s;
  t.humanml3d_s += j.humanml3d_s;
  t.write_s += j.write_s;
  t.hash_check_s += j.hash_check_s;
  return t;
}

RunOutcome run_pipeline(const RunRequest& req) {
  try {
    return run(req);
  } catch (const std::exception& e) {
    RunOutcome outcome;
    outcome.config_errors.push_back({"", 0, 0, std::string("internal error: ") + e.what()});
    return outcome;
  } catch (...) {
    RunOutcome outcome;
    outcome.config_errors.push_back({"", 0, 0, "internal error"});
    return outcome;
  }
}

int run_exit_code(const RunOutcome& outcome) {
  if (!outcome.config_errors.empty()) return 2;
  const RunSummary& s = outcome.summary;
  if (s.interrupted) return 130;  // as a shell reports SIGINT
  return (s.failed > 0 || s.not_run > 0) ? 1 : 0;
}

}  // namespace footfall::pipeline
