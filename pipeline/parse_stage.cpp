// ParseStage: ClipTask -> ParsedClip. Reads, validates and normalises the source
// (load_clip), resamples it (normalise.resample_fps) and measures it on its own; in an
// incremental run, a clip whose inputs, config and outputs are unchanged is up to date.
#include <optional>
#include <string>

#include "core/resample.h"
#include "io/file_bytes.h"
#include "io/hash.h"
#include "pipeline/config_to_core.h"
#include "pipeline/stages.h"

namespace footfall::pipeline {
namespace {

// Checks OUT/<id>/clip.json of a previous run: same input bytes, same config fingerprint,
// every output present with its recorded hash.
// A clip.json that does not read (damaged, or another schema_version) is not up to date.
std::optional<io::ClipEntry> up_to_date_entry(const RunContext& ctx, const ClipTask& task, const std::string& input_sha) {
  const std::string path = (ctx.out_dir / task.id / "clip.json").string();
  auto text = io::read_file_bytes(path);
  if (!text.ok()) return std::nullopt;
  auto prev = io::parse_clip_entry_json(*text, path);
  if (!prev.ok() || !prev->facts) return std::nullopt;
  const io::ClipFacts& facts = *prev->facts;
  if (prev->status != "converted" || facts.sha256 != input_sha || facts.config_fingerprint != ctx.fingerprint ||
      prev->input != task.rel_path) {
    return std::nullopt;
  }
  if (facts.skeleton) {
    auto asf = io::read_file_bytes(facts.skeleton->path);
    if (!asf.ok() || io::sha256_hex(*asf) != facts.skeleton->sha256) return std::nullopt;
  }
  for (const io::OutputFile& o : prev->outputs) {
    auto f = hash_output(ctx, o.path);
    if (!f.ok() || f->sha256 != o.sha256) return std::nullopt;
  }
  return std::move(*prev);
}

void parse(const RunContext* ctx, ParsedClip& p) {
  ClipOutcome& job = p.outcome;
  job.started = Clock::now();
  const RunConfig& cfg = *ctx->cfg;
  if (cfg.run.incremental) {
    const auto t0 = Clock::now();
    auto bytes = io::read_file_bytes(job.task.path);
    if (bytes.ok()) {
      if (auto prev = up_to_date_entry(*ctx, job.task, io::sha256_hex(*bytes))) {
        job.status = ClipStatus::Skipped;
        job.stage = "record";
        job.entry = std::move(*prev);
        job.rows = std::move(job.entry.rows);
        job.frames = job.entry.facts->frames;
      }
    }
    job.times.hash_check_s += seconds_since(t0);
    if (job.status == ClipStatus::Skipped) return;
  }
  job.stage = "parse";
  auto t0 = Clock::now();
  const ClipSettings settings = resolve_clip_settings(cfg.inputs, job.task.root_index, job.task.rel_path);
  auto loaded = load_clip(job.task.path, to_load_options(settings));
  job.times.parse_s += seconds_since(t0);
  if (!loaded.ok()) return job.fail("parse", loaded.error());
  p.loaded = std::move(*loaded);
  LoadedClip& lc = *p.loaded;
  if (!lc.clip.info.skeleton_path.empty()) {
    auto asf = io::read_file_bytes(lc.clip.info.skeleton_path);
    if (asf.ok()) p.skeleton_sha256 = io::sha256_hex(*asf);
  }
  if (lc.clip.motion.num_frames < 1) {
    return job.fail("parse", core::make_error(core::ErrorCode::FrameCount, job.task.path, 0, 0, "the clip has no frames"));
  }

  if (cfg.normalise.resample_fps) {
    job.stage = "resample";
    t0 = Clock::now();
    auto m = core::resample_motion(lc.clip.motion, *cfg.normalise.resample_fps);
    if (!m.ok()) return job.fail("resample", m.error());
    lc.clip.motion = std::move(*m);
    core::forward_kinematics(lc.clip.skeleton, lc.clip.motion, &lc.poses);
    if (auto st = check_positions(lc, job.task.path, /*resampled=*/true); !st.ok()) return job.fail("resample", st.error());
    lc.floor = core::estimate_floor(lc.clip.skeleton, lc.poses, lc.legs);
    job.times.resample_s += seconds_since(t0);
  }

  if (auto e = over_frame_limit(*ctx, job, lc.clip.motion.num_frames)) return job.fail("limits", *e);
  if (auto e = over_time_limit(*ctx, job)) return job.fail("limits", *e);
  job.stage = "metrics";
  t0 = Clock::now();
  p.ground_height_m = cfg.retarget.ground_height_m.value_or(lc.floor.height_m);
  p.source_metrics = core::measure_source(lc.poses, lc.clip.motion.frame_time_s, lc.legs, lc.floor.height_m,
                                            ctx->thresholds);
  // The source side every target shares (ParsedClip): tracks of the joints the items read.
  p.pelvis = core::pelvis_joint(lc.clip.skeleton, lc.legs);
  p.tracked_joints = core::metric_joints(p.source_metrics.contacts, p.pelvis);
  for (int j : core::limb_vector_source_joints(lc.legs)) p.tracked_joints.push_back(j);
  p.tracked_joints = core::track_joints(p.tracked_joints, lc.clip.skeleton.num_joints());
  core::gather_tracks(lc.poses, p.tracked_joints, &p.source_tracks);
  core::prepare_limb_vector_source(lc.clip, lc.legs, p.source_tracks, &p.limb_source);
  core::set_contact_phases(p.source_metrics.contacts, &p.limb_source);  // contact-lock's phases
  job.times.source_metrics_s += seconds_since(t0);
  job.frames = lc.clip.motion.num_frames;
}

}  // namespace

ParsedPtr ParseStage::operator()(const ClipTask& task) const {
  auto parsed = std::make_shared<ParsedClip>();
  parsed->outcome.task = task;
  try {
    parse(ctx, *parsed);
  } catch (const std::exception& e) {
    parsed->outcome.fail("internal", core::make_error(core::ErrorCode::Internal, task.path, 0, 0, e.what()));
  } catch (...) {
    parsed->outcome.fail("internal", core::make_error(core::ErrorCode::Internal, task.path, 0, 0, "unknown exception"));
  }
  if (parsed->outcome.status != ClipStatus::Converted) parsed->loaded.reset();
  return parsed;
}

}  // namespace footfall::pipeline
