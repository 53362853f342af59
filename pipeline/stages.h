// The flow graph's messages and stages (docs/pipeline.md):
//
//   ClipTask --ParseStage--> ParsedClip --ConvertStage--> ClipOutcome --RecordStage--> done
//
// ClipTask (pipeline/scan.h) names an input. ParseStage reads, validates, normalises and
// measures the source (or finds the clip up to date, incremental runs); ConvertStage
// retargets it to every target x method variant (a nested parallel_for) and writes the
// artefacts (pipeline/artefacts.h) and OUT/<id>/clip.json; RecordStage (serial) collects
// outcomes. Every stage turns any failure into a failed outcome: no exception leaves a
// node, and every task gives exactly one outcome.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <oneapi/tbb/enumerable_thread_specific.h>

#include "core/clip_stats.h"
#include "core/contacts.h"
#include "core/error.h"
#include "core/humanml3d.h"
#include "core/metrics.h"
#include "core/retarget.h"
#include "core/retarget_invariants.h"
#include "io/report/corpus_files.h"
#include "pipeline/config.h"
#include "pipeline/load_clip.h"
#include "pipeline/run.h"
#include "pipeline/scan.h"
#include "pipeline/targets.h"

namespace footfall::pipeline {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Everything the stages share, read-only while the graph runs.
struct RunContext {
  const RunConfig* cfg = nullptr;
  std::vector<ResolvedTarget> targets;
  std::vector<Variant> variants;
  core::MetricThresholds thresholds;
  std::filesystem::path out_dir;
  std::string fingerprint;
  std::string version;
  // The humanml3d artefact with proportions: uniform: the skeleton every clip is put on
  // (its prepare_run reads outputs.humanml3d.skeleton).
  std::optional<core::HumanMl3dOffsets> humanml3d_uniform;
};

// Writes bytes to OUT/rel (folders created) through io's safe write; adds the time to
// *write_s. Returns the file's manifest record.
core::Result<io::OutputFile> write_output(const RunContext& ctx, const std::string& rel, const std::string& bytes,
                                          double* write_s);
// The manifest record of OUT/rel as it is on disk.
core::Result<io::OutputFile> hash_output(const RunContext& ctx, const std::string& rel);

enum class ClipStatus { Converted, Failed, Skipped, NotRun };
// manifest.json's spelling: converted, failed, "skipped (up to date)", "not run (fail-fast)".
const char* status_name(ClipStatus s);
std::optional<ClipStatus> status_from(const std::string& name);

// What became of one clip: the message RecordStage collects.
struct ClipOutcome {
  ClipTask task;
  ClipStatus status = ClipStatus::Converted;
  std::string stage = "scan";  // the last stage reached
  std::optional<core::Error> error;
  io::ClipEntry entry;                      // the clip's manifest entry (clip.json)
  std::vector<core::RetargetStats> rows;    // one per target x method
  std::int64_t frames = 0;                  // source frames converted
  StageTimes times;
  Clock::time_point started{};              // when its parse began (limits.seconds_per_clip)

  // Marks the clip failed at stage with e (its file: the clip's, when e names none).
  void fail(std::string at, core::Error e);
};
using OutcomePtr = std::shared_ptr<ClipOutcome>;

// A source read and measured, on its way to ConvertStage. When outcome.status is not
// Converted the clip is done (failed or up to date) and carries no clip.
struct ParsedClip {
  ClipOutcome outcome;
  std::optional<LoadedClip> loaded;
  std::string skeleton_sha256;  // the ASF of an AMC clip
  core::ClipMetrics source_metrics;
  double ground_height_m = 0.0;
  // What every target of the clip shares, computed once: the joints whose globals the
  // metrics, the invariants and the trajectory read (core::metric_joints and
  // core::limb_vector_source_joints), the source's packed tracks of them, and the
  // limb-vector method's source side (core::prepare_limb_vector_source).
  std::vector<int> tracked_joints;
  int pelvis = 0;
  core::JointTracks source_tracks;
  core::LimbVectorSource limb_source;
};
using ParsedPtr = std::shared_ptr<ParsedClip>;

// The run's `limits:` (LimitsConfig) on a clip: LimitExceeded naming the clip's file and
// the limit, or nothing while the clip is within them.
std::optional<core::Error> over_frame_limit(const RunContext& ctx, const ClipOutcome& job, std::int64_t frames);
std::optional<core::Error> over_time_limit(const RunContext& ctx, const ClipOutcome& job);

struct ParseStage {
  const RunContext* ctx;
  ParsedPtr operator()(const ClipTask& task) const;
};

// One thread's buffers for ConvertStage's items, reused from item to item: once a thread
// has held a clip of some size, no item of a clip that size allocates whole-clip arrays.
// An item uses its thread's buffers from start to end without waiting on other tasks, so
// no other item can take them over in between.
struct ItemBuffers {
  core::RetargetResult result;
  core::RetargetScratch scratch;
  core::JointTracks tracks;  // the result's tracks of ParsedClip::tracked_joints
  core::ClipMetrics metrics;
  core::MetricsScratch metrics_scratch;
  core::RetargetInvariants invariants;
  core::GlobalPoses poses;  // every joint's globals: only for artefacts that need them
  bool poses_current = false;
};
using ItemBufferStore = tbb::enumerable_thread_specific<ItemBuffers>;

class ProgressReporter;  // pipeline/progress.h

struct ConvertStage {
  const RunContext* ctx;
  ItemBufferStore* buffers;
  ProgressReporter* progress;  // credited as each item finishes
  OutcomePtr operator()(const ParsedPtr& parsed) const;
};

// Serial: the only node that touches the results, the clip log and the stop flag.
struct RecordStage {
  std::vector<OutcomePtr>* results;
  ProgressReporter* progress;
  std::atomic<bool>* stop;
  bool fail_fast;
  std::FILE* log_json = nullptr;  // --log-json: one JSON line per clip, or null
  void operator()(OutcomePtr outcome) const;
};

}  // namespace footfall::pipeline
