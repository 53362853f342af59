// `footfall run`: a whole library through scan -> parse -> normalise -> retarget -> metrics
// -> export -> record, as a oneTBB flow graph (docs/pipeline.md has the picture).
//
// Before any work: the targets are resolved (presets, specs, seeded samples, target
// skeleton files loaded and normalised) and every input root is checked. A problem there
// is a config error: run_pipeline returns it and has written nothing, not even OUT.
//
// Then, per clip (one graph message each; at most run.max_clips_in_flight at once):
//   parse     read, build, legs, trim, normalise (load_clip), resample (normalise.resample_fps),
//             source metrics and contacts;
//   convert   for every target x method (x ground-match variant of limb-vector), in a
//             nested tbb::parallel_for: target skeleton, retarget, forward kinematics,
//             distortion metrics and invariants, then the artefacts under
//             OUT/<clip id>/<target>/<method>/: motion.exr, trajectory.exr, retargeted.bvh,
//             stats.json; finally OUT/<clip id>/clip.json, the clip's manifest entry;
//   record    (serial) collects outcomes, drives progress, counts.
// A failing clip never stops the others (unless run.fail_fast); no exception leaves a node.
// After the graph: OUT/manifest.json, OUT/summary.csv, OUT/report.md (all deterministic:
// byte-identical whatever the thread count) and OUT/run-log.json (timings, host, threads:
// the only file that differs between runs). Every file is written under a temporary name
// and renamed when complete (io/file_bytes.h: never over a directory, device or FIFO; a
// symbolic link is written through).
//
// The output tree (pipeline/output_tree.h): before the graph, the temporary files that
// interrupted runs left under OUT are removed. A full run (no --only, no clip left unrun by
// fail_fast) then removes, before writing the new manifest, the outputs the previous
// manifest listed that the new one does not (unless keep_stale), and the folders that
// emptied; any other run lists them in the manifest's "stale" array, for a later full run
// to remove: manifest.json is the truth about the tree. Only files an earlier manifest
// lists, still holding the recorded bytes, are ever removed; a user's own files stay.
//
// --only re-runs some clips of the corpus: with an earlier manifest in OUT (written with the
// same config fingerprint, else a config error), its other clips are carried over and the
// corpus files are rewritten for the whole corpus; without one, the corpus files are not
// written at all. Stale outputs are never removed by an --only run.
//
// --shard I/N (RunRequest::shard, pipeline/shard.h) keeps shard I's clips of the scanned
// corpus; its manifest records the shard, and `footfall merge` (pipeline/merge.h) joins the
// shards' folders into one tree. An --only run into a shard's folder is a config error.
//
// Clip ids (pipeline/scan.h has the full rule): the input's path relative to its root
// without the extension ('/' separated); with several roots, prefixed by the root folder's
// name (with parent folders when two roots share a name); every component made safe as a
// folder name ('.', '..', unsafe characters and Footfall's own file names never survive),
// so OUT/<id> always lies inside OUT; unique ignoring case, a clash giving the later file a
// "~<8 hex digits>" suffix from the hash of its own relative path. A run that matches no
// clip is a config error. Method folders: copy, root-scale, limb-vector-robust,
// limb-vector-paper.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "pipeline/config.h"
#include "pipeline/shard.h"

