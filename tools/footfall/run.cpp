// footfall run CONFIG: convert a whole library as the config says (pipeline/run.h).
#include <unistd.h>

#include <atomic>
#include <csignal>

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/schema.h"
#include "pipeline/config.h"
#include "pipeline/run.h"
#include "pipeline/shard.h"
#include "tools/footfall/command.h"
#include "tools/footfall/tidy_notes.h"

namespace footfall::cli {
namespace {

struct RunArgs {
  std::string config;
  std::vector<std::string> inputs;
  std::vector<std::string> only;
  std::string out;
  int threads = -1;
  bool fail_fast = false;
  bool incremental = false;
  bool keep_stale = false;
  bool print_config = false;
  std::string shard;    // I/N
  std::string balance;  // how clips are assigned to shards
  std::string log_json;
  double progress_every_s = 10.0;  // progress lines when stderr is not a terminal
};

// Ctrl-C: the first stops scheduling clips (those in flight finish, then the run says how
// to resume); a second one ends the process at once.
std::atomic<bool> g_interrupt{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_interrupt(int) {
  g_interrupt.store(true);
  std::signal(SIGINT, SIG_DFL);
}

// The command line that resumes this run: the same config, inputs and output, incremental.
std::string resume_command(const RunArgs& args) {
  std::string cmd = "footfall run " + args.config;
  for (const std::string& in : args.inputs) cmd += " --input " + in;
  if (!args.out.empty()) cmd += " --out " + args.out;
  if (args.threads >= 0) cmd += " --threads " + std::to_string(args.threads);
  if (!args.shard.empty()) cmd += " --shard " + args.shard;
  if (!args.balance.empty()) cmd += " --balance " + args.balance;
  return cmd + " --incremental";
}

// The --shard and --balance options, checked before anything else; false: a usage error,
// printed.
bool read_shard_options(const RunArgs& args, std::optional<pipeline::ShardSpec>* shard) {
  const auto refuse = [](const std::string& message) {
    std::cerr << "footfall run: " << message << "\n";
    return false;
  };
  if (args.shard.empty()) {
    return args.balance.empty() || refuse("--balance needs --shard");
  }
  pipeline::ShardSpec spec;
  if (auto problem = pipeline::parse_shard(args.shard, &spec)) return refuse(*problem);
  if (!args.balance.empty()) {
    const auto balance = core::parse_enum<pipeline::ShardBalance>(pipeline::kShardBalanceNames, args.balance);
    if (!balance) {
      return refuse("--balance must be one of " +
                    core::enum_names_text<pipeline::ShardBalance>(pipeline::kShardBalanceNames) + "; got '" +
                    args.balance + "'");
    }
    spec.balance = *balance;
  }
  if (!args.only.empty()) {
    return refuse("--only and --shard do not go together: re-run single clips in the folder the shards were merged "
                  "into");
  }
  *shard = spec;
  return true;
}

int run_command(const RunArgs& args) {
  std::optional<pipeline::ShardSpec> shard;
  if (!read_shard_options(args, &shard)) return 2;
  pipeline::LoadedConfig loaded = pipeline::load_config_file(args.config);
  if (!loaded.errors.empty()) {
    std::cerr << pipeline::format_config_errors(args.config, loaded.errors);
    return 2;
  }
  pipeline::RunConfig& cfg = loaded.config;
  pipeline::apply_cli_overrides(cfg, args.inputs, args.out,
                                args.threads >= 0 ? std::optional<int>(args.threads) : std::nullopt);
  if (args.fail_fast) cfg.run.fail_fast = true;
  if (args.incremental) cfg.run.incremental = true;
  if (args.print_config) {
    std::cout << pipeline::to_yaml(cfg);
    return 0;
  }

  pipeline::RunRequest req;
  req.config = cfg;
  req.only = args.only;
  req.progress = isatty(2) != 0 ? pipeline::ProgressMode::Terminal : pipeline::ProgressMode::Lines;
  req.progress_interval_s = args.progress_every_s;
  req.log_json = args.log_json;
  req.interrupt = &g_interrupt;
  std::signal(SIGINT, &on_interrupt);
  req.keep_stale = args.keep_stale;
  req.shard = shard;
  req.footfall_version = FOOTFALL_VERSION;
  req.config_arg = args.config;
  req.input_args = args.inputs;
  const pipeline::RunOutcome outcome = pipeline::run_pipeline(req);
  std::signal(SIGINT, SIG_DFL);
  if (!outcome.config_errors.empty()) {
    std::cerr << pipeline::format_config_errors(args.config, outcome.config_errors);
    return 2;
  }
  const pipeline::RunSummary& s = outcome.summary;
  for (const pipeline::ClipFailure& f : s.failures) std::cerr << core::format_error(f.error) << "\n";
  print_stale_kept("run", s.out_dir, s.stale_files_kept);
  const std::string tidied = tidied_note(s.stale_files_removed, s.temp_files_removed);
  std::cerr << fmt::format("footfall run: {} clips: {} converted, {} up to date, {} failed, {} not run; {} outputs "
                           "in {:.2f} s{} -> {}\n",
                           s.clips, s.converted, s.skipped, s.failed, s.not_run, s.outputs, s.wall_s, tidied,
                           s.corpus_files_written ? s.out_dir + "/manifest.json"
                                                  : s.out_dir + " (no earlier manifest.json and summary.csv there to "
                                                                "merge --only into: corpus files not written)");
  if (s.interrupted) {
    std::cerr << "footfall run: interrupted; the clips that finished are kept and the corpus files are those of the "
                 "last complete run. Resume with:\n  "
              << resume_command(args) << "\n";
  }
  return pipeline::run_exit_code(outcome);
}

const Registrar kRun{
    "run", "Convert a whole library as a config says (manifest, summary, report, exports)",
    [](CLI::App& sub) -> RunFn {
      auto args = std::make_shared<RunArgs>();
      sub.footer(
          "Exit codes: 0 every clip converted (or up to date); 1 some clips failed (listed with\n"
          "file:line:col errors on stderr and in OUT/report.md); 2 config or usage error, nothing done;\n"
          "130 interrupted (Ctrl-C: clips in flight finish; the run prints the --incremental command that resumes).\n"
          "Outputs (outputs.layout per-clip, the default): OUT/<clip id>/{motion.exr,trajectory.exr,stats.json}\n"
          "holding every target x method, and OUT/<clip id>/<target>/<method>/retargeted.bvh; per-item:\n"
          "OUT/<clip id>/<target>/<method>/{motion.exr,trajectory.exr,retargeted.bvh,stats.json}. Always\n"
          "OUT/manifest.json, OUT/summary.csv, OUT/report.md, OUT/run-log.json (timings). See docs/pipeline.md.");
      sub.add_option("config", args->config, "Run configuration (YAML; configs/reference.yaml documents every key)")
          ->required();
      sub.add_option("--input", args->inputs, "Input folder; replaces the config's inputs.roots (repeatable)");
      sub.add_option("--out", args->out, "Output folder; replaces the config's outputs.dir");
      sub.add_option("--threads", args->threads, "Worker threads (0 = all hardware threads); replaces run.threads")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--only", args->only,
                     "Run only this input file (repeatable; it must be a clip of the corpus). Its results are "
                     "merged into OUT's manifest.json, summary.csv and report.md; with no manifest in OUT these "
                     "are not written");
      sub.add_flag("--fail-fast", args->fail_fast, "Stop scheduling clips after the first failure (exit 1)");
      sub.add_flag("--incremental", args->incremental,
                   "Skip clips whose input, config fingerprint and outputs are unchanged (run.incremental)");
      sub.add_flag("--keep-stale", args->keep_stale,
                   "Keep the outputs the previous manifest listed that this run does not write (default: a "
                   "full run removes them, so OUT holds only what manifest.json lists)");
      sub.add_option("--shard", args->shard,
                     "Convert only shard I of N (I from 0, e.g. 2/4: a Slurm array task id or a Kubernetes "
                     "completion index) into OUT; join the N shards' folders with footfall merge (docs/cluster.md)");
      sub.add_option("--balance", args->balance,
                     "With --shard: how clips are assigned to shards: id (the default: by a hash of the clip id, so "
                     "adding clips moves no other) or frames (about equal frame counts, for a fixed corpus)");
      sub.add_flag("--print-config", args->print_config, "Print the effective config as YAML and exit");
      sub.add_option("--log-json", args->log_json,
                     "Write one JSON line per clip as it finishes (id, status, stage, frames, seconds, error)");
      sub.add_option("--progress-every", args->progress_every_s,
                     "Seconds between progress lines when stderr is not a terminal (default 10)")
          ->check(CLI::Range(0.05, 86400.0));
      return [args] { return run_command(*args); };
    }};

}  // namespace
}  // namespace footfall::cli
