#include "pipeline/run.h"


#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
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

struct OutputFile {
  std::string path;   // relative to OUT, '/' separated
  std::string sha256;
  std::uint64_t bytes = 0;
};

// One summary.csv row (clip x target x method).
struct SummaryRow {
  std::string target, method;
  int frames = 0;
  double scale = 1.0, ground_delta_m = 0.0;
  int unreachable_frames = 0;
  core::FlagStats penetration, floating, sliding, drift, distorted;
  double penetration_max_m = 0, floating_max_m = 0, sliding_max_m_s = 0, drift_max_m = 0;
  double foot_skating_ratio = 0, phys_err_mm = 0;
};

json flag_json(const core::FlagStats& f) { return {{"frames", f.frames}, {"share", f.share}}; }
core::FlagStats flag_from(const json& j) { return {j.at("frames").get<int>(), j.at("share").get<double>()}; }

json row_json(const SummaryRow& r) {
  return {{"target", r.target},
          {"method", r.method},
          {"frames", r.frames},
          {"scale", r.scale},
          {"ground_delta_m", r.ground_delta_m},
          {"unreachable_frames", r.unreachable_frames},
          {"penetration", flag_json(r.penetration)},
          {"floating", flag_json(r.floating)},
          {"sliding", flag_json(r.sliding)},
          {"drift", flag_json(r.drift)},
          {"distorted", flag_json(r.distorted)},
          {"penetration_max_m", r.penetration_max_m},
          {"floating_max_m", r.floating_max_m},
          {"sliding_max_m_s", r.sliding_max_m_s},
          {"drift_max_m", r.drift_max_m},
          {"foot_skating_ratio", r.foot_skating_ratio},
          {"phys_err_mm", r.phys_err_mm}};
}

SummaryRow row_from(const json& j) {
  SummaryRow r;
  r.target = j.at("target");
  r.method = j.at("method");
  r.frames = j.at("frames");
  r.scale = j.at("scale");
  r.ground_delta_m = j.at("ground_delta_m");
  r.unreachable_frames = j.at("unreachable_frames");
  r.penetration = flag_from(j.at("penetration"));
  r.floating = flag_from(j.at("floating"));
  r.sliding = flag_from(j.at("sliding"));
  r.drift = flag_from(j.at("drift"));
  r.distorted = flag_from(j.at("distorted"));
  r.penetration_max_m = j.at("penetration_max_m");
  r.floating_max_m = j.at("floating_max_m");
  r.sliding_max_m_s = j.at("sliding_max_m_s");
  r.drift_max_m = j.at("drift_max_m");
  r.foot_skating_ratio = j.at("foot_skating_ratio");
  r.phys_err_mm = j.at("phys_err_mm");
  return r;
}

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
  json entry;                        // the clip's manifest entry (clip.json)
  std::vector<SummaryRow> rows;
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

json error_json(const core::Error& e) {
  return {{"code", std::string(core::error_code_name(e.code))},
          {"file", e.file},
          {"line", e.line},
          {"column", e.column},
          {"message", e.message},
          {"formatted", core::format_error(e)}};
}

// ---------------------------------------------------------------------------------------
// Stages (node bodies)

// Checks OUT/<id>/clip.json of a previous run: same input bytes, same config fingerprint,
// every output present with its recorded hash.
std::optional<json> up_to_date_entry(const RunContext& ctx, const ClipTask& task, const std::string& input_sha) {
  auto text = io::read_file_bytes((ctx.out_dir / task.id / "clip.json").string());
  if (!text.ok()) return std::nullopt;
  json prev = json::parse(*text, nullptr, false);
  if (prev.is_discarded() || !prev.is_object()) return std::nullopt;
  if (prev.value("status", "") != "converted" || prev.value("sha256", "") != input_sha ||
      prev.value("config_fingerprint", "") != ctx.fingerprint || prev.value("input", "") != task.rel_path) {
    return std::nullopt;
  }
  if (prev.contains("skeleton")) {
    auto asf = io::read_file_bytes(prev["skeleton"].value("path", ""));
    if (!asf.ok() || io::sha256_hex(*asf) != prev["skeleton"].value("sha256", "")) return std::nullopt;
  }
  if (!prev.contains("outputs") || !prev.contains("rows")) return std::nullopt;
  for (const json& o : prev["outputs"]) {
    auto f = hash_output(ctx, o.value("path", ""));
    if (!f.ok() || f->sha256 != o.value("sha256", "")) return std::nullopt;
  }
  return prev;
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
          for (const json& r : job.entry["rows"]) job.rows.push_back(row_from(r));
          job.frames = job.entry.value("frames", 0);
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
  SummaryRow row;
  std::vector<OutputFile> outputs;
  StageTimes times;
};

