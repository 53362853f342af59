// Output artefacts plug in here: one ArtefactWriter per artefact, each in its own file
// under pipeline/artefacts/, and one registration line in pipeline/artefacts.cpp. The
// config's `outputs.artefacts` names them; ConvertStage calls them for every clip x target
// x method and writes what they prepare under OUT/<clip>/<target>/<method>/.
//
// Two phases keep a failed clip free of artefacts: every artefact of an item is prepared
// (encoded and checked in memory) first, and files are written only when all are ready.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/clip_stats.h"
#include "core/error.h"
#include "pipeline/retarget_clip.h"
#include "pipeline/stages.h"

namespace footfall::pipeline {

// One clip x target x method, retargeted and measured.
struct ArtefactInput {
  const RunContext& ctx;
  const ParsedClip& clip;
  const ResolvedTarget& target;
  const Variant& variant;
  const RetargetRun& run;             // result, poses, metrics, invariants
  const core::RetargetStats& stats;   // the item's statistics record
};

// What a writer made ready: the file's bytes, or (for a file drawn as it is written, such
// as the trajectory image) a function that writes it to the path it is given.
struct PreparedFile {
  std::string file_name;  // e.g. "motion.exr"
  std::string bytes;
  std::function<core::Status(const std::string& path)> write;  // set: streamed, bytes unused
};

class ArtefactWriter {
 public:
  virtual ~ArtefactWriter() = default;
  // The config's spelling (outputs.artefacts), e.g. "tensor".
  virtual std::string_view name() const = 0;
  // Prepares the artefact; adds the time spent to its field of *times. Errors name the
  // clip's file and say which target and method.
  virtual core::Result<PreparedFile> prepare(const ArtefactInput& in, StageTimes* times) const = 0;
};

// Every registered artefact, in registration order (the order outputs are listed in).
std::span<const ArtefactWriter* const> artefact_writers();
// The writer named name, or nullptr.
const ArtefactWriter* find_artefact_writer(std::string_view name);
// Every registered name, in order: the default of outputs.artefacts.
std::vector<std::string> artefact_names();

}  // namespace footfall::pipeline
