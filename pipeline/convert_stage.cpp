// ConvertStage: ParsedClip -> ClipOutcome. Retargets the clip to every target x method
// variant (a nested parallel_for: fan-out stays inside the clip), measures each result,
// has the artefact writers (pipeline/artefacts.h) prepare their files, writes them, and
// writes OUT/<id>/clip.json last. A failed clip leaves no artefacts.
#include <algorithm>
#include <limits>

#include <fmt/format.h>
#include <oneapi/tbb/parallel_for.h>

#include "core/proportions.h"
#include "pipeline/artefacts.h"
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
  StageTimes times;
};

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

// Retargets and measures one item; fills out->row. nullopt on failure (out->error set).
std::optional<RetargetRun> retarget_item(const RunContext& ctx, const ParsedClip& clip, const ResolvedTarget& target,
                                         const Variant& variant, ItemResult* out) {
  const LoadedClip& lc = *clip.loaded;
  const ClipTask& task = clip.outcome.task;
  out->stage = "target";
  auto t0 = Clock::now();
  auto skeleton = target_skeleton(lc, target);
  if (!skeleton.ok()) {
    out->error = skeleton.error();
    return std::nullopt;
  }
  out->stage = "retarget";
  core::RetargetOptions options;
  options.method = variant.method;
  options.ground_match = variant.ground;
  options.ground_height_m = clip.ground_height_m;
  options.anchor_first_frame = ctx.cfg->retarget.anchor_first_frame;
  auto run = retarget_only(lc, *skeleton, options);
  if (!run.ok()) {
    out->error = run.error();
    return std::nullopt;
  }
  out->times.retarget_s += seconds_since(t0);

  out->stage = "metrics";
  t0 = Clock::now();
  measure_run(lc, clip.source_metrics, clip.ground_height_m, ctx.thresholds, &*run);
  out->times.metrics_s += seconds_since(t0);
  out->row = core::summarise_retarget({task.id, task.rel_path, lc.sha256, target.name, target.spec}, options,
                                      lc.clip.skeleton, lc.legs, run->result, clip.source_metrics, run->metrics,
                                      run->invariants.summary);
  // The retargeted motion must be finite, as the source is: a fault here is a bug, named
  // with the clip's file and frame, and stops the item before anything is written.
  if (const auto fault = find_implausible_position(run->poses, std::numeric_limits<double>::infinity())) {
    out->error = core::make_error(
        core::ErrorCode::Internal, task.path, 0, 0,
        fmt::format("target '{}', {}: {}: retargeted joint '{}' is at ({:.6g}, {:.6g}, {:.6g}) m", target.name,
                    variant.label, frame_label(lc, fault->frame, ctx.cfg->normalise.resample_fps.has_value()),
                    run->result.skeleton.joints[static_cast<size_t>(fault->joint)].name, fault->position.x(),
                    fault->position.y(), fault->position.z()));
    return std::nullopt;
  }
  return std::move(*run);
}

// Prepares every configured artefact of the item, then writes them (streamed files
// last); outputs are listed in registration order.
void export_item(const ArtefactInput& in, const std::string& dir, ItemResult* out) {
  out->stage = "export";
  struct Ready {
    size_t order;
    PreparedFile file;
  };
  std::vector<Ready> ready;
  const auto& writers = artefact_writers();
  for (size_t w = 0; w < writers.size(); ++w) {
    const auto& wanted = in.ctx.cfg->outputs.artefacts;
    if (std::find(wanted.begin(), wanted.end(), writers[w]->name()) == wanted.end()) continue;
    auto file = writers[w]->prepare(in, &out->times);
    if (!file.ok()) {
      out->error = file.error();
      return;
    }
    ready.push_back({w, std::move(*file)});
  }
  std::stable_partition(ready.begin(), ready.end(), [](const Ready& r) { return !r.file.write; });
  std::vector<std::pair<size_t, io::OutputFile>> listed;
  for (Ready& r : ready) {
    const std::string rel = dir + r.file.file_name;
    core::Result<io::OutputFile> f = io::OutputFile{};
    if (r.file.write) {
      std::error_code ec;
      fs::create_directories((in.ctx.out_dir / rel).parent_path(), ec);
      const core::Status st = r.file.write((in.ctx.out_dir / rel).string());
      if (st.ok()) out->written.push_back(rel);
      const auto t0 = Clock::now();
      f = st.ok() ? hash_output(in.ctx, rel) : core::Result<io::OutputFile>(st.error());
      out->times.write_s += seconds_since(t0);
    } else {
      f = write_output(in.ctx, rel, r.file.bytes, &out->times.write_s);
      if (f.ok()) out->written.push_back(rel);
      std::string().swap(r.file.bytes);
    }
    if (!f.ok()) {
      out->error = f.error();
      return;
    }
    listed.emplace_back(r.order, std::move(*f));
  }
  std::stable_sort(listed.begin(), listed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [order, file] : listed) out->outputs.push_back(std::move(file));
  out->stage = "record";
}