std::vector<Eigen::Vector3d> joint_track(const core::GlobalPoses& poses, int joint) {
  std::vector<Eigen::Vector3d> out;
  if (joint < 0) return out;
  out.reserve(static_cast<size_t>(poses.num_frames));
  for (int f = 0; f < poses.num_frames; ++f) out.push_back(poses.position(f, joint));
  return out;
}

json quantity_json(const core::QuantityStats& q) {
  return {{"samples", q.samples}, {"mean", q.mean}, {"p99", q.p99}, {"max", q.max}};
}

json metrics_json(const core::ClipMetrics& m) {
  json j = {{"num_frames", m.num_frames},
            {"frame_time_s", m.frame_time_s},
            {"scale", m.scale},
            {"penetration", flag_json(m.penetration)},
            {"floating", flag_json(m.floating)},
            {"sliding", flag_json(m.sliding)},
            {"drift", flag_json(m.drift)},
            {"distorted", flag_json(m.distorted)},
            {"penetration_m", quantity_json(m.penetration_m)},
            {"floating_m", quantity_json(m.floating_m)},
            {"sliding_m_s", quantity_json(m.sliding_m_s)},
            {"drift_m", quantity_json(m.drift_m)},
            {"published",
             {{"foot_skating_ratio", m.published.foot_skating_ratio},
              {"penetrate_mm", m.published.penetrate_mm},
              {"float_mm", m.published.float_mm},
              {"skate_mm", m.published.skate_mm},
              {"phys_err_mm", m.published.phys_err_mm}}},
            {"contact_frames", {{"left", m.contacts.foot_frames(0)}, {"right", m.contacts.foot_frames(1)}}}};
  j["root_path_ratio"] = m.root_path_ratio ? json(*m.root_path_ratio) : json(nullptr);
  j["foot_path_ratio"] = m.foot_path_ratio ? json(*m.foot_path_ratio) : json(nullptr);
  return j;
}

