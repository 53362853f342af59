// Output artefacts plug in here: one ArtefactWriter per artefact, each in its own file
// under pipeline/artefacts/, and one registration line in pipeline/artefacts.cpp. The
// config's `outputs.artefacts` names them; ConvertStage calls them for every clip x target
// x method and writes what they prepare under OUT/<clip>/<target>/<method>/.
//
// Two phases keep a failed clip free of artefacts: every artefact of an item is prepared
// (encoded and checked in memory) first, and files are written only when all are ready.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/clip_stats.h"
#include "core/error.h"
#include "pipeline/retarget_clip.h"
#include "pipeline/stages.h"

namespace footfall::pipeline {

// One clip x target x method, retargeted and measured, in its thread's buffers.
struct ArtefactInput {
  const RunContext& ctx;
  const ParsedClip& clip;
  const ResolvedTarget& target;
  const Variant& variant;
  const core::RetargetStats& stats;   // the item's statistics record
  ItemBuffers& buffers;               // result, tracks, metrics, invariants

  const core::RetargetResult& result() const { return buffers.result; }
  const core::ClipMetrics& metrics() const { return buffers.metrics; }
  // The result's globals of clip.tracked_joints (pelvis, foot points, hips, ankles).
  const core::JointTracks& tracks() const { return buffers.tracks; }
  // Every joint's globals of the result: forward kinematics on the first call of the item,
  // into the thread's buffers. Only artefacts that need every joint should ask.
  const core::GlobalPoses& poses() const;
};

// What a writer made ready: the file's name and bytes.
struct PreparedFile {
  std::string file_name;  // e.g. "motion.exr"
  std::string bytes;
  // A file outside the item's folder: its path relative to OUT ('/' separated), e.g.
  // "humanml3d/joints/<id>.npy". Empty: OUT/<id>/<target>/<method>/<file_name>.
  std::string out_path = {};
};

// One item's prepared file, on its way into the clip's file (per-clip layout).
struct ItemFile {
  std::string name;   // "<target>/<method>": the item's folder in the per-item layout
  std::string bytes;  // what prepare gave
  const core::RetargetStats* stats = nullptr;  // the item's statistics record
};

class ArtefactWriter {
 public:
  virtual ~ArtefactWriter() = default;
  // The config's spelling (outputs.artefacts), e.g. "tensor".
  virtual std::string_view name() const = 0;
  // Whether the default outputs.artefacts lists it (opt-in artefacts say false).
  virtual bool on_by_default() const { return true; }
  // Prepares the artefact; adds the time spent to its field of *times. Errors name the
  // clip's file and say which target and method. In the per-clip layout combine() joins
  // the bytes of an artefact with a clip_file().
  virtual core::Result<PreparedFile> prepare(const ArtefactInput& in, StageTimes* times) const = 0;
  // An artefact of several files per item prepares them all here (default: prepare()'s
  // one). Only artefacts without a clip_file() may give more than one.
  virtual core::Result<std::vector<PreparedFile>> prepare_files(const ArtefactInput& in, StageTimes* times) const;
  // The per-clip layout's file (OUT/<id>/<clip_file>), or "" for an artefact that stays a
  // file per target x method in every layout.
  virtual std::string_view clip_file() const { return {}; }
  // Per-clip layout: the clip's file from its items' prepared files, in the run's target x
  // method order. Called once per clip, after every item is ready. Errors name the clip's
  // file (clip.outcome.task.path).
  virtual core::Result<std::string> combine(const RunContext& ctx, const ParsedClip& clip,
                                            std::span<const ItemFile> items, StageTimes* times) const;

  // Before the graph: what the artefact needs resolved once per run (files its settings
  // name) goes into ctx; problems are config errors. Default: nothing.
  virtual void prepare_run(RunContext& ctx, std::vector<ConfigError>* errors) const;
  // After every clip, before manifest.json: the artefact's corpus-level files. corpus holds
  // every clip the corpus files describe (this run's and those an --only run carries over),
  // in no promised order (sort for output); the per-item files of its converted and
  // up-to-date clips are on disk, so an incremental run can read them back. Runs once, on
  // one thread; an error is reported as a failure of the run (exit 1). Default: nothing.
  virtual core::Status finish_corpus(const RunContext& ctx, std::span<const OutcomePtr> corpus,
                                     StageTimes* times) const;
};

// Every configured artefact's prepare_run, in registration order.
void prepare_artefacts(RunContext& ctx, std::vector<ConfigError>* errors);
// Every configured artefact's finish_corpus, in registration order: one status each.
std::vector<core::Status> finish_artefacts(const RunContext& ctx, std::span<const OutcomePtr> corpus, StageTimes* times);
// Whether outputs.artefacts lists the writer.
bool artefact_wanted(const RunConfig& cfg, const ArtefactWriter& writer);

// An item's artefact error as prepare() returns it: the clip's file, and the message
// prefixed "target '<name>', <method>: <what>: ".
core::Error item_error(const ArtefactInput& in, std::string_view what, core::Error e);

// combine() of an EXR artefact: the items' files as one multi-part file, each item's parts
// renamed "<item name>/<part>" and their compressed chunks copied as they are (no
// re-encoding; io/exr/exr_multipart.h). what names the artefact in errors ("motion
// tensors"); the time goes to times->assemble_s.
core::Result<std::string> join_exr_items(const ParsedClip& clip, std::span<const ItemFile> items, const char* what,
                                         StageTimes* times);

// Every registered artefact, in registration order (the order outputs are listed in).
std::span<const ArtefactWriter* const> artefact_writers();
// The writer named name, or nullptr.
const ArtefactWriter* find_artefact_writer(std::string_view name);
// Every registered name, in order (default_artefacts() in config.h: those on by default).
std::vector<std::string> artefact_names();

}  // namespace footfall::pipeline
