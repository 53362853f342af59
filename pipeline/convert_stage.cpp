// ConvertStage: ParsedClip -> ClipOutcome. Retargets the clip to every target x method
// variant (a nested parallel_for: fan-out stays inside the clip), measures each result,
// has the artefact writers (pipeline/artefacts.h) prepare their files, writes them, and
// writes OUT/<id>/clip.json last. A failed clip leaves no artefacts.
#include <algorithm>
#include <limits>

#include <fmt/format.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "core/proportions.h"
#include "pipeline/artefacts.h"
#include "pipeline/progress.h"
#include "pipeline/retarget_clip.h"
#include "pipeline/stages.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;

// What one (target, variant) item produced.
struct ItemResult {
  std::optional<core::Error> error;
  std::string stage;
  core::RetargetStats row;
  std::vector<io::OutputFile> outputs;
  std::vector<std::string> written;  // paths (relative to OUT) this run wrote for the item
  // Per-clip layout: what the item prepared for the clip's files, by writer index.
  std::vector<std::pair<size_t, std::string>> held;
  StageTimes times;
};

bool in_clip_file(const RunContext& ctx, const ArtefactWriter& w) {
  return ctx.cfg->outputs.layout == OutputLayout::PerClip && !w.clip_file().empty();
}

bool wanted(const RunContext& ctx, const ArtefactWriter& w) { return artefact_wanted(*ctx.cfg, w); }

// The target's skeleton for this clip: its proportions, or those a target file has
// against this source.
core::Result<core::Skeleton> target_skeleton(const LoadedClip& lc, const ResolvedTarget& target) {
  core::BodyProportions proportions;
  if (target.proportions) {
    proportions = *target.proportions;
  } else {
    auto p = core::proportions_from_skeleton(lc.clip.skeleton, lc.legs, target.skeleton, target.legs);
    if (!p.ok()) return p.error();
    proportions = *p;
  }
  return core::apply_proportions(lc.clip.skeleton, lc.legs, proportions);
}

// The first non-finite global of the result's tracks, as an error naming the clip's file
// and frame; nullopt when all are finite. The tracks hold the joints whose locals the
// retargeting changes (hips, knees through the ankles, ankles, the root through the pelvis)
// or that descend from them, so a non-finite value it made shows here; every other local
// is the source's, which the load checked.
std::optional<core::Error> find_non_finite_track(const RunContext& ctx, const ParsedClip& clip,
                                                 const ResolvedTarget& target, const Variant& variant,
                                                 const core::RetargetResult& res, const core::JointTracks& tracks) {
  for (int f = 0; f < tracks.num_frames; ++f) {
    for (int slot = 0; slot < tracks.num_slots(); ++slot) {
      const Eigen::Vector3d& p = tracks.position(f, slot);
      const Eigen::Quaterniond& q = tracks.rotation(f, slot);
      if (p.allFinite() && q.coeffs().allFinite()) continue;
      return core::make_error(
          core::ErrorCode::Internal, clip.outcome.task.path, 0, 0,
          fmt::format("target '{}', {}: {}: retargeted joint '{}' is at ({:.6g}, {:.6g}, {:.6g}) m", target.name,
                      variant.label, frame_label(*clip.loaded, f, ctx.cfg->normalise.resample_fps.has_value()),
                      res.skeleton.joints[static_cast<size_t>(tracks.joints[static_cast<size_t>(slot)])].name, p.x(),
                      p.y(), p.z()));
    }
  }
  return std::nullopt;
}