void convert_item(const RunContext& ctx, const ParsedClip& clip, const ResolvedTarget& target, const Variant& variant,
                  ItemResult* out) {
  const std::optional<RetargetRun> run = retarget_item(ctx, clip, target, variant, out);
  if (!run) return;
  const ArtefactInput in{ctx, clip, target, variant, *run, out->row};
  export_item(in, clip.outcome.task.id + "/" + target.name + "/" + variant.label + "/", out);
}

// A failed clip leaves no artefacts: what its targets wrote in this run before the
// failure goes again, with the folders that leaves empty (up to OUT). What an earlier run
// wrote for it is the stale-output housekeeping's (output_tree.h), which removes only
// files that still hold the bytes Footfall recorded.
void remove_written(const RunContext& ctx, const std::vector<ItemResult>& items) {
  std::error_code ec;
  for (const ItemResult& it : items) {
    for (const std::string& rel : it.written) {
      fs::remove(ctx.out_dir / rel, ec);
      for (fs::path dir = fs::path(rel).parent_path(); !dir.empty(); dir = dir.parent_path()) {
        if (!fs::remove(ctx.out_dir / dir, ec)) break;  // not empty
      }
    }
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


void convert(const RunContext& ctx, const ParsedClip& clip, ClipOutcome& job) {
  const size_t n_variants = ctx.variants.size();
  std::vector<ItemResult> items(ctx.targets.size() * n_variants);
  tbb::parallel_for(size_t{0}, items.size(), [&](size_t i) {
    try {
      convert_item(ctx, clip, ctx.targets[i / n_variants], ctx.variants[i % n_variants], &items[i]);
    } catch (const std::exception& e) {
      items[i].error = core::make_error(core::ErrorCode::Internal, job.task.path, 0, 0, e.what());
      items[i].stage = "internal";
    } catch (...) {
      items[i].error = core::make_error(core::ErrorCode::Internal, job.task.path, 0, 0, "unknown exception");
      items[i].stage = "internal";
    }
  });
  io::ClipEntry entry = clip_entry(ctx, clip);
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
    remove_written(ctx, items);
    entry.outputs.clear();
  }
  entry.rows.clear();  // job.rows holds them
  job.entry = std::move(entry);
}

}  // namespace

OutcomePtr ConvertStage::operator()(const ParsedPtr& parsed) const {
  auto outcome = std::make_shared<ClipOutcome>(parsed->outcome);
  try {
    if (outcome->status == ClipStatus::Converted) convert(*ctx, *parsed, *outcome);
  } catch (const std::exception& e) {
    outcome->fail("internal", core::make_error(core::ErrorCode::Internal, outcome->task.path, 0, 0, e.what()));
  } catch (...) {
    outcome->fail("internal", core::make_error(core::ErrorCode::Internal, outcome->task.path, 0, 0, "unknown exception"));
  }
  parsed->loaded.reset();  // the clip's memory goes back before record
  return outcome;
}

}  // namespace footfall::pipeline
