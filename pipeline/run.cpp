#include "pipeline/run.h"


#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>

#include "core/ascii.h"
#include "core/clip_stats.h"
#include "core/kinematics.h"
#include "core/metrics.h"
#include "core/proportions.h"
#include "core/resample.h"
#include "core/retarget.h"
#include "core/retarget_invariants.h"
#include "io/bvh/bvh_writer.h"
#include "io/exr/motion_tensor.h"
#include "io/exr/trajectory_image.h"
#include "io/file_bytes.h"
#include "io/hash.h"
#include "io/read_clip.h"
#include "io/report/corpus_files.h"
#include "io/report/stats_json.h"
#include "pipeline/config_to_core.h"
#include "pipeline/targets.h"
#include "pipeline/load_clip.h"
#include "pipeline/output_tree.h"
#include "pipeline/retarget_clip.h"
#include "pipeline/scan.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;
namespace flow = tbb::flow;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------
// The per-clip job: one message flows through every node.

using OutputFile = io::OutputFile;

enum class ClipStatus { Converted, Failed, Skipped, NotRun };

struct ClipJob {
  ClipTask task;
  ClipStatus status = ClipStatus::Converted;
  std::string stage = "scan";
  std::optional<core::Error> error;
  // parse
  std::optional<LoadedClip> loaded;
  std::string skeleton_sha256;       // the ASF of an AMC clip
  core::ClipMetrics source_metrics;
  double ground_height_m = 0.0;
  // results
  io::ClipEntry entry;               // the clip's manifest entry (clip.json)
  std::vector<core::RetargetStats> rows;
  std::int64_t frames = 0;
  StageTimes times;
};
using JobPtr = std::shared_ptr<ClipJob>;

void fail(ClipJob& job, const std::string& stage, core::Error e) {
  if (e.file.empty()) e.file = job.task.path;
  job.status = ClipStatus::Failed;
  job.stage = stage;
  job.error = std::move(e);
}

// Everything the stages share, read-only while the graph runs.
struct RunContext {
  const RunConfig* cfg = nullptr;
  std::vector<ResolvedTarget> targets;
  std::vector<Variant> variants;
  core::MetricThresholds thresholds;
  fs::path out_dir;
  std::string fingerprint;
  std::string version;
  bool want_tensor = false, want_trajectory = false, want_bvh = false, want_stats = false;
};

core::Result<OutputFile> write_output(const RunContext& ctx, const std::string& rel, const std::string& bytes,
                                      double* write_s) {
  const auto t0 = Clock::now();
  const fs::path p = ctx.out_dir / rel;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (auto st = io::write_file_atomic(p.string(), bytes); !st.ok()) return st.error();
  OutputFile f{rel, io::sha256_hex(bytes), bytes.size()};
  *write_s += seconds_since(t0);
  return f;
}

core::Result<OutputFile> hash_output(const RunContext& ctx, const std::string& rel) {
  auto bytes = io::read_file_bytes((ctx.out_dir / rel).string());
  if (!bytes.ok()) return bytes.error();
  return OutputFile{rel, io::sha256_hex(*bytes), bytes->size()};
}

// ---------------------------------------------------------------------------------------
// Stages (node bodies)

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

struct ParseStage {
  const RunContext* ctx;
  JobPtr operator()(JobPtr job) const {
    try {
      run(*job);
    } catch (const std::exception& e) {
      fail(*job, "internal", core::make_error(core::ErrorCode::Internal, job->task.path, 0, 0, e.what()));
    } catch (...) {
      fail(*job, "internal", core::make_error(core::ErrorCode::Internal, job->task.path, 0, 0, "unknown exception"));
    }
    return job;
  }

  void run(ClipJob& job) const {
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
    if (!loaded.ok()) return fail(job, "parse", loaded.error());
    job.loaded = std::move(*loaded);
    LoadedClip& lc = *job.loaded;
    if (!lc.clip.info.skeleton_path.empty()) {
      auto asf = io::read_file_bytes(lc.clip.info.skeleton_path);
      if (asf.ok()) job.skeleton_sha256 = io::sha256_hex(*asf);
    }
    if (lc.clip.motion.num_frames < 1) {
      return fail(job, "parse", core::make_error(core::ErrorCode::FrameCount, job.task.path, 0, 0, "the clip has no frames"));
    }

    if (cfg.normalise.resample_fps) {
      job.stage = "resample";
      t0 = Clock::now();
      auto m = core::resample_motion(lc.clip.motion, *cfg.normalise.resample_fps);
      if (!m.ok()) return fail(job, "resample", m.error());
      lc.clip.motion = std::move(*m);
      core::forward_kinematics(lc.clip.skeleton, lc.clip.motion, &lc.poses);
      if (auto st = check_positions(lc, job.task.path, /*resampled=*/true); !st.ok()) return fail(job, "resample", st.error());
      lc.floor = core::estimate_floor(lc.clip.skeleton, lc.poses, lc.legs);
      job.times.resample_s += seconds_since(t0);
    }

    job.stage = "metrics";
    t0 = Clock::now();
    job.ground_height_m = cfg.retarget.ground_height_m.value_or(lc.floor.height_m);
    job.source_metrics = core::measure_source(lc.poses, lc.clip.motion.frame_time_s, lc.legs, lc.floor.height_m,
                                              ctx->thresholds);
    job.times.source_metrics_s += seconds_since(t0);
    job.frames = lc.clip.motion.num_frames;
  }
};