// Retargets and measures one item into the thread's buffers (the fast path: the clip's
// shared source side, packed tracks of only the joints the metrics and invariants read, no
// per-item allocation once the buffers have held a clip this size); fills out->row. False
// on failure (out->error set).
bool retarget_item(const RunContext& ctx, const ParsedClip& clip, const ResolvedTarget& target,
                   const Variant& variant, ItemBuffers& b, ItemResult* out) {
  const LoadedClip& lc = *clip.loaded;
  const ClipTask& task = clip.outcome.task;
  b.poses_current = false;
  out->stage = "target";
  auto t0 = Clock::now();
  auto skeleton = target_skeleton(lc, target);
  if (!skeleton.ok()) {
    out->error = skeleton.error();
    return false;
  }
  out->stage = "retarget";
  core::RetargetOptions options;
  options.method = variant.method;
  options.ground_match = variant.ground;
  options.ground_height_m = clip.ground_height_m;
  options.anchor_first_frame = ctx.cfg->retarget.anchor_first_frame;
  const core::Status st = core::retarget_into(lc.clip, lc.legs, *skeleton, options, &b.result, &b.scratch,
                                              &clip.limb_source, clip.tracked_joints, &b.tracks);
  if (!st.ok()) {
    core::Error e = st.error();
    if (e.file.empty()) e.file = task.path;
    out->error = std::move(e);
    return false;
  }
  out->times.retarget_s += seconds_since(t0);
  // The retargeted motion must be finite, as the source is: a fault here is a bug, named
  // with the clip's file and frame, and stops the item before anything is written.
  if (auto fault = find_non_finite_track(ctx, clip, target, variant, b.result, b.tracks)) {
    out->error = std::move(*fault);
    return false;
  }

  out->stage = "metrics";
  t0 = Clock::now();
  core::RetargetReference reference;
  reference.scale = b.result.scale;
  reference.ground_height_m = clip.ground_height_m;
  core::measure_retarget_into(clip.source_tracks, clip.source_metrics.contacts, b.tracks,
                              lc.clip.motion.frame_time_s, clip.pelvis, reference, ctx.thresholds, &b.metrics,
                              &b.metrics_scratch);
  core::measure_invariants_into(clip.source_tracks, b.tracks, lc.legs, b.result, clip.ground_height_m,
                                &b.invariants);
  out->times.metrics_s += seconds_since(t0);
  out->row = core::summarise_retarget({task.id, task.rel_path, lc.sha256, target.name, target.spec}, options,
                                      lc.clip.skeleton, lc.legs, b.result, clip.source_metrics, b.metrics,
                                      b.invariants.summary);
  return true;
}

// Prepares every configured artefact of the item, then writes them (in registration
// order, which is the order they are listed in); in the per-clip layout the files that go
// into the clip's files are held for write_clip_files instead.
void export_item(const ArtefactInput& in, const std::string& dir, ItemResult* out) {
  out->stage = "export";
  std::vector<PreparedFile> ready;
  const auto& writers = artefact_writers();
  for (size_t w = 0; w < writers.size(); ++w) {
    if (!wanted(in.ctx, *writers[w])) continue;
    auto files = writers[w]->prepare_files(in, &out->times);
    if (!files.ok()) {
      out->error = files.error();
      return;
    }
    for (PreparedFile& file : *files) {
      if (in_clip_file(in.ctx, *writers[w])) {
        out->held.emplace_back(w, std::move(file.bytes));
      } else {
        ready.push_back(std::move(file));
      }
    }
  }
  for (PreparedFile& file : ready) {
    const std::string rel = file.out_path.empty() ? dir + file.file_name : file.out_path;
    auto f = write_output(in.ctx, rel, file.bytes, &out->times.write_s);
    std::string().swap(file.bytes);
    if (!f.ok()) {
      out->error = f.error();
      return;
    }
    out->written.push_back(rel);
    out->outputs.push_back(std::move(*f));
  }
  out->stage = "record";
}

void convert_item(const RunContext& ctx, const ParsedClip& clip, const ResolvedTarget& target, const Variant& variant,
                  ItemBuffers& buffers, ItemResult* out) {
  if (auto e = over_time_limit(ctx, clip.outcome)) {
    out->error = std::move(e);
    out->stage = "limits";
    return;
  }
  if (!retarget_item(ctx, clip, target, variant, buffers, out)) return;
  const ArtefactInput in{ctx, clip, target, variant, out->row, buffers};
  export_item(in, clip.outcome.task.id + "/" + target.name + "/" + variant.label + "/", out);
}

