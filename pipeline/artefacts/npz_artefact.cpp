// `npz`: motion.npz, one per target x method in every layout (OUT/<id>/<target>/<method>/
// motion.npz), AMASS-like and self-describing: the skeleton, the motion as local rotations
// and translations and as global positions, the source's foot contacts, and where it came
// from (docs/python.md, "The npz artefact", lists every field). numpy.load reads it with
// no pickling. Opt-in: not in the default outputs.artefacts.
#include <array>

#include "core/contacts.h"
#include "io/npz/npz.h"
#include "pipeline/artefacts.h"

namespace footfall::pipeline {
namespace {

// The contacts' columns: heel (the ankle point) and toe (the toe joint or the toe tip) of
// each foot, in HumanML3D's order of its foot-contact features (left first).
constexpr std::array<std::string_view, 4> kContactNames = {"left_heel", "left_toe", "right_heel", "right_toe"};

std::vector<std::uint8_t> heel_toe_contacts(const core::FootContacts& c) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(c.num_frames) * kContactNames.size());
  for (int f = 0; f < c.num_frames; ++f) {
    for (int foot = 0; foot < core::kNumFeet; ++foot) {
      const auto at = static_cast<std::size_t>(f) * kContactNames.size() + static_cast<std::size_t>(2 * foot);
      out[at] = c.point(f, foot, static_cast<int>(core::FootPoint::Ankle));
      out[at + 1] = c.point(f, foot, static_cast<int>(core::FootPoint::Toe)) ||
                    c.point(f, foot, static_cast<int>(core::FootPoint::ToeTip));
    }
  }
  return out;
}

std::vector<io::NpyArray> npz_arrays(const ArtefactInput& in) {
  const core::RetargetResult& res = in.result();
  const core::Skeleton& sk = res.skeleton;
  const core::Motion& m = res.motion;
  const core::GlobalPoses& poses = in.poses();
  const std::int64_t frames = m.num_frames, joints = m.num_joints;
  std::vector<std::string> names;
  std::vector<std::int32_t> parents;
  std::vector<float> offsets;
  for (const core::Joint& j : sk.joints) {
    names.push_back(j.name);
    parents.push_back(j.parent);
    for (int a = 0; a < 3; ++a) offsets.push_back(static_cast<float>(j.offset[a]));
  }
  const std::size_t n = static_cast<std::size_t>(frames * joints);
  std::vector<float> rotations(n * 4), translations(n * 3), positions(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond& q = m.rotations[i];
    rotations[4 * i + 0] = static_cast<float>(q.x());
    rotations[4 * i + 1] = static_cast<float>(q.y());
    rotations[4 * i + 2] = static_cast<float>(q.z());
    rotations[4 * i + 3] = static_cast<float>(q.w());
    for (int a = 0; a < 3; ++a) {
      translations[3 * i + static_cast<std::size_t>(a)] = static_cast<float>(m.translations[i][a]);
      positions[3 * i + static_cast<std::size_t>(a)] = static_cast<float>(poses.positions[i][a]);
    }
  }
  const core::FootContacts& contacts = in.clip.source_metrics.contacts;
  const std::vector<std::string> contact_names(kContactNames.begin(), kContactNames.end());
  const ClipTask& task = in.clip.outcome.task;
  std::vector<io::NpyArray> a;
  a.push_back(io::npy_scalar_float64("mocap_framerate", m.fps()));
  a.push_back(io::npy_strings("joint_names", names));
  a.push_back(io::npy_int32("parents", {joints}, parents));
  a.push_back(io::npy_float32("offsets", {joints, 3}, offsets));
  a.push_back(io::npy_float32("rotations", {frames, joints, 4}, rotations));
  a.push_back(io::npy_float32("translations", {frames, joints, 3}, translations));
  a.push_back(io::npy_float32("positions", {frames, joints, 3}, positions));
  a.push_back(io::npy_bool("contacts", {contacts.num_frames, 4}, heel_toe_contacts(contacts)));
  a.push_back(io::npy_strings("contact_names", contact_names));
  a.push_back(io::npy_scalar_float64("scale", res.scale));
  a.push_back(io::npy_string("target", in.target.spec));
  a.push_back(io::npy_string("target_name", in.target.name));
  a.push_back(io::npy_string("method", in.variant.label));
  a.push_back(io::npy_string("clip_id", task.id));
  a.push_back(io::npy_string("source", task.rel_path));
  a.push_back(io::npy_string("source_sha256", in.clip.loaded->sha256));
  a.push_back(io::npy_string("footfall_version", in.ctx.version));
  return a;
}

class NpzArtefact final : public ArtefactWriter {
 public:
  std::string_view name() const override { return "npz"; }
  bool on_by_default() const override { return false; }
  core::Result<PreparedFile> prepare(const ArtefactInput& in, StageTimes* times) const override {
    auto t0 = Clock::now();
    (void)in.poses();  // every joint's globals, timed apart from the encoder
    times->export_fk_s += seconds_since(t0);
    t0 = Clock::now();
    auto bytes = io::encode_npz(npz_arrays(in), io::NpzCompression::Deflate);
    times->npz_s += seconds_since(t0);
    if (!bytes.ok()) return item_error(in, "npz", bytes.error());
    return PreparedFile{"motion.npz", std::move(*bytes)};
  }
};

}  // namespace

const ArtefactWriter& npz_artefact() {
  static const NpzArtefact writer;
  return writer;
}

}  // namespace footfall::pipeline