json invariants_json(const core::InvariantSummary& s) {
  return {{"frames", s.frames},
          {"unreachable_frames", s.unreachable_frames},
          {"unreachable_leg_frames", s.unreachable_leg_frames},
          {"max_direction_error_deg", s.max_direction_error_deg},
          {"mean_direction_error_deg", s.mean_direction_error_deg},
          {"max_length_ratio_error", s.max_length_ratio_error},
          {"max_foot_orientation_error_deg", s.max_foot_orientation_error_deg},
          {"mean_foot_orientation_error_deg", s.mean_foot_orientation_error_deg},
          {"max_direction_error_all_deg", s.max_direction_error_all_deg},
          {"source_min_toe_height_m", s.source_min_toe_height_m},
          {"target_min_toe_height_m", s.target_min_toe_height_m}};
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
    json entry;
    entry["id"] = job.task.id;
    entry["input"] = job.task.rel_path;
    entry["root"] = ctx->cfg->inputs.roots[job.task.root_index].path;
    entry["sha256"] = lc.sha256;
    entry["bytes"] = lc.bytes;
    if (!lc.clip.info.skeleton_path.empty()) {
      entry["skeleton"] = {{"path", lc.clip.info.skeleton_path}, {"sha256", job.skeleton_sha256}};
    }
    entry["config_fingerprint"] = ctx->fingerprint;
    entry["frames"] = lc.clip.motion.num_frames;
    entry["fps"] = lc.clip.motion.fps();
    entry["declared_frames"] = lc.declared_frames;
    entry["converter_frames_trimmed"] = lc.converter.count;
    entry["frame_rate_source"] = std::string(core::frame_rate_source_name(lc.frame_rate.source));
    entry["unit_m"] = lc.normalise.unit.unit_m;
    entry["unit"] = lc.normalise.unit.unit_name;
    entry["up_axis"] = std::string(core::up_axis_name(lc.normalise.up.axis));
    entry["floor_height_m"] = lc.floor.height_m;
    entry["ground_height_m"] = job.ground_height_m;
    json outputs = json::array(), rows = json::array();
    for (ItemResult& it : items) {
      job.times.retarget_s += it.times.retarget_s;
      job.times.metrics_s += it.times.metrics_s;
      job.times.encode_s += it.times.encode_s;
      job.times.trajectory_s += it.times.trajectory_s;
      job.times.bvh_s += it.times.bvh_s;
      job.times.stats_s += it.times.stats_s;
      job.times.write_s += it.times.write_s;
      for (const OutputFile& f : it.outputs) outputs.push_back({{"path", f.path}, {"sha256", f.sha256}, {"bytes", f.bytes}});
      if (it.error) {
        if (!job.error) fail(job, it.stage, *it.error);
        continue;
      }
      rows.push_back(row_json(it.row));
      job.rows.push_back(it.row);
    }
    entry["outputs"] = outputs;
    entry["rows"] = rows;
    if (job.status == ClipStatus::Failed) {
      job.entry = std::move(entry);
      return;
    }
    entry["status"] = "converted";
    // The clip's own manifest entry, last: its presence says every output is complete.
    double write_s = 0.0;
    auto f = write_output(*ctx, job.task.id + "/clip.json", entry.dump(1) + "\n", &write_s);
    job.times.write_s += write_s;
    if (!f.ok()) fail(job, "export", f.error());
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

    SummaryRow& row = out->row;
    row.target = target.name;
    row.method = variant.label;
    row.frames = metrics.num_frames;
    row.scale = res.scale;
    row.ground_delta_m = res.ground_delta_m;
    row.unreachable_frames = res.unreachable_frames;
    row.penetration = metrics.penetration;
    row.floating = metrics.floating;
    row.sliding = metrics.sliding;
    row.drift = metrics.drift;
    row.distorted = metrics.distorted;
    row.penetration_max_m = metrics.penetration_m.max;
    row.floating_max_m = metrics.floating_m.max;
    row.sliding_max_m_s = metrics.sliding_m_s.max;
    row.drift_max_m = metrics.drift_m.max;
    row.foot_skating_ratio = metrics.published.foot_skating_ratio;
    row.phys_err_mm = metrics.published.phys_err_mm;

    // Exports.
    out->stage = "export";
    const std::string dir = job.task.id + "/" + target.name + "/" + variant.label + "/";
    const int frames = metrics.num_frames;
    auto add = [&](core::Result<OutputFile> f) {
      if (!f.ok()) {
        if (!out->error) out->error = f.error();
        return;
      }
      out->outputs.push_back(std::move(*f));
    };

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
        add(bytes.error());
      } else {
        add(write_output(*ctx, dir + "motion.exr", *bytes, &out->times.write_s));
      }
    }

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
      io::TrajectoryImageOptions opt;
      opt.compression = cfg.outputs.exr_compression;
      const std::string rel = dir + "trajectory.exr";
      std::error_code ec;
      fs::create_directories((ctx->out_dir / rel).parent_path(), ec);
      auto st = io::write_trajectory_image((ctx->out_dir / rel).string(), in, opt);
      out->times.trajectory_s += seconds_since(t0);
      if (!st.ok()) {
        add(st.error());
      } else {
        t0 = Clock::now();
        add(hash_output(*ctx, rel));
        out->times.write_s += seconds_since(t0);
      }
    }

    if (ctx->want_bvh) {
      t0 = Clock::now();
      std::string text = io::format_bvh(res.skeleton, res.motion);
      out->times.bvh_s += seconds_since(t0);
      add(write_output(*ctx, dir + "retargeted.bvh", text, &out->times.write_s));
    }

    if (ctx->want_stats) {
      t0 = Clock::now();
      json stats;
      stats["clip"] = job.task.id;
      stats["source"] = job.task.rel_path;
      stats["source_sha256"] = lc.sha256;
      stats["target"] = {{"name", target.name}, {"spec", target.spec}};
      stats["method"] = variant.label;
      stats["scale"] = res.scale;
      stats["ground_height_m"] = job.ground_height_m;
      stats["ground_delta_m"] = res.ground_delta_m;
      stats["unreachable_frames"] = res.unreachable_frames;
      stats["retargeted"] = metrics_json(metrics);
      stats["source_metrics"] = metrics_json(job.source_metrics);
      stats["invariants"] = invariants_json(invariants.summary);
      std::string text = stats.dump(1) + "\n";
      out->times.stats_s += seconds_since(t0);
      add(write_output(*ctx, dir + "stats.json", text, &out->times.write_s));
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

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string g(double v) { return fmt::format("{:.6g}", v); }

constexpr std::string_view kSummaryCsvHeader =
    "clip,target,method,frames,scale,ground_delta_m,unreachable_frames,penetration_frames,penetration_share,"
    "floating_frames,floating_share,sliding_frames,sliding_share,drift_frames,drift_share,distorted_frames,"
    "distorted_share,penetration_max_m,floating_max_m,sliding_max_m_s,drift_max_m,foot_skating_ratio,phys_err_mm\n";

std::string summary_csv(const std::vector<JobPtr>& jobs) {
  std::string o(kSummaryCsvHeader);
  for (const JobPtr& j : jobs) {
    std::vector<SummaryRow> rows = j->rows;
    std::sort(rows.begin(), rows.end(), [](const SummaryRow& a, const SummaryRow& b) {
      return std::tie(a.target, a.method) < std::tie(b.target, b.method);
    });
    for (const SummaryRow& r : rows) {
      o += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(j->task.id),
                       csv_field(r.target), r.method, r.frames, g(r.scale), g(r.ground_delta_m), r.unreachable_frames,
                       r.penetration.frames, g(r.penetration.share), r.floating.frames, g(r.floating.share),
                       r.sliding.frames, g(r.sliding.share), r.drift.frames, g(r.drift.share), r.distorted.frames,
                       g(r.distorted.share), g(r.penetration_max_m), g(r.floating_max_m), g(r.sliding_max_m_s),
                       g(r.drift_max_m), g(r.foot_skating_ratio), g(r.phys_err_mm));
    }
  }
  return o;
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=+:,") ==
                        std::string::npos) {
    return s;
  }
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string report_md(const RunRequest& req, const RunContext& ctx, const std::vector<JobPtr>& jobs,
                      const RunSummary& s) {
  std::string o = "# Footfall run report\n\n";
  o += fmt::format("Config: `{}` (fingerprint {}). Targets: {}. Methods: {}.\n\n", req.config.source.path,
                   ctx.fingerprint, ctx.targets.size(), ctx.variants.size());
  o += fmt::format("Clips: {} scanned, {} converted, {} up to date, {} failed, {} not run.\n\n", s.clips, s.converted,
                   s.skipped, s.failed, s.not_run);
  o += "## Distortion per clip and method (Table 2 style)\n\n";
  o += "Frames flagged over all targets of the clip (frames x targets), and their share.\n\n";
  o += "| clip | method | frames x targets | penetration | floating | sliding | drift | distorted |\n";
  o += "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const JobPtr& j : jobs) {
    std::map<std::string, std::array<long, 6>> agg;  // method -> frames, pen, flo, sli, dri, dis
    for (const SummaryRow& r : j->rows) {
      auto& a = agg[r.method];
      a[0] += r.frames;
      a[1] += r.penetration.frames;
      a[2] += r.floating.frames;
      a[3] += r.sliding.frames;
      a[4] += r.drift.frames;
      a[5] += r.distorted.frames;
    }
    for (const auto& [method, counts] : agg) {
      const auto& a = counts;  // clang 14 cannot capture a structured binding in a lambda
      auto cell = [&](long n) { return fmt::format("{} ({:.1f} %)", n, a[0] > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(a[0]) : 0.0); };
      o += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", j->task.id, method, a[0], cell(a[1]), cell(a[2]),
                       cell(a[3]), cell(a[4]), cell(a[5]));
    }
  }
  o += "\n## Failures\n\n";
  bool any = false;
  for (const JobPtr& j : jobs) {
    if (j->status != ClipStatus::Failed && j->status != ClipStatus::NotRun) continue;
    any = true;
    o += fmt::format("- **{}** ({}), stage `{}`: ", j->task.id, j->task.rel_path, j->stage);
    o += j->error ? "`" + core::format_error(*j->error) + "`\n" : std::string("not run (fail-fast)\n");
    std::string cmd = "footfall run " + shell_quote(req.config_arg.empty() ? req.config.source.path : req.config_arg);
    for (const std::string& in : req.input_args) cmd += " --input " + shell_quote(in);
    cmd += " --only " + shell_quote(j->task.path) + " --out " + shell_quote(ctx.out_dir.string());
    o += "  re-run: `" + cmd + "`\n";
  }
  if (!any) o += "None.\n";
  return o;
}