// A failed clip leaves no artefacts: what its targets wrote in this run before the
// failure goes again, with the folders that leaves empty (up to OUT). What an earlier run
// wrote for it is the stale-output housekeeping's (output_tree.h), which removes only
// files that still hold the bytes Footfall recorded.
void remove_written(const RunContext& ctx, const std::vector<std::string>& written) {
  std::error_code ec;
  for (const std::string& rel : written) {
    fs::remove(ctx.out_dir / rel, ec);
    for (fs::path dir = fs::path(rel).parent_path(); !dir.empty(); dir = dir.parent_path()) {
      if (!fs::remove(ctx.out_dir / dir, ec)) break;  // not empty
    }
  }
}

// Per-clip layout: joins what every item held for each clip file and writes
// OUT/<id>/<clip_file>, listing the files first in the entry (registration order). A failure
// fails the clip (job).
void write_clip_files(const RunContext& ctx, const ParsedClip& clip, std::vector<ItemResult>& items,
                      io::ClipEntry* entry, std::vector<std::string>* written, ClipOutcome* job) {
  const auto& writers = artefact_writers();
  const size_t n_variants = ctx.variants.size();
  for (size_t w = 0; w < writers.size(); ++w) {
    if (!wanted(ctx, *writers[w]) || !in_clip_file(ctx, *writers[w])) continue;
    std::vector<ItemFile> parts;
    parts.reserve(items.size());
    for (size_t i = 0; i < items.size(); ++i) {
      for (auto& [index, bytes] : items[i].held) {
        if (index != w) continue;
        parts.push_back({ctx.targets[i / n_variants].name + "/" + ctx.variants[i % n_variants].label, std::move(bytes),
                         &items[i].row});
        std::string().swap(bytes);
      }
    }
    auto file = writers[w]->combine(ctx, clip, parts, &job->times);
    parts.clear();
    if (!file.ok()) return job->fail("export", file.error());
    const std::string rel = job->task.id + "/" + std::string(writers[w]->clip_file());
    auto f = write_output(ctx, rel, *file, &job->times.write_s);
    if (!f.ok()) return job->fail("export", f.error());
    written->push_back(rel);
    entry->outputs.push_back(std::move(*f));
  }
}

io::ClipEntry clip_entry(const RunContext& ctx, const ParsedClip& clip) {
  const LoadedClip& lc = *clip.loaded;
  const ClipTask& task = clip.outcome.task;
  io::ClipEntry entry;
  entry.id = task.id;
  entry.input = task.rel_path;
  entry.root = ctx.cfg->inputs.roots[task.root_index].path;
  io::ClipFacts& facts = entry.facts.emplace();
  facts.sha256 = lc.sha256;
  facts.bytes = lc.bytes;
  if (!lc.clip.info.skeleton_path.empty()) facts.skeleton = io::FileHash{lc.clip.info.skeleton_path, clip.skeleton_sha256};
  facts.config_fingerprint = ctx.fingerprint;
  facts.frames = lc.clip.motion.num_frames;
  facts.fps = lc.clip.motion.fps();
  facts.declared_frames = lc.declared_frames;
  facts.converter_frames_trimmed = lc.converter.count;
  facts.frame_rate_source = std::string(core::frame_rate_source_name(lc.frame_rate.source));
  facts.unit_m = lc.normalise.unit.unit_m;
  facts.unit = lc.normalise.unit.unit_name;
  facts.up_axis = std::string(core::up_axis_name(lc.normalise.up.axis));
  facts.floor_height_m = lc.floor.height_m;
  facts.ground_height_m = clip.ground_height_m;
  return entry;
}