// What one (target, variant) item produced.
struct ItemResult {
  std::optional<core::Error> error;
  std::string stage;
  core::RetargetStats row;
  std::vector<OutputFile> outputs;
  std::vector<std::string> written;  // paths (relative to OUT) this run wrote for the item
  StageTimes times;
};

// An item's output, computed and checked in memory before any file of the item is written.
struct PendingOutput {
  std::string rel;
  std::string bytes;
};

std::vector<Eigen::Vector3d> joint_track(const core::GlobalPoses& poses, int joint) {
  std::vector<Eigen::Vector3d> out;
  if (joint < 0) return out;
  out.reserve(static_cast<size_t>(poses.num_frames));
  for (int f = 0; f < poses.num_frames; ++f) out.push_back(poses.position(f, joint));
  return out;
}

struct ConvertStage {
  const RunContext* ctx;

  JobPtr operator()(JobPtr job) const {
    try {
      if (job->status == ClipStatus::Converted) run(*job);
    } catch (const std::exception& e) {
      fail(*job, "internal", core::make_error(core::ErrorCode::Internal, job->task.path, 0, 0, e.what()));
    } catch (...) {
      fail(*job, "internal", core::make_error(core::ErrorCode::Internal, job->task.path, 0, 0, "unknown exception"));
    }
    job->loaded.reset();  // the clip's memory goes back before record
    return job;
  }

  // A failed clip leaves no artefacts: what its targets wrote in this run before the
  // failure goes again, with the folders that leaves empty (up to OUT). What an earlier run
  // wrote for it is the stale-output housekeeping's (output_tree.h), which removes only
  // files that still hold the bytes Footfall recorded.
  void remove_written(const std::vector<ItemResult>& items) const {
    std::error_code ec;
    for (const ItemResult& it : items) {
      for (const std::string& rel : it.written) {
        fs::remove(ctx->out_dir / rel, ec);
        for (fs::path dir = fs::path(rel).parent_path(); !dir.empty(); dir = dir.parent_path()) {
          if (!fs::remove(ctx->out_dir / dir, ec)) break;  // not empty
        }
      }
    }
  }

  void run(ClipJob& job) const {
    const size_t n_items = ctx->targets.size() * ctx->variants.size();
    std::vector<ItemResult> items(n_items);
    // Fan-out stays inside the clip: one long clip with many targets still fills the pool.
    tbb::parallel_for(size_t{0}, n_items, [&](size_t i) {
      try {
        convert_item(job, ctx->targets[i / ctx->variants.size()], ctx->variants[i % ctx->variants.size()], &items[i]);
      } catch (const std::exception& e) {
        items[i].error = core::make_error(core::ErrorCode::Internal, job.task.path, 0, 0, e.what());
        items[i].stage = "internal";
      } catch (...) {
        items[i].error = core::make_error(core::ErrorCode::Internal, job.task.path, 0, 0, "unknown exception");
        items[i].stage = "internal";
      }
    });

    const LoadedClip& lc = *job.loaded;
    io::ClipEntry entry;
    entry.id = job.task.id;
    entry.input = job.task.rel_path;
    entry.root = ctx->cfg->inputs.roots[job.task.root_index].path;
    io::ClipFacts& facts = entry.facts.emplace();
    facts.sha256 = lc.sha256;
    facts.bytes = lc.bytes;
    if (!lc.clip.info.skeleton_path.empty()) facts.skeleton = io::FileHash{lc.clip.info.skeleton_path, job.skeleton_sha256};
    facts.config_fingerprint = ctx->fingerprint;
    facts.frames = lc.clip.motion.num_frames;
    facts.fps = lc.clip.motion.fps();
    facts.declared_frames = lc.declared_frames;
    facts.converter_frames_trimmed = lc.converter.count;
    facts.frame_rate_source = std::string(core::frame_rate_source_name(lc.frame_rate.source));
    facts.unit_m = lc.normalise.unit.unit_m;
    facts.unit = lc.normalise.unit.unit_name;
    facts.up_axis = std::string(core::up_axis_name(lc.normalise.up.axis));
    facts.floor_height_m = lc.floor.height_m;
    facts.ground_height_m = job.ground_height_m;
    for (ItemResult& it : items) {
      job.times.retarget_s += it.times.retarget_s;
      job.times.metrics_s += it.times.metrics_s;
      job.times.encode_s += it.times.encode_s;
      job.times.trajectory_s += it.times.trajectory_s;
      job.times.bvh_s += it.times.bvh_s;
      job.times.stats_s += it.times.stats_s;
      job.times.write_s += it.times.write_s;
      for (const OutputFile& f : it.outputs) entry.outputs.push_back(f);
      if (it.error) {
        if (!job.error) fail(job, it.stage, *it.error);
        continue;
      }
      entry.rows.push_back(it.row);
      job.rows.push_back(std::move(it.row));
    }
    if (job.status == ClipStatus::Failed) {
      remove_written(items);
      entry.outputs.clear();
      job.entry = std::move(entry);
      return;
    }
    entry.status = "converted";
    // The clip's own manifest entry, last: its presence says every output is complete.
    double write_s = 0.0;
    auto f = write_output(*ctx, job.task.id + "/clip.json", io::format_clip_entry_json(entry), &write_s);
    job.times.write_s += write_s;
    if (!f.ok()) {
      fail(job, "export", f.error());
      remove_written(items);
      entry.outputs.clear();
    }
    entry.rows.clear();  // job.rows holds them
    job.entry = std::move(entry);
  }