// ---------------------------------------------------------------------------------------
// --only: the previous run's clips join the corpus files

// The rows of a summary.csv that summary_csv wrote, by clip id; nullopt if it is not one.
// The numbers round-trip: 6 significant digits read back print as the same text.
std::optional<std::map<std::string, std::vector<SummaryRow>>> rows_from_summary_csv(std::string_view text) {
  if (!text.starts_with(kSummaryCsvHeader)) return std::nullopt;
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = kSummaryCsvHeader.size(); i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c != '"') {
        fields.back() += c;
      } else if (i + 1 < text.size() && text[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      records.push_back(std::move(fields));
      fields.assign(1, "");
    } else {
      fields.back() += c;
    }
  }
  if (quoted || fields.size() != 1 || !fields[0].empty()) return std::nullopt;  // no final newline
  std::map<std::string, std::vector<SummaryRow>> out;
  for (const std::vector<std::string>& f : records) {
    if (f.size() != 23) return std::nullopt;
    bool ok = true;
    const auto num = [&](std::size_t k) {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v);
      ok &= ec == std::errc() && end == f[k].data() + f[k].size();
      return v;
    };
    const auto count = [&](std::size_t k) {
      int v = 0;
      const auto [end, ec] = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v);
      ok &= ec == std::errc() && end == f[k].data() + f[k].size();
      return v;
    };
    SummaryRow r;
    r.target = f[1];
    r.method = f[2];
    r.frames = count(3);
    r.scale = num(4);
    r.ground_delta_m = num(5);
    r.unreachable_frames = count(6);
    core::FlagStats* flags[] = {&r.penetration, &r.floating, &r.sliding, &r.drift, &r.distorted};
    for (std::size_t k = 0; k < 5; ++k) *flags[k] = {count(7 + 2 * k), num(8 + 2 * k)};
    r.penetration_max_m = num(17);
    r.floating_max_m = num(18);
    r.sliding_max_m_s = num(19);
    r.drift_max_m = num(20);
    r.foot_skating_ratio = num(21);
    r.phys_err_mm = num(22);
    if (!ok) return std::nullopt;
    out[f[0]].push_back(std::move(r));
  }
  return out;
}

