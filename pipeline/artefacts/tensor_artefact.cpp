// `tensor`: motion.exr, the motion tensor (docs/formats.md): every joint's position and
// rotation per frame, plus per-frame channels (root, contacts, flags, reachability). One
// file per target x method, or (per-clip layout) one OUT/<id>/motion.exr holding each
// target x method's tensor as the parts "<target>/<method>/joints" and ".../frames".
#include "io/exr/motion_tensor.h"
#include "pipeline/artefacts.h"

namespace footfall::pipeline {
namespace {

io::TensorInput tensor_input(const ArtefactInput& in) {
  const core::RetargetResult& res = in.result();
  const core::GlobalPoses& poses = in.poses();
  const core::ClipMetrics& metrics = in.metrics();
  const core::FootContacts& contacts = in.clip.source_metrics.contacts;
  io::TensorInput t;
  t.skeleton = &res.skeleton;
  t.motion = &res.motion;
  t.poses = &poses;
  t.frame_channel_names = {"root.x",      "root.y",   "root.z",  "contact.left", "contact.right",
                           "penetration", "floating", "sliding", "drift",        "distorted",
                           "reachable.left", "reachable.right"};
  const size_t nc = t.frame_channel_names.size();
  const int frames = metrics.num_frames;
  t.frame_channels.resize(static_cast<size_t>(frames) * nc);
  for (int f = 0; f < frames; ++f) {
    float* c = &t.frame_channels[static_cast<size_t>(f) * nc];
    const Eigen::Vector3d& root = poses.position(f, 0);
    const core::FrameFlags& fl = metrics.flags[static_cast<size_t>(f)];
    const auto bit = [](bool b) { return b ? 1.0f : 0.0f; };
    c[0] = static_cast<float>(root.x());
    c[1] = static_cast<float>(root.y());
    c[2] = static_cast<float>(root.z());
    c[3] = bit(contacts.foot(f, 0));
    c[4] = bit(contacts.foot(f, 1));
    c[5] = bit(fl.penetration);
    c[6] = bit(fl.floating);
    c[7] = bit(fl.sliding);
    c[8] = bit(fl.drift);
    c[9] = bit(fl.distorted());
    c[10] = bit(res.reachable(f, core::Side::Left));
    c[11] = bit(res.reachable(f, core::Side::Right));
  }
  const ClipTask& task = in.clip.outcome.task;
  t.string_attributes = {{"source", task.rel_path},          {"sourceSha256", in.clip.loaded->sha256},
                         {"clipId", task.id},                {"target", in.target.spec},
                         {"targetName", in.target.name},     {"method", in.variant.label},
                         {"configFingerprint", in.ctx.fingerprint}};
  t.layout = in.ctx.cfg->outputs.tensor_layout;
  t.fps = res.motion.fps();
  t.scale = res.scale;
  t.footfall_version = in.ctx.version;
  return t;
}

class TensorArtefact final : public ArtefactWriter {
 public:
  std::string_view name() const override { return "tensor"; }
  core::Result<PreparedFile> prepare(const ArtefactInput& in, StageTimes* times) const override {
    auto t0 = Clock::now();
    (void)in.poses();  // every joint's globals, timed apart from the encoder
    times->export_fk_s += seconds_since(t0);
    t0 = Clock::now();
    io::ExrOptions exr;
    exr.pixel = in.ctx.cfg->outputs.exr_pixel_type;
    exr.compression = in.ctx.cfg->outputs.exr_compression;
    auto bytes = io::encode_motion_tensor(tensor_input(in), exr);
    times->encode_s += seconds_since(t0);
    if (!bytes.ok()) {
      core::Error e = bytes.error();
      e.file = in.clip.outcome.task.path;  // the encoder names no file
      e.message = "target '" + in.target.name + "', " + in.variant.label + ": motion tensor: " + e.message;
      return e;
    }
    return PreparedFile{"motion.exr", std::move(*bytes)};
  }
  std::string_view clip_file() const override { return "motion.exr"; }
  // The items' encoded tensors, their compressed chunks copied as they are (no re-encoding).
  core::Result<std::string> combine(const RunContext&, const ParsedClip& clip, std::span<const ItemFile> items,
                                    StageTimes* times) const override {
    return join_exr_items(clip, items, "motion tensors", times);
  }
};

}  // namespace

const ArtefactWriter& tensor_artefact() {
  static const TensorArtefact writer;
  return writer;
}

}  // namespace footfall::pipeline