  void convert_item(const ClipJob& job, const ResolvedTarget& target, const Variant& variant, ItemResult* out) const {
    const RunConfig& cfg = *ctx->cfg;
    const LoadedClip& lc = *job.loaded;
    const core::Clip& clip = lc.clip;

    // Target skeleton.
    out->stage = "target";
    auto t0 = Clock::now();
    core::BodyProportions proportions;
    if (target.proportions) {
      proportions = *target.proportions;
    } else {
      auto p = core::proportions_from_skeleton(clip.skeleton, lc.legs, target.skeleton, target.legs);
      if (!p.ok()) {
        out->error = p.error();
        return;
      }
      proportions = *p;
    }
    auto target_skeleton = core::apply_proportions(clip.skeleton, lc.legs, proportions);
    if (!target_skeleton.ok()) {
      out->error = target_skeleton.error();
      return;
    }

    // Retarget.
    out->stage = "retarget";
    core::RetargetOptions options;
    options.method = variant.method;
    options.ground_match = variant.ground;
    options.ground_height_m = job.ground_height_m;
    options.anchor_first_frame = cfg.retarget.anchor_first_frame;
    auto run = retarget_only(lc, *target_skeleton, options);
    if (!run.ok()) {
      out->error = run.error();
      return;
    }
    const core::RetargetResult& res = run->result;
    const core::GlobalPoses& poses = run->poses;
    out->times.retarget_s += seconds_since(t0);

    // Metrics.
    out->stage = "metrics";
    t0 = Clock::now();
    measure_run(lc, job.source_metrics, job.ground_height_m, ctx->thresholds, &*run);
    const core::ClipMetrics& metrics = run->metrics;
    const core::RetargetInvariants& invariants = run->invariants;
    const int pelvis = core::pelvis_joint(clip.skeleton, lc.legs);
    out->times.metrics_s += seconds_since(t0);

    out->row = core::summarise_retarget({job.task.id, job.task.rel_path, lc.sha256, target.name, target.spec}, options,
                                        clip.skeleton, lc.legs, res, job.source_metrics, metrics, invariants.summary);
    assert(core::method_label(out->row) == variant.label);  // summary.csv names the folder

    // The retargeted motion must be finite, as the source is: a fault here is a bug, named
    // with the clip's file and frame, and stops the item before anything is written.
    if (const auto fault = find_implausible_position(poses, std::numeric_limits<double>::infinity())) {
      out->error = core::make_error(
          core::ErrorCode::Internal, job.task.path, 0, 0,
          fmt::format("target '{}', {}: {}: retargeted joint '{}' is at ({:.6g}, {:.6g}, {:.6g}) m", target.name,
                      variant.label, frame_label(lc, fault->frame, cfg.normalise.resample_fps.has_value()),
                      res.skeleton.joints[static_cast<size_t>(fault->joint)].name, fault->position.x(),
                      fault->position.y(), fault->position.z()));
      return;
    }

    // Exports: every output is computed and checked in memory first; files are written only
    // when all of them are ready (the trajectory image last: it is drawn as it is written).
    out->stage = "export";
    const std::string dir = job.task.id + "/" + target.name + "/" + variant.label + "/";
    const int frames = metrics.num_frames;
    std::vector<PendingOutput> pending;

    if (ctx->want_tensor) {
      t0 = Clock::now();
      io::TensorInput in;
      in.skeleton = &res.skeleton;
      in.motion = &res.motion;
      in.poses = &poses;
      in.frame_channel_names = {"root.x",    "root.y",   "root.z",  "contact.left", "contact.right",
                                "penetration", "floating", "sliding", "drift",        "distorted",
                                "reachable.left", "reachable.right"};
      const size_t nc = in.frame_channel_names.size();
      in.frame_channels.resize(static_cast<size_t>(frames) * nc);
      for (int f = 0; f < frames; ++f) {
        float* c = &in.frame_channels[static_cast<size_t>(f) * nc];
        const Eigen::Vector3d& root = poses.position(f, 0);
        const core::FrameFlags& fl = metrics.flags[static_cast<size_t>(f)];
        c[0] = static_cast<float>(root.x());
        c[1] = static_cast<float>(root.y());
        c[2] = static_cast<float>(root.z());
        c[3] = job.source_metrics.contacts.foot(f, 0) ? 1.0f : 0.0f;
        c[4] = job.source_metrics.contacts.foot(f, 1) ? 1.0f : 0.0f;
        c[5] = fl.penetration ? 1.0f : 0.0f;
        c[6] = fl.floating ? 1.0f : 0.0f;
        c[7] = fl.sliding ? 1.0f : 0.0f;
        c[8] = fl.drift ? 1.0f : 0.0f;
        c[9] = fl.distorted() ? 1.0f : 0.0f;
        c[10] = res.reachable(f, core::Side::Left) ? 1.0f : 0.0f;
        c[11] = res.reachable(f, core::Side::Right) ? 1.0f : 0.0f;
      }
      in.string_attributes = {{"source", job.task.rel_path},
                              {"sourceSha256", lc.sha256},
                              {"clipId", job.task.id},
                              {"target", target.spec},
                              {"targetName", target.name},
                              {"method", variant.label},
                              {"configFingerprint", ctx->fingerprint}};
      in.fps = clip.motion.fps();
      in.scale = res.scale;
      in.footfall_version = ctx->version;
      io::ExrOptions exr;
      exr.pixel = cfg.outputs.exr_pixel_type;
      exr.compression = cfg.outputs.exr_compression;
      auto bytes = io::encode_motion_tensor(in, exr);
      out->times.encode_s += seconds_since(t0);
      if (!bytes.ok()) {
        core::Error e = bytes.error();
        e.file = job.task.path;  // the encoder names no file
        e.message = "target '" + target.name + "', " + variant.label + ": motion tensor: " + e.message;
        out->error = std::move(e);
        return;
      }
      pending.push_back({dir + "motion.exr", std::move(*bytes)});
    }

    std::optional<io::TrajectoryInput> trajectory;
    if (ctx->want_trajectory) {
      t0 = Clock::now();
      // The source scaled the way the method scales the root: about (x_a, ground, z_a).
      Eigen::Vector3d anchor(0.0, job.ground_height_m, 0.0);
      if (cfg.retarget.anchor_first_frame && !res.root_carriers.empty()) {
        const Eigen::Vector3d r0 = lc.poses.position(0, res.root_carriers.back());
        anchor.x() = r0.x();
        anchor.z() = r0.z();
      }
      auto scaled = [&](std::vector<Eigen::Vector3d> v) {
        for (auto& p : v) p = anchor + res.scale * (p - anchor);
        return v;
      };
      io::TrajectoryInput in;
      in.root_m = joint_track(poses, pelvis);
      for (int side = 0; side < 2; ++side) {
        const core::LegChain& leg = lc.legs.legs[static_cast<size_t>(side)];
        const int tip = leg.toe_tip >= 0 && leg.toe_tip != leg.ankle ? leg.toe_tip : -1;
        in.source[static_cast<size_t>(side)].heel_m = scaled(joint_track(lc.poses, leg.ankle));
        in.source[static_cast<size_t>(side)].toe_m = scaled(joint_track(lc.poses, tip));
        in.retargeted[static_cast<size_t>(side)].heel_m = joint_track(poses, leg.ankle);
        in.retargeted[static_cast<size_t>(side)].toe_m = joint_track(poses, tip);
        auto& contact = in.contact[static_cast<size_t>(side)];
        contact.resize(static_cast<size_t>(frames));
        for (int f = 0; f < frames; ++f) contact[static_cast<size_t>(f)] = job.source_metrics.contacts.foot(f, side);
      }
      in.distorted.resize(static_cast<size_t>(frames));
      for (int f = 0; f < frames; ++f) in.distorted[static_cast<size_t>(f)] = metrics.flags[static_cast<size_t>(f)].distorted();
      in.title = job.task.id + " / " + target.name + " / " + variant.label;
      trajectory = std::move(in);
      out->times.trajectory_s += seconds_since(t0);
    }

    if (ctx->want_bvh) {
      t0 = Clock::now();
      std::string text = io::format_bvh(res.skeleton, res.motion);
      out->times.bvh_s += seconds_since(t0);
      pending.push_back({dir + "retargeted.bvh", std::move(text)});
    }

    if (ctx->want_stats) {
      t0 = Clock::now();
      std::string text = io::format_stats_json(out->row);
      out->times.stats_s += seconds_since(t0);
      pending.push_back({dir + "stats.json", std::move(text)});
    }

    // Write. A failure here fails the clip, and run() removes what was written.
    for (PendingOutput& p : pending) {
      auto f = write_output(*ctx, p.rel, p.bytes, &out->times.write_s);
      if (!f.ok()) {
        out->error = f.error();
        return;
      }
      out->written.push_back(p.rel);
      out->outputs.push_back(std::move(*f));
      std::string().swap(p.bytes);
    }
    if (trajectory) {
      t0 = Clock::now();
      io::TrajectoryImageOptions opt;
      opt.compression = cfg.outputs.exr_compression;
      const std::string rel = dir + "trajectory.exr";
      std::error_code ec;
      fs::create_directories((ctx->out_dir / rel).parent_path(), ec);
      auto st = io::write_trajectory_image((ctx->out_dir / rel).string(), *trajectory, opt);
      out->times.trajectory_s += seconds_since(t0);
      if (!st.ok()) {
        out->error = st.error();
        return;
      }
      out->written.push_back(rel);
      t0 = Clock::now();
      auto f = hash_output(*ctx, rel);
      out->times.write_s += seconds_since(t0);
      if (!f.ok()) {
        out->error = f.error();
        return;
      }
      // Listed in the usual order: tensor, trajectory, BVH, stats.
      out->outputs.insert(out->outputs.begin() + (ctx->want_tensor ? 1 : 0), std::move(*f));
    }
    if (!out->error) out->stage = "record";
  }
};

