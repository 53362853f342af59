#include "pipeline/nightly.h"

#include <filesystem>

#include <fmt/format.h>

#include "core/leg_chain.h"
#include "core/skeleton.h"
#include "io/exr/motion_tensor.h"
#include "io/file_bytes.h"
#include "pipeline/config.h"

namespace footfall::pipeline {
namespace {

std::string join(const std::string& dir, const std::string& rel) { return (std::filesystem::path(dir) / rel).string(); }

// The joint map the run used for this clip: its config's, when the config at the recorded
// path still has the run's fingerprint and lists the clip's root. Else empty (name detection).
core::LegJointMap run_joint_map(const io::CorpusManifest& m, const io::ClipEntry& clip, std::string* how) {
  *how = "by joint name";
  if (m.config.empty()) return {};
  auto config = load_config(m.config);
  if (!config.ok() || config_fingerprint(*config) != m.config_fingerprint) return {};
  for (std::size_t i = 0; i < config->inputs.roots.size(); ++i) {
    if (config->inputs.roots[i].path == clip.root) {
      core::LegJointMap map = resolve_clip_settings(config->inputs, i, clip.input).joint_map;
      if (!map.empty()) *how = "by the joint map of " + m.config;
      return map;
    }
  }
  return {};
}

}  // namespace

core::Result<io::RunRecords> load_run_records(const std::string& out_dir) {
  io::RunRecords run;
  const std::string manifest_path = join(out_dir, "manifest.json");
  auto text = io::read_file_bytes(manifest_path);
  if (!text.ok()) return text.error();
  auto manifest = io::parse_manifest_json(*text, manifest_path);
  if (!manifest.ok()) return manifest.error();
  run.manifest = std::move(*manifest);
  const std::string summary_path = join(out_dir, "summary.csv");
  auto csv = io::read_file_bytes(summary_path);
  if (!csv.ok()) return csv.error();
  auto rows = io::parse_summary_csv(*csv);
  if (!rows) {
    return core::make_error(core::ErrorCode::Syntax, summary_path, 0, 0,
                            "not a summary.csv as footfall run writes it (header, rows, final newline)");
  }
  run.rows = std::move(*rows);
  return run;
}

io::FootPlot foot_plot(const std::string& out_dir, const io::RunRecords& run, const core::RetargetStats& row) {
  io::FootPlot p;
  p.clip = row.subject.clip;
  p.target = row.subject.target_name;
  p.method = core::method_label(row);
  p.share = row.retarget.distorted.share;
  p.motion_file = p.clip + "/motion.exr";
  const io::ClipEntry* clip = nullptr;
  for (const io::ClipEntry& c : run.manifest.clips) {
    if (c.id == p.clip) clip = &c;
  }
  if (!clip) {
    p.note = "the manifest has no clip " + p.clip;
    return p;
  }
  if (clip->facts) p.ground_m = clip->facts->ground_height_m;
  auto tensor = io::read_motion_tensor(join(out_dir, p.motion_file), p.target + "/" + p.method);
  if (!tensor.ok()) {
    p.note = core::format_error(tensor.error());
    return p;
  }
  p.fps = tensor->fps;
  core::Skeleton skeleton;
  for (int j = 0; j < tensor->num_joints; ++j) {
    const int parent = tensor->parents[static_cast<size_t>(j)];
    if (parent < -1 || parent >= j) {
      p.note = fmt::format("{}: joint {} has parent {}, not an earlier joint", p.motion_file, j, parent);
      return p;
    }
    core::Joint joint;
    joint.name = tensor->joint_names[static_cast<size_t>(j)];
    joint.parent = parent;
    joint.end_site = tensor->end_sites[static_cast<size_t>(j)];
    skeleton.joints.push_back(std::move(joint));
  }
  std::string how;
  const core::LegJointMap map = run_joint_map(run.manifest, *clip, &how);
  auto legs = core::find_leg_chains(skeleton, map);
  if (!legs.ok()) {
    p.note = core::format_error(legs.error());
    return p;
  }
  auto track = [&](int joint, bool left, bool toe) {
    io::HeightTrack t;
    t.left = left;
    t.toe = toe;
    t.label = fmt::format("{} {} ({})", left ? "left" : "right", toe ? "toe" : "heel",
                          tensor->joint_names[static_cast<size_t>(joint)]);
    for (int f = 0; f < tensor->num_frames; ++f) t.height_m.push_back(tensor->positions[tensor->index(f, joint) * 3 + 1]);
    return t;
  };
  for (core::Side side : {core::Side::Left, core::Side::Right}) {
    const core::LegChain& leg = legs->leg(side);
    p.tracks.push_back(track(leg.ankle, side == core::Side::Left, false));
    p.tracks.push_back(track(leg.toe_tip, side == core::Side::Left, true));
  }
  const int distorted = tensor->frame_channel("distorted");
  if (distorted >= 0) {
    const std::size_t n = tensor->frame_channel_names.size();
    for (int f = 0; f < tensor->num_frames; ++f) {
      p.distorted.push_back(tensor->frame_channels[static_cast<size_t>(f) * n + static_cast<size_t>(distorted)] > 0.5f);
    }
  }
  p.note = "feet found " + how;
  return p;
}

core::Status write_report_html(const std::string& out_dir, const io::RunRecords& run, const io::RunDiff* diff,
                               const std::string& old_label, const std::string& new_label) {
  io::ReportPage page;
  page.manifest = &run.manifest;
  page.rows = &run.rows;
  page.diff = diff;
  page.diff_old_label = old_label;
  page.diff_new_label = new_label;
  for (const core::RetargetStats* row : io::worst_rows(run.rows, kReportWorstClips)) {
    page.worst.push_back(foot_plot(out_dir, run, *row));
  }
  return io::write_file_atomic(join(out_dir, "report.html"), io::format_report_html(page));
}

}  // namespace footfall::pipeline
