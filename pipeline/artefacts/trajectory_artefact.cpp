// `trajectory`: trajectory.exr, heel and toe heights over time and paths from above, the
// source (scaled) against the result (docs/formats.md). One image per target x method, or
// (per-clip layout) one OUT/<id>/trajectory.exr with each as the part "<target>/<method>".
#include "io/exr/trajectory_image.h"
#include "pipeline/artefacts.h"

namespace footfall::pipeline {
namespace {

// A joint's positions over the clip from packed tracks that hold it
// (ParsedClip::tracked_joints); empty for joint -1.
std::vector<Eigen::Vector3d> joint_track(const core::JointTracks& tracks, int joint) {
  std::vector<Eigen::Vector3d> out;
  if (joint < 0) return out;
  const int slot = tracks.slot(joint);
  if (slot < 0) return out;
  out.reserve(static_cast<size_t>(tracks.num_frames));
  for (int f = 0; f < tracks.num_frames; ++f) out.push_back(tracks.position(f, slot));
  return out;
}

io::TrajectoryInput trajectory_input(const ArtefactInput& in) {
  const LoadedClip& lc = *in.clip.loaded;
  const core::RetargetResult& res = in.result();
  const int frames = in.metrics().num_frames;
  // The source scaled the way the method scales the root: about (x_a, ground, z_a).
  Eigen::Vector3d anchor(0.0, in.clip.ground_height_m, 0.0);
  if (in.ctx.cfg->retarget.anchor_first_frame && !res.root_carriers.empty()) {
    const Eigen::Vector3d r0 = lc.poses.position(0, res.root_carriers.back());
    anchor.x() = r0.x();
    anchor.z() = r0.z();
  }
  auto scaled = [&](std::vector<Eigen::Vector3d> v) {
    for (auto& p : v) p = anchor + res.scale * (p - anchor);
    return v;
  };
  io::TrajectoryInput t;
  t.root_m = joint_track(in.tracks(), in.clip.pelvis);
  for (int side = 0; side < 2; ++side) {
    const auto s = static_cast<size_t>(side);
    const core::LegChain& leg = lc.legs.legs[s];
    const int tip = leg.toe_tip >= 0 && leg.toe_tip != leg.ankle ? leg.toe_tip : -1;
    t.source[s].heel_m = scaled(joint_track(in.clip.source_tracks, leg.ankle));
    t.source[s].toe_m = scaled(joint_track(in.clip.source_tracks, tip));
    t.retargeted[s].heel_m = joint_track(in.tracks(), leg.ankle);
    t.retargeted[s].toe_m = joint_track(in.tracks(), tip);
    t.contact[s].resize(static_cast<size_t>(frames));
    for (int f = 0; f < frames; ++f) t.contact[s][static_cast<size_t>(f)] = in.clip.source_metrics.contacts.foot(f, side);
  }
  t.distorted.resize(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) t.distorted[static_cast<size_t>(f)] = in.metrics().flags[static_cast<size_t>(f)].distorted();
  t.title = in.clip.outcome.task.id + " / " + in.target.name + " / " + in.variant.label;
  t.ground_y_m = in.clip.ground_height_m;
  t.frame_time_s = lc.clip.motion.frame_time_s;  // after any resampling
  return t;
}

class TrajectoryArtefact final : public ArtefactWriter {
 public:
  std::string_view name() const override { return "trajectory"; }
  core::Result<PreparedFile> prepare(const ArtefactInput& in, StageTimes* times) const override {
    const auto t0 = Clock::now();
    io::TrajectoryImageOptions opt;
    opt.compression = in.ctx.cfg->outputs.exr_compression;
    auto bytes = io::encode_trajectory_image(trajectory_input(in), opt);
    times->trajectory_s += seconds_since(t0);
    if (!bytes.ok()) {
      core::Error e = bytes.error();
      e.file = in.clip.outcome.task.path;
      e.message = "target '" + in.target.name + "', " + in.variant.label + ": trajectory image: " + e.message;
      return e;
    }
    return PreparedFile{"trajectory.exr", std::move(*bytes)};
  }
  std::string_view clip_file() const override { return "trajectory.exr"; }
  // The items' images as the parts "<target>/<method>", compressed chunks copied as they are.
  core::Result<std::string> combine(const RunContext&, const ParsedClip& clip, std::span<const ItemFile> items,
                                    StageTimes* times) const override {
    return join_exr_items(clip, items, "trajectory images", times);
  }
};

}  // namespace

const ArtefactWriter& trajectory_artefact() {
  static const TrajectoryArtefact writer;
  return writer;
}

}  // namespace footfall::pipeline