// ---------------------------------------------------------------------------------------
// Record (serial) and the corpus files

struct Progress {
  bool enabled = false;
  int total = 0;
  int done = 0;
  std::int64_t frames = 0;
  Clock::time_point start = Clock::now();

  void update(std::int64_t clip_frames) {
    ++done;
    frames += clip_frames;
    if (!enabled) return;
    const double t = seconds_since(start);
    const double eta = done > 0 ? t / done * (total - done) : 0.0;
    std::fprintf(stderr, "\r[%d/%d clips] %.0f frames/s, ETA %.0f s   ", done, total, t > 0 ? static_cast<double>(frames) / t : 0.0, eta);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
};

struct RecordStage {
  std::vector<JobPtr>* results;
  Progress* progress;
  std::atomic<bool>* stop;
  bool fail_fast;
  flow::continue_msg operator()(JobPtr job) const {
    try {
      if (job->status == ClipStatus::Failed && fail_fast) stop->store(true);
      progress->update(job->frames);
      results->push_back(std::move(job));
    } catch (...) {
      // push_back can only fail on allocation; the outcome is lost but the slot returns.
    }
    return flow::continue_msg{};
  }
};

const char* status_name(ClipStatus s) {
  switch (s) {
    case ClipStatus::Converted: return "converted";
    case ClipStatus::Failed: return "failed";
    case ClipStatus::Skipped: return "skipped (up to date)";
    case ClipStatus::NotRun: return "not run (fail-fast)";
  }
  return "failed";
}

// What summary.csv and report.md are made of: every job's rows, the failed and not-run
// clips with what re-runs them, the counts.
io::CorpusReport corpus_report(const RunRequest& req, const RunContext& ctx, const std::vector<JobPtr>& jobs,
                               const RunSummary& s) {
  io::CorpusReport r;
  r.config_path = req.config.source.path;
  r.config_fingerprint = ctx.fingerprint;
  r.targets = ctx.targets.size();
  r.methods = ctx.variants.size();
  r.counts = {s.clips, s.converted, s.skipped, s.failed, s.not_run, s.outputs};
  for (const JobPtr& j : jobs) {
    r.rows.insert(r.rows.end(), j->rows.begin(), j->rows.end());
    if (j->status == ClipStatus::Failed || j->status == ClipStatus::NotRun) {
      r.failures.push_back({j->task.id, j->task.rel_path, j->task.path, j->stage, j->error});
    }
  }
  r.rerun_config = req.config_arg.empty() ? req.config.source.path : req.config_arg;
  r.rerun_inputs = req.input_args;
  r.rerun_out = ctx.out_dir.string();
  return r;
}

// ---------------------------------------------------------------------------------------
// --only: the previous run's clips join the corpus files

std::optional<ClipStatus> status_from(const std::string& name) {
  for (ClipStatus s : {ClipStatus::Converted, ClipStatus::Failed, ClipStatus::Skipped, ClipStatus::NotRun}) {
    if (name == status_name(s)) return s;
  }
  return std::nullopt;
}

// The clips of the previous manifest (and rows of its summary.csv) that this run did not
// re-run, as finished jobs, so that the corpus files describe the whole corpus. nullopt
// when they cannot all be restored: then the corpus files must be left as they are.
std::optional<std::vector<JobPtr>> carried_jobs(const io::CorpusManifest& manifest, std::string_view summary_csv_text,
                                                const std::vector<JobPtr>& rerun) {
  auto rows = io::parse_summary_csv(summary_csv_text);
  if (!rows) return std::nullopt;
  std::map<std::string, std::vector<core::RetargetStats>> rows_by_clip;
  for (core::RetargetStats& r : *rows) rows_by_clip[r.subject.clip].push_back(std::move(r));
  std::set<std::string> rerun_ids;
  for (const JobPtr& j : rerun) rerun_ids.insert(j->task.id);
  std::vector<JobPtr> out;
  for (const io::ClipEntry& e : manifest.clips) {
    if (rerun_ids.count(e.id)) continue;
    auto job = std::make_shared<ClipJob>();
    job->task.id = e.id;
    job->task.rel_path = e.input;
    job->task.path = (fs::path(e.root) / e.input).lexically_normal().string();
    const auto status = status_from(e.status);
    if (!status) return std::nullopt;
    job->status = *status;
    job->stage = e.error ? e.stage : "record";
    if (job->status == ClipStatus::Failed) {
      if (!e.error) return std::nullopt;
      job->error = e.error;
    }
    if (auto it = rows_by_clip.find(e.id); it != rows_by_clip.end()) job->rows = std::move(it->second);
    job->entry = e;
    out.push_back(std::move(job));
  }
  return out;
}

void count_status(RunSummary& s, ClipStatus status) {
  switch (status) {
    case ClipStatus::Converted: ++s.converted; break;
    case ClipStatus::Skipped: ++s.skipped; break;
    case ClipStatus::Failed: ++s.failed; break;
    case ClipStatus::NotRun: ++s.not_run; break;
  }
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

}  // namespace

// ---------------------------------------------------------------------------------------

RunOutcome run_pipeline(const RunRequest& req) {
  RunOutcome outcome;
  try {
    const auto wall0 = Clock::now();
    const RunConfig& cfg = req.config;
    outcome.config_errors = check_paths(cfg);
    RunContext ctx;
    ctx.cfg = &cfg;
    ctx.targets = resolve_targets(cfg, &outcome.config_errors);
    ctx.variants = resolve_variants(cfg.retarget);
    if (ctx.targets.empty() && outcome.config_errors.empty())
      outcome.config_errors.push_back({"retarget.targets", 0, 0, "no targets"});
    if (ctx.variants.empty() && outcome.config_errors.empty())
      outcome.config_errors.push_back({"retarget.methods", 0, 0, "no methods"});
    for (const std::string& o : req.only) {
      std::error_code ec;
      if (!fs::is_regular_file(o, ec)) outcome.config_errors.push_back({"--only", 0, 0, "no such file: " + o});
    }
    if (!outcome.config_errors.empty()) return outcome;

    ctx.thresholds = cfg.metrics;
    ctx.out_dir = fs::path(cfg.outputs.dir);
    ctx.fingerprint = config_fingerprint(cfg);
    ctx.version = req.footfall_version;
    for (Artefact a : cfg.outputs.artefacts) {
      ctx.want_tensor |= a == Artefact::Tensor;
      ctx.want_trajectory |= a == Artefact::Trajectory;
      ctx.want_bvh |= a == Artefact::Bvh;
      ctx.want_stats |= a == Artefact::Stats;
    }
    ScanResult scanned = scan_inputs(cfg, req.only);
    if (!scanned.errors.empty()) {
      outcome.config_errors = std::move(scanned.errors);
      return outcome;
    }
    std::vector<ClipTask> tasks = std::move(scanned.tasks);
    // The previous run's corpus files, read before anything is written: stale outputs are
    // what it lists and this run does not; an --only run merges into it.
    const std::string previous_path = (ctx.out_dir / "manifest.json").string();
    const auto previous_text = io::read_file_bytes(previous_path);
    // A manifest of another schema_version does not read: an --only run then leaves the
    // corpus files as they are.
    const auto previous = previous_text.ok() ? io::parse_manifest_json(*previous_text, previous_path)
                                             : core::Result<io::CorpusManifest>(previous_text.error());
    const bool have_previous = previous.ok();
    if (!req.only.empty() && have_previous && previous->config_fingerprint != ctx.fingerprint) {
      outcome.config_errors.push_back(
          {"--only", 0, 0,
           ctx.out_dir.string() + "/manifest.json was written with another config (fingerprint " +
               previous->config_fingerprint + ", this run " + ctx.fingerprint +
               "): re-run the whole corpus, or give --out another folder"});
      return outcome;
    }
    std::error_code ec;
    fs::create_directories(ctx.out_dir, ec);
    if (ec) {
      outcome.config_errors.push_back({"outputs.dir", 0, 0, "cannot create " + ctx.out_dir.string() + ": " + ec.message()});
      return outcome;
    }
    std::vector<fs::path> roots;
    for (const InputRoot& r : cfg.inputs.roots) roots.emplace_back(r.path);
    outcome.summary.temp_files_removed = remove_temp_files(ctx.out_dir, roots);

    const int threads = cfg.run.threads > 0 ? cfg.run.threads : tbb::info::default_concurrency();
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));

