#include "pipeline/artefacts.h"

#include <algorithm>

#include "io/exr/exr_multipart.h"

namespace footfall::pipeline {

// Each defined in its own file under pipeline/artefacts/.
const ArtefactWriter& tensor_artefact();
const ArtefactWriter& trajectory_artefact();
const ArtefactWriter& bvh_artefact();
const ArtefactWriter& stats_artefact();
const ArtefactWriter& npz_artefact();
const ArtefactWriter& humanml3d_artefact();

namespace {

// The registry: one line per artefact.
const ArtefactWriter* const kWriters[] = {
    &tensor_artefact(),
    &trajectory_artefact(),
    &bvh_artefact(),
    &stats_artefact(),
    &npz_artefact(),
    &humanml3d_artefact(),
};

}  // namespace

core::Result<std::string> ArtefactWriter::combine(const RunContext&, const ParsedClip& clip, std::span<const ItemFile>,
                                                  StageTimes*) const {
  return core::make_error(core::ErrorCode::Internal, clip.outcome.task.path, 0, 0,
                          "artefact '" + std::string(name()) + "' has no per-clip file");
}

core::Result<std::vector<PreparedFile>> ArtefactWriter::prepare_files(const ArtefactInput& in,
                                                                       StageTimes* times) const {
  auto file = prepare(in, times);
  if (!file.ok()) return file.error();
  std::vector<PreparedFile> out;
  out.push_back(std::move(*file));
  return out;
}

void ArtefactWriter::prepare_run(RunContext&, std::vector<ConfigError>*) const {}

core::Status ArtefactWriter::finish_corpus(const RunContext&, std::span<const OutcomePtr>, StageTimes*) const {
  return core::Ok{};
}

bool artefact_wanted(const RunConfig& cfg, const ArtefactWriter& writer) {
  const auto& names = cfg.outputs.artefacts;
  return std::find(names.begin(), names.end(), writer.name()) != names.end();
}

void prepare_artefacts(RunContext& ctx, std::vector<ConfigError>* errors) {
  for (const ArtefactWriter* w : kWriters)
    if (artefact_wanted(*ctx.cfg, *w)) w->prepare_run(ctx, errors);
}

std::vector<core::Status> finish_artefacts(const RunContext& ctx, std::span<const OutcomePtr> corpus, StageTimes* times) {
  std::vector<core::Status> out;
  for (const ArtefactWriter* w : kWriters)
    if (artefact_wanted(*ctx.cfg, *w)) out.push_back(w->finish_corpus(ctx, corpus, times));
  return out;
}

core::Result<std::string> join_exr_items(const ParsedClip& clip, std::span<const ItemFile> items, const char* what,
                                         StageTimes* times) {
  const auto t0 = Clock::now();
  std::vector<io::NamedExr> parts;
  parts.reserve(items.size());
  for (const ItemFile& item : items) parts.push_back({item.name, item.bytes});
  auto bytes = io::assemble_multipart_exr(parts);
  times->assemble_s += seconds_since(t0);
  if (!bytes.ok()) {
    core::Error e = bytes.error();
    e.file = clip.outcome.task.path;
    e.message = std::string(what) + ": " + e.message;
    return e;
  }
  return std::move(*bytes);
}

core::Error item_error(const ArtefactInput& in, std::string_view what, core::Error e) {
  e.file = in.clip.outcome.task.path;
  e.message = "target '" + in.target.name + "', " + in.variant.label + ": " + std::string(what) + ": " + e.message;
  return e;
}

const core::GlobalPoses& ArtefactInput::poses() const {
  if (!buffers.poses_current) {
    core::forward_kinematics(buffers.result.skeleton, buffers.result.motion, &buffers.poses);
    buffers.poses_current = true;
  }
  return buffers.poses;
}

std::span<const ArtefactWriter* const> artefact_writers() { return kWriters; }

const ArtefactWriter* find_artefact_writer(std::string_view name) {
  for (const ArtefactWriter* w : kWriters)
    if (w->name() == name) return w;
  return nullptr;
}

std::vector<std::string> default_artefacts() {
  std::vector<std::string> out;
  for (const ArtefactWriter* w : kWriters)
    if (w->on_by_default()) out.emplace_back(w->name());
  return out;
}

std::vector<std::string> artefact_names() {
  std::vector<std::string> out;
  for (const ArtefactWriter* w : kWriters) out.emplace_back(w->name());
  return out;
}

}  // namespace footfall::pipeline