std::optional<ClipStatus> status_from(const std::string& name) {
  for (ClipStatus s : {ClipStatus::Converted, ClipStatus::Failed, ClipStatus::Skipped, ClipStatus::NotRun}) {
    if (name == status_name(s)) return s;
  }
  return std::nullopt;
}

std::optional<core::Error> error_from(const json& j) {
  if (!j.is_object() || !j.contains("code") || !j["code"].is_string()) return std::nullopt;
  core::Error e;
  bool known = false;
  for (int c = 0; c <= static_cast<int>(core::ErrorCode::Internal) && !known; ++c) {
    known = core::error_code_name(static_cast<core::ErrorCode>(c)) == j["code"].get<std::string>();
    if (known) e.code = static_cast<core::ErrorCode>(c);
  }
  if (!known) return std::nullopt;
  e.file = j.value("file", "");
  e.line = j.value("line", 0);
  e.column = j.value("column", 0);
  e.message = j.value("message", "");
  return e;
}

// The clips of the previous manifest (and rows of its summary.csv) that this run did not
// re-run, as finished jobs, so that the corpus files describe the whole corpus. nullopt
// when they cannot all be restored: then the corpus files must be left as they are.
std::optional<std::vector<JobPtr>> carried_jobs(const json& manifest, std::string_view summary_csv_text,
                                                const std::vector<JobPtr>& rerun) {
  try {
    auto rows = rows_from_summary_csv(summary_csv_text);
    if (!rows || !manifest.contains("clips") || !manifest["clips"].is_array()) return std::nullopt;
    std::set<std::string> rerun_ids;
    for (const JobPtr& j : rerun) rerun_ids.insert(j->task.id);
    std::vector<JobPtr> out;
    for (const json& e : manifest["clips"]) {
      auto job = std::make_shared<ClipJob>();
      job->task.id = e.at("id").get<std::string>();
      if (rerun_ids.count(job->task.id)) continue;
      job->task.rel_path = e.at("input").get<std::string>();
      job->task.path = (fs::path(e.at("root").get<std::string>()) / job->task.rel_path).lexically_normal().string();
      const auto status = status_from(e.at("status").get<std::string>());
      if (!status) return std::nullopt;
      job->status = *status;
      job->stage = e.value("stage", "record");
      if (job->status == ClipStatus::Failed) {
        job->error = error_from(e.value("error", json()));
        if (!job->error) return std::nullopt;
      }
      if (auto it = rows->find(job->task.id); it != rows->end()) job->rows = it->second;
      job->entry = e;
      out.push_back(std::move(job));
    }
    return out;
  } catch (const json::exception&) {
    return std::nullopt;
  }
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
    const auto previous_text = io::read_file_bytes((ctx.out_dir / "manifest.json").string());
    const json previous = previous_text.ok() ? json::parse(*previous_text, nullptr, false) : json();
    const bool have_previous = previous.is_object() && previous.contains("clips");
    if (!req.only.empty() && have_previous && previous.value("config_fingerprint", "") != ctx.fingerprint) {
      outcome.config_errors.push_back(
          {"--only", 0, 0,
           ctx.out_dir.string() + "/manifest.json was written with another config (fingerprint " +
               previous.value("config_fingerprint", "?") + ", this run " + ctx.fingerprint +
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
    json clips = json::array();
    for (const JobPtr& j : results) {
      count_status(s, j->status);
      if (j->status == ClipStatus::Failed) s.failures.push_back({j->task.id, j->task.path, j->stage, *j->error});
      s.outputs += static_cast<int>(j->rows.size());
      if (j->status == ClipStatus::Converted) {
        s.frames += j->frames;
        for (const SummaryRow& r : j->rows) s.target_frames += r.frames;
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

      json e = j->entry.is_object() ? j->entry : json::object();
      e["id"] = j->task.id;
      e["input"] = j->task.rel_path;
      e["root"] = cfg.inputs.roots[j->task.root_index].path;
      e["status"] = status_name(j->status);
      if (j->status == ClipStatus::Failed) {
        e["stage"] = j->stage;
        e["error"] = error_json(*j->error);
      }
      e.erase("rows");  // the statistics are summary.csv's
      clips.push_back(std::move(e));
    }

    // --only: the corpus files cover this run's clips and the previous manifest's others,
    // or are not written at all when that cannot be done.
    std::vector<JobPtr> corpus = results;
    RunSummary corpus_counts = s;
    if (!req.only.empty()) {
      const auto csv = io::read_file_bytes((ctx.out_dir / "summary.csv").string());
      const auto carried = have_previous && csv.ok() ? carried_jobs(previous, *csv, results) : std::nullopt;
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
      std::sort(clips.begin(), clips.end(), [](const json& a, const json& b) { return a["id"] < b["id"]; });
    }

    json manifest;
    manifest["footfall_version"] = ctx.version;
    manifest["config"] = cfg.source.path;
    manifest["config_fingerprint"] = ctx.fingerprint;
    manifest["targets"] = json::array();
    for (const ResolvedTarget& t : ctx.targets) manifest["targets"].push_back({{"name", t.name}, {"spec", t.spec}});
    manifest["methods"] = json::array();
    for (const Variant& v : ctx.variants) manifest["methods"].push_back(v.label);
    const RunSummary& c = corpus_counts;
    manifest["counts"] = {{"clips", c.clips},     {"converted", c.converted}, {"skipped", c.skipped},
                          {"failed", c.failed},   {"not_run", c.not_run},     {"outputs", c.outputs}};
    manifest["clips"] = clips;
    manifest["timings"] = "run-log.json";
    std::string manifest_text = manifest.dump(1) + "\n";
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
      json stale = json::array();
      for (const ListedFile& f : stale_files(ctx.out_dir, *before, *now))
        stale.push_back({{"path", f.path}, {"sha256", f.sha256}, {"clip", f.clip_id}});
      if (!stale.empty()) {
        manifest["stale"] = std::move(stale);
        manifest_text = manifest.dump(1) + "\n";
      }
    }
    auto st1 = io::write_file_atomic((ctx.out_dir / "manifest.json").string(), manifest_text);
    auto st2 = io::write_file_atomic((ctx.out_dir / "summary.csv").string(), summary_csv(corpus));
    auto st3 = io::write_file_atomic((ctx.out_dir / "report.md").string(), report_md(req, ctx, corpus, c));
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