    std::vector<JobPtr> results;
    results.reserve(tasks.size());
    Progress progress;
    progress.enabled = req.progress;
    progress.total = static_cast<int>(tasks.size());
    std::atomic<bool> stop{false};
    std::size_t next = 0;

    // The graph: scan -> limiter -> parse -> convert -> record -> limiter's decrementer.
    flow::graph g;
    flow::input_node<JobPtr> scan(g, [&](tbb::flow_control& fc) -> JobPtr {
      if (next >= tasks.size() || stop.load()) {
        fc.stop();
        return nullptr;
      }
      auto job = std::make_shared<ClipJob>();
      job->task = tasks[next++];
      return job;
    });
    flow::limiter_node<JobPtr> in_flight(g, static_cast<size_t>(std::max(1, cfg.run.max_clips_in_flight)));
    flow::function_node<JobPtr, JobPtr> parse(g, flow::unlimited, ParseStage{&ctx});
    flow::function_node<JobPtr, JobPtr> convert(g, flow::unlimited, ConvertStage{&ctx});
    flow::function_node<JobPtr, flow::continue_msg> record(g, flow::serial,
                                                           RecordStage{&results, &progress, &stop, cfg.run.fail_fast});
    flow::make_edge(scan, in_flight);
    flow::make_edge(in_flight, parse);
    flow::make_edge(parse, convert);
    flow::make_edge(convert, record);
    flow::make_edge(record, in_flight.decrementer());
    scan.activate();
    g.wait_for_all();

