// footfall merge OUT SHARD_OUT...: join the folders of a sharded run (pipeline/merge.h).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "pipeline/merge.h"
#include "tools/footfall/command.h"
#include "tools/footfall/tidy_notes.h"

namespace footfall::cli {
namespace {

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

int merge_command(const MergeArgs& args) {
  pipeline::MergeRequest req;
  req.out = args.out;
  req.shards = args.shards;
  req.footfall_version = FOOTFALL_VERSION;
  const pipeline::MergeOutcome m = pipeline::run_merge(req);
  for (const std::string& e : m.errors) std::cerr << "footfall merge: error: " << e << "\n";
  if (!m.errors.empty()) {
    std::cerr << "footfall merge: nothing written\n";
    return pipeline::merge_exit_code(m);
  }
  for (const core::Error& e : m.file_errors) std::cerr << core::format_error(e) << "\n";
  print_stale_kept("merge", m.out_dir, m.stale_files_kept);
  const std::string tidied = tidied_note(m.stale_files_removed, m.temp_files_removed);
  std::cerr << fmt::format("footfall merge: {} shards, {} clips: {} converted, {} up to date, {} failed, {} not run; "
                           "{} files copied, {} already there{} in {:.2f} s -> {}\n",
                           args.shards.size(), m.clips, m.converted, m.skipped, m.failed, m.not_run, m.files_copied,
                           m.files_unchanged, tidied, m.wall_s,
                           m.file_errors.empty() ? m.out_dir + "/manifest.json"
                                                 : m.out_dir + " (files could not be copied: corpus files not written)");
  return pipeline::merge_exit_code(m);
}

const Registrar kMerge{
    "merge", "Join the output folders of a sharded run (footfall run --shard I/N) into one tree",
    [](CLI::App& sub) -> RunFn {
      auto args = std::make_shared<MergeArgs>();
      sub.footer(
          "Checks that the shards are the N parts of one run (same Footfall version, config fingerprint, shard\n"
          "count and corpus; every shard once; no clip twice), copies every clip's files into OUT (each checked\n"
          "against the SHA-256 its shard's manifest records) and writes OUT/manifest.json, summary.csv and\n"
          "report.md: byte-identical to a single run's into OUT. OUT/run-log.json holds the timings.\n"
          "Exit codes: 0 every clip converted; 1 some clips failed (OUT/report.md lists them) or a file could\n"
          "not be copied; 2 the shards do not fit together, nothing written. See docs/cluster.md.");
      sub.add_option("out", args->out, "Output folder of the merged corpus (not a shard folder, nor holding one)")
          ->required();
      sub.add_option("shards", args->shards, "The output folders of the N shards, in any order")->required();
      return [args] { return merge_command(*args); };
    }};

}  // namespace
}  // namespace footfall::cli