namespace footfall::pipeline {

// How a run shows its progress on stderr (RunRequest::progress).
enum class ProgressMode { Off, Terminal, Lines };

struct RunRequest {
  RunConfig config;                 // validated, with CLI overrides applied
  std::vector<std::string> only;    // input files to run (absolute, or relative to the
                                    // working directory); empty = every scanned file
  // Progress on stderr: Terminal, one updating line (within a clip too); Lines, a plain
  // line every progress_interval_s (logs, batch jobs); Off.
  ProgressMode progress = ProgressMode::Off;
  double progress_interval_s = 10.0;
  // --log-json: one JSON object per line for each clip as it finishes ("event": "clip", id,
  // input, status, stage, frames, outputs, seconds, error). Opened before any work;
  // empty = none.
  std::string log_json;
  // Set (by a signal handler, say) to stop scheduling clips: those in flight finish, the
  // corpus files are not written, RunSummary::interrupted says so, and --incremental
  // resumes. Null = never.
  const std::atomic<bool>* interrupt = nullptr;
  bool keep_stale = false;          // keep outputs the previous manifest listed and this run
                                    // does not (default: a full run removes them)
  // Convert only this shard's clips of the corpus (pipeline/shard.h); the manifest records
  // the shard. nullopt = every clip.
  std::optional<ShardSpec> shard;
  std::string footfall_version = "0.0.0";  // written into every tensor header
  // How the run was started, for the report's re-run commands: the config path and the
  // --input folders exactly as given on the command line.
  std::string config_arg;
  std::vector<std::string> input_args;
};

// Thread-seconds spent per stage, summed over every clip (and target), for the benchmark.
struct StageTimes {
  double parse_s = 0.0;      // read + build + legs + trim + normalise + FK + floor
  double resample_s = 0.0;
  double source_metrics_s = 0.0;
  double retarget_s = 0.0;   // target skeleton + retarget (+ the tracks the metrics read)
  double metrics_s = 0.0;    // measure_retarget + measure_invariants
  double export_fk_s = 0.0;  // every joint's globals, for the artefacts that need them (tensor)
  double encode_s = 0.0;     // motion tensor EXR encode (in memory)
  double assemble_s = 0.0;   // per-clip layout: joining the items' EXR parts into the clip's files
  double bvh_s = 0.0;        // retargeted BVH text
  double stats_s = 0.0;      // stats JSON text
  double npz_s = 0.0;        // npz arrays and archive (in memory)
  double humanml3d_s = 0.0;  // humanml3d: 20 fps joints and features per item, the corpus files
  double trajectory_s = 0.0; // trajectory image: render, EXR encode and write
  double write_s = 0.0;      // writing files and hashing them
  double hash_check_s = 0.0; // incremental: checking previous outputs
};
// Adds every stage's time of b to a.
StageTimes& operator+=(StageTimes& a, const StageTimes& b);

struct ClipFailure {
  std::string id;
  std::string path;   // the input file
  std::string stage;  // parse, resample, metrics, target, retarget, export, internal
  core::Error error;
};

struct RunSummary {
  int clips = 0;        // inputs scanned (after --only)
  int converted = 0;
  int skipped = 0;      // up to date (run.incremental)
  int failed = 0;
  int not_run = 0;      // never started because of fail_fast
  int outputs = 0;      // clip x target x method results written
  std::int64_t frames = 0;          // source frames converted (after resampling)
  std::int64_t target_frames = 0;   // frames x (target, method) results
  std::vector<ClipFailure> failures;  // sorted by clip id
  StageTimes times;
  double wall_s = 0.0;
  std::string out_dir;
  // false: an --only run with no earlier manifest to merge into; manifest.json, summary.csv,
  // report.md and run-log.json were not written.
  bool corpus_files_written = true;
  int temp_files_removed = 0;   // left by interrupted runs
  int stale_files_removed = 0;  // listed by the previous manifest, not by this one
  std::vector<std::string> stale_files_kept;  // stale, but changed since Footfall wrote them
  bool interrupted = false;  // RunRequest::interrupt was set: some clips were not run
};

struct RunOutcome {
  std::vector<ConfigError> config_errors;  // non-empty: nothing was done or written
  RunSummary summary;
};

// Runs the request. Never throws (an internal failure becomes a failed clip or, before
// the graph, a config error with key path "").
RunOutcome run_pipeline(const RunRequest& request);

// 0: every clip converted or up to date; 1: some clips failed or were not run; 2: a
// config error.
int run_exit_code(const RunOutcome& outcome);

}  // namespace footfall::pipeline