    // Clips fail-fast never started.
    for (std::size_t i = next; i < tasks.size(); ++i) {
      auto job = std::make_shared<ClipJob>();
      job->task = tasks[i];
      job->status = ClipStatus::NotRun;
      results.push_back(std::move(job));
    }
    std::sort(results.begin(), results.end(), [](const JobPtr& a, const JobPtr& b) { return a->task.index < b->task.index; });

    RunSummary& s = outcome.summary;
    s.out_dir = ctx.out_dir.string();
    s.clips = static_cast<int>(tasks.size());
    std::vector<io::ClipEntry> clips;
    for (const JobPtr& j : results) {
      count_status(s, j->status);
      if (j->status == ClipStatus::Failed) s.failures.push_back({j->task.id, j->task.path, j->stage, *j->error});
      s.outputs += static_cast<int>(j->rows.size());
      if (j->status == ClipStatus::Converted) {
        s.frames += j->frames;
        for (const core::RetargetStats& r : j->rows) s.target_frames += r.retarget.num_frames;
      }
      StageTimes& t = s.times;
      t.parse_s += j->times.parse_s;
      t.resample_s += j->times.resample_s;
      t.source_metrics_s += j->times.source_metrics_s;
      t.retarget_s += j->times.retarget_s;
      t.metrics_s += j->times.metrics_s;
      t.encode_s += j->times.encode_s;
      t.trajectory_s += j->times.trajectory_s;
      t.bvh_s += j->times.bvh_s;
      t.stats_s += j->times.stats_s;
      t.write_s += j->times.write_s;
      t.hash_check_s += j->times.hash_check_s;

      io::ClipEntry e = std::move(j->entry);
      e.id = j->task.id;
      e.input = j->task.rel_path;
      e.root = cfg.inputs.roots[j->task.root_index].path;
      e.status = status_name(j->status);
      if (j->status == ClipStatus::Failed) {
        e.stage = j->stage;
        e.error = *j->error;
      }
      e.rows.clear();  // the statistics are summary.csv's
      clips.push_back(std::move(e));
    }