void convert(const RunContext& ctx, ItemBufferStore& buffers, ProgressReporter* progress, const ParsedClip& clip,
             ClipOutcome& job) {
  const size_t n_variants = ctx.variants.size();
  std::vector<ItemResult> items(ctx.targets.size() * n_variants);
  const auto convert_one = [&](size_t i) {
    try {
      convert_item(ctx, clip, ctx.targets[i / n_variants], ctx.variants[i % n_variants], buffers.local(), &items[i]);
    } catch (const std::exception& e) {
      items[i].error = core::make_error(core::ErrorCode::Internal, job.task.path, 0, 0, e.what());
      items[i].stage = "internal";
    } catch (...) {
      items[i].error = core::make_error(core::ErrorCode::Internal, job.task.path, 0, 0, "unknown exception");
      items[i].stage = "internal";
    }
    if (progress != nullptr) progress->item_done(job.task.index, static_cast<int>(items.size()));
  };
  // Isolated: a thread waiting for this clip's items takes only this clip's items, never
  // another clip's ConvertStage, so at most `threads` clips hold their items' results at
  // once and peak memory stays at what those clips need, however long the corpus.
  tbb::this_task_arena::isolate([&] { tbb::parallel_for(size_t{0}, items.size(), convert_one); });
  io::ClipEntry entry = clip_entry(ctx, clip);
  std::vector<std::string> clip_written;
  if (std::none_of(items.begin(), items.end(), [](const ItemResult& it) { return it.error.has_value(); })) {
    if (auto e = over_time_limit(ctx, job)) {
      job.fail("limits", *e);
    } else {
      write_clip_files(ctx, clip, items, &entry, &clip_written, &job);
    }
  }
  for (ItemResult& it : items) {
    job.times += it.times;
    for (const io::OutputFile& f : it.outputs) entry.outputs.push_back(f);
    if (it.error) {
      if (!job.error) job.fail(it.stage, *it.error);
      continue;
    }
    entry.rows.push_back(it.row);
    job.rows.push_back(std::move(it.row));
  }
  if (job.status == ClipStatus::Converted) {
    entry.status = "converted";
    // The clip's own manifest entry, last: its presence says every output is complete.
    double write_s = 0.0;
    auto f = write_output(ctx, job.task.id + "/clip.json", io::format_clip_entry_json(entry), &write_s);
    job.times.write_s += write_s;
    if (!f.ok()) job.fail("export", f.error());
  }
  if (job.status == ClipStatus::Failed) {
    remove_written(ctx, clip_written);
    for (const ItemResult& it : items) remove_written(ctx, it.written);
    entry.outputs.clear();
  }
  entry.rows.clear();  // job.rows holds them
  job.entry = std::move(entry);
}

}  // namespace

std::optional<core::Error> over_frame_limit(const RunContext& ctx, const ClipOutcome& job, std::int64_t frames) {
  const std::int64_t limit = ctx.cfg->limits.frames_per_clip;
  if (limit <= 0 || frames <= limit) return std::nullopt;
  return core::make_error(core::ErrorCode::LimitExceeded, job.task.path, 0, 0,
                          "the clip has " + std::to_string(frames) + " frames, above limits.frames_per_clip = " +
                              std::to_string(limit));
}

std::optional<core::Error> over_time_limit(const RunContext& ctx, const ClipOutcome& job) {
  const double limit = ctx.cfg->limits.seconds_per_clip;
  if (limit <= 0.0) return std::nullopt;
  const double s = seconds_since(job.started);
  if (s <= limit) return std::nullopt;
  return core::make_error(core::ErrorCode::LimitExceeded, job.task.path, 0, 0,
                          fmt::format("the clip has taken {:.1f} s, above limits.seconds_per_clip = {}", s, limit));
}

OutcomePtr ConvertStage::operator()(const ParsedPtr& parsed) const {
  auto outcome = std::make_shared<ClipOutcome>(parsed->outcome);
  try {
    if (outcome->status == ClipStatus::Converted) convert(*ctx, *buffers, progress, *parsed, *outcome);
  } catch (const std::exception& e) {
    outcome->fail("internal", core::make_error(core::ErrorCode::Internal, outcome->task.path, 0, 0, e.what()));
  } catch (...) {
    outcome->fail("internal", core::make_error(core::ErrorCode::Internal, outcome->task.path, 0, 0, "unknown exception"));
  }
  parsed->loaded.reset();  // the clip's memory goes back before record
  return outcome;
}

}  // namespace footfall::pipeline