    // --only: the corpus files cover this run's clips and the previous manifest's others,
    // or are not written at all when that cannot be done.
    std::vector<JobPtr> corpus = results;
    RunSummary corpus_counts = s;
    if (!req.only.empty()) {
      const auto csv = io::read_file_bytes((ctx.out_dir / "summary.csv").string());
      const auto carried = have_previous && csv.ok() ? carried_jobs(*previous, *csv, results) : std::nullopt;
      if (!carried) {
        s.corpus_files_written = false;
        s.wall_s = seconds_since(wall0);
        return outcome;
      }
      for (const JobPtr& j : *carried) {
        ++corpus_counts.clips;
        count_status(corpus_counts, j->status);
        corpus_counts.outputs += static_cast<int>(j->rows.size());
        clips.push_back(j->entry);
        corpus.push_back(j);
      }
      std::sort(corpus.begin(), corpus.end(), [](const JobPtr& a, const JobPtr& b) { return a->task.id < b->task.id; });
      std::sort(clips.begin(), clips.end(), [](const io::ClipEntry& a, const io::ClipEntry& b) { return a.id < b.id; });
    }

    const RunSummary& c = corpus_counts;
    io::CorpusManifest manifest;
    manifest.footfall_version = ctx.version;
    manifest.config = cfg.source.path;
    manifest.config_fingerprint = ctx.fingerprint;
    for (const ResolvedTarget& t : ctx.targets) manifest.targets.push_back({t.name, t.spec});
    for (const Variant& v : ctx.variants) manifest.methods.push_back(v.label);
    manifest.counts = {c.clips, c.converted, c.skipped, c.failed, c.not_run, c.outputs};
    manifest.clips = std::move(clips);
    std::string manifest_text = io::format_manifest_json(manifest);
    // What the previous manifest listed and this one does not: a full run removes it, before
    // writing the new manifest (killed in between, the old one still lists what is left);
    // any other run lists it under "stale", so a later full run can.
    const auto before = previous_text.ok() ? listed_files(*previous_text) : std::nullopt;
    const auto now = listed_files(manifest_text);
    if (before && now && req.only.empty() && !req.keep_stale && s.not_run == 0) {
      const StaleRemoval removed = remove_stale_outputs(ctx.out_dir, *before, *now);
      s.stale_files_removed = removed.files;
      s.stale_files_kept = removed.kept;
    } else if (before && now) {
      for (const ListedFile& f : stale_files(ctx.out_dir, *before, *now))
        manifest.stale.push_back({f.path, f.sha256, f.clip_id});
      if (!manifest.stale.empty()) manifest_text = io::format_manifest_json(manifest);
    }
    auto st1 = io::write_file_atomic((ctx.out_dir / "manifest.json").string(), manifest_text);
    const io::CorpusReport report = corpus_report(req, ctx, corpus, c);
    auto st2 = io::write_file_atomic((ctx.out_dir / "summary.csv").string(), io::format_summary_csv(report.rows));
    auto st3 = io::write_file_atomic((ctx.out_dir / "report.md").string(), io::format_report_md(report));
    s.wall_s = seconds_since(wall0);

    json log;
    log["wall_s"] = s.wall_s;
    log["threads"] = threads;
    log["hardware_threads"] = std::thread::hardware_concurrency();
    log["host"] = host_name();
    log["max_clips_in_flight"] = cfg.run.max_clips_in_flight;
    log["frames"] = s.frames;
    log["target_frames"] = s.target_frames;
    log["target_frames_per_s"] = s.wall_s > 0 ? static_cast<double>(s.target_frames) / s.wall_s : 0.0;
    log["stage_thread_seconds"] = {{"parse", s.times.parse_s},       {"resample", s.times.resample_s},
                                   {"source_metrics", s.times.source_metrics_s},
                                   {"retarget", s.times.retarget_s}, {"metrics", s.times.metrics_s},
                                   {"tensor_encode", s.times.encode_s}, {"trajectory", s.times.trajectory_s},
                                   {"bvh", s.times.bvh_s},          {"stats", s.times.stats_s},
                                   {"write", s.times.write_s},
                                   {"incremental_check", s.times.hash_check_s}};
    auto st4 = io::write_file_atomic((ctx.out_dir / "run-log.json").string(), log.dump(1) + "\n");
    for (const core::Status* st : {&st1, &st2, &st3, &st4}) {
      if (!st->ok()) {
        s.failures.push_back({"", "", "record", st->error()});
        ++s.failed;
      }
    }
  } catch (const std::exception& e) {
    outcome.config_errors.push_back({"", 0, 0, std::string("internal error: ") + e.what()});
  } catch (...) {
    outcome.config_errors.push_back({"", 0, 0, "internal error"});
  }
  return outcome;
}

int run_exit_code(const RunOutcome& outcome) {
  if (!outcome.config_errors.empty()) return 2;
  const RunSummary& s = outcome.summary;
  return (s.failed > 0 || s.not_run > 0) ? 1 : 0;
}

}  // namespace footfall::pipeline
