// `humanml3d`: the folder OUT/humanml3d/ laid out as HumanML3D's (docs/python.md, "The
// humanml3d artefact"). Per clip x target x method, under an id (humanml3d_item_id):
//   joints/ID.npy          T x 22 x 3, global positions at 20 fps (process_file's input)
//   new_joints/ID.npy      (T-1) x 22 x 3 and
//   new_joint_vecs/ID.npy  (T-1) x 263, core::compute_humanml3d (HumanML3D's process_file);
// after every clip (finish_corpus), from the new_joint_vecs files on disk, so that an
// incremental or --only run describes the whole corpus:
//   Mean.npy, Std.npy      core::compute_humanml3d_stats (HumanML3D's mean/variance step)
//   index.csv              id,source_clip,target,method,mirrored,frames
//   train.txt, val.txt, test.txt   a seeded split by source clip.
// The 22 joints come from the joint map (core/humanml3d_joint_map.h). Opt-in.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "core/humanml3d.h"
#include "core/humanml3d_joint_map.h"
#include "core/resample.h"
#include "io/file_bytes.h"
#include "io/npz/npy.h"
#include "io/report/corpus_files.h"
#include "pipeline/artefacts.h"
#include "pipeline/output_tree.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kFolder = kHumanMl3dFolder;
constexpr std::string_view kSplitNames[] = {"train", "val", "test"};

// A clip id's characters as an id's: '/' -> '+' (a clip id's components never hold '/'),
// and the two characters that would make the id ambiguous, '+' and '%', percent-encoded.
// Target names ([A-Za-z0-9._-]) and method labels hold neither, so the id is one-to-one.
std::string humanml3d_item_id(const std::string& clip_id, const std::string& target, const std::string& method) {
  std::string out;
  for (char c : clip_id) {
    if (c == '/') out += '+';
    else if (c == '+') out += "%2B";
    else if (c == '%') out += "%25";
    else out += c;
  }
  return out + "+" + target + "+" + method;
}

std::string item_path(std::string_view sub, const std::string& id) {
  return std::string(kFolder) + "/" + std::string(sub) + "/" + id + ".npy";
}

// The joint map of a skeleton: the config's mapping, its preset, or (auto) the first preset
// the skeleton has every joint of.
core::Result<core::HumanMl3dJointIndices> joint_indices(const HumanMl3dConfig& cfg, const core::Skeleton& skeleton) {
  std::optional<core::HumanMl3dJointMap> map = cfg.joint_map;
  if (!map && cfg.joint_map_preset != "auto") map = core::humanml3d_joint_map_preset(cfg.joint_map_preset);
  if (!map) {
    const core::HumanMl3dJointMapPreset* preset = core::detect_humanml3d_joint_map(skeleton);
    if (!preset) {
      std::vector<std::string_view> names;
      for (const core::HumanMl3dJointMapPreset& p : core::kHumanMl3dJointMapPresets) names.push_back(p.name);
      return core::make_error(core::ErrorCode::Mapping, "", 0, 0,
                              fmt::format("no HumanML3D joint map preset ({}) fits this skeleton; name its 22 joints "
                                          "in outputs.humanml3d.joint_map",
                                          fmt::join(names, ", ")));
    }
    map = core::humanml3d_joint_map_preset(preset->name);
  }
  return core::resolve_humanml3d_joints(skeleton, *map);
}

// The 22 joints of a motion at 20 fps (core::resample_motion: slerped locals, so bones keep
// their lengths), frames x 22 x 3.
core::Result<std::vector<float>> joints_20fps(const core::Skeleton& skeleton, const core::Motion& motion,
                                              const core::HumanMl3dJointIndices& joints) {
  auto m = core::resample_motion(motion, core::kHumanMl3dFps);
  if (!m.ok()) return m.error();
  core::GlobalPoses poses;
  core::forward_kinematics(skeleton, *m, &poses);
  std::vector<float> out;
  core::gather_humanml3d_joints(poses, joints, &out);
  return out;
}

core::Result<core::HumanMl3dOffsets> uniform_offsets(const HumanMl3dConfig& cfg) {
  const std::string& path = cfg.skeleton;
  if (path.ends_with(".npy") || path.ends_with(".NPY")) {
    auto bytes = io::read_file_bytes(path);
    if (!bytes.ok()) return bytes.error();
    auto joints = io::decode_npy_float32(*bytes, path);
    if (!joints.ok()) return joints.error();
    if (joints->shape.size() != 3 || joints->shape[0] < 1 || joints->shape[1] != core::kHumanMl3dJoints ||
        joints->shape[2] != 3) {
      return core::make_error(core::ErrorCode::InvalidArgument, path, 0, 0,
                              "expected joints of shape frames x 22 x 3 (HumanML3D's joints/ or new_joints/ files)");
    }
    return core::humanml3d_offsets(std::span<const float>(joints->values).first(core::kHumanMl3dJoints * 3));
  }
  auto target = read_target_skeleton(path);
  if (!target.ok()) return target.error();
  auto indices = joint_indices(cfg, target->skeleton);
  if (!indices.ok()) {
    core::Error e = indices.error();
    e.file = path;
    return e;
  }
  // The rest pose: the bone lengths are what humanml3d_offsets keeps.
  core::Motion rest;
  rest.resize(1, target->skeleton.num_joints());
  for (int j = 0; j < rest.num_joints; ++j) rest.translation(0, j) = target->skeleton.joints[static_cast<size_t>(j)].offset;
  core::GlobalPoses poses;
  core::forward_kinematics(target->skeleton, rest, &poses);
  std::vector<float> frame;
  core::gather_humanml3d_joints(poses, *indices, &frame);
  return core::humanml3d_offsets(frame);
}

// The clip's split: by a hash of the seed and its clip id alone, so that a clip keeps its
// split when the corpus grows and every body of it lands in the same one.
std::string_view split_of(const HumanMl3dConfig& cfg, const std::string& clip_id) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char c : clip_id) h = (h ^ c) * 1099511628211ull;
  std::uint64_t z = h + cfg.split_seed * 0x9E3779B97F4A7C15ull;  // SplitMix64's finaliser
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  const double u = static_cast<double>(z >> 11) * 0x1.0p-53;  // uniform in [0, 1)
  if (u < cfg.test_fraction) return kSplitNames[2];
  if (u < cfg.test_fraction + cfg.val_fraction) return kSplitNames[1];
  return kSplitNames[0];
}

class HumanMl3dArtefact final : public ArtefactWriter {
 public:
  std::string_view name() const override { return kFolder; }
  bool on_by_default() const override { return false; }

  core::Result<PreparedFile> prepare(const ArtefactInput&, StageTimes*) const override {
    return core::make_error(core::ErrorCode::Internal, "", 0, 0, "humanml3d prepares its files in prepare_files");
  }

  core::Result<std::vector<PreparedFile>> prepare_files(const ArtefactInput& in, StageTimes* times) const override {
    const auto t0 = Clock::now();
    const HumanMl3dConfig& cfg = in.ctx.cfg->outputs.humanml3d;
    const core::RetargetResult& res = in.result();
    const auto fail = [&](const core::Error& e) { return item_error(in, kFolder, e); };
    auto indices = joint_indices(cfg, res.skeleton);
    if (!indices.ok()) return fail(indices.error());
    auto joints = joints_20fps(res.skeleton, res.motion, *indices);
    if (!joints.ok()) return fail(joints.error());
    const int frames = static_cast<int>(joints->size() / (core::kHumanMl3dJoints * 3));
    core::HumanMl3dOptions options;
    options.uniform_skeleton = in.ctx.humanml3d_uniform;
    auto motion = core::compute_humanml3d(*joints, frames, options);
    if (!motion.ok()) return fail(motion.error());
    const std::string id = humanml3d_item_id(in.clip.outcome.task.id, in.target.name, in.variant.label);
    const std::int64_t j = core::kHumanMl3dJoints, rows = motion->num_rows;
    std::vector<PreparedFile> out;
    out.push_back({id + ".npy", io::encode_npy(io::npy_float32("", {frames, j, 3}, *joints)), item_path("joints", id)});
    out.push_back({id + ".npy", io::encode_npy(io::npy_float32("", {rows, j, 3}, motion->new_joints_m)),
                   item_path("new_joints", id)});
    out.push_back({id + ".npy", io::encode_npy(io::npy_float32("", {rows, core::kHumanMl3dFeatures}, motion->features)),
                   item_path("new_joint_vecs", id)});
    times->humanml3d_s += seconds_since(t0);
    return out;
  }

  void prepare_run(RunContext& ctx, std::vector<ConfigError>* errors) const override {
    const HumanMl3dConfig& cfg = ctx.cfg->outputs.humanml3d;
    if (cfg.proportions != HumanMl3dProportions::Uniform) return;
    auto offsets = uniform_offsets(cfg);
    if (offsets.ok()) {
      ctx.humanml3d_uniform = *offsets;
      return;
    }
    const std::string key = "outputs.humanml3d.skeleton";
    const auto& marks = ctx.cfg->source.key_marks;
    const auto it = marks.find(key);
    const SourceMark at = it == marks.end() ? SourceMark{} : it->second;
    errors->push_back({key, at.line, at.column, "the uniform skeleton: " + core::format_error(offsets.error())});
  }

  core::Status finish_corpus(const RunContext& ctx, std::span<const OutcomePtr> corpus, StageTimes* times) const override {
    const auto t0 = Clock::now();
    const HumanMl3dConfig& cfg = ctx.cfg->outputs.humanml3d;
    std::vector<const ClipOutcome*> clips;
    for (const OutcomePtr& o : corpus)
      if (o->status == ClipStatus::Converted || o->status == ClipStatus::Skipped) clips.push_back(o.get());
    std::sort(clips.begin(), clips.end(), [](const ClipOutcome* a, const ClipOutcome* b) { return a->task.id < b->task.id; });

    std::string index = "id,source_clip,target,method,mirrored,frames\n";
    std::string splits[std::size(kSplitNames)];
    std::vector<std::vector<float>> vecs;
    for (const ClipOutcome* clip : clips) {
      std::string& split = splits[std::find(std::begin(kSplitNames), std::end(kSplitNames), split_of(cfg, clip->task.id)) -
                                  std::begin(kSplitNames)];
      for (const ResolvedTarget& target : ctx.targets) {
        for (const Variant& variant : ctx.variants) {
          const std::string id = humanml3d_item_id(clip->task.id, target.name, variant.label);
          const std::string path = (ctx.out_dir / item_path("new_joint_vecs", id)).string();
          auto bytes = io::read_file_bytes(path);
          if (!bytes.ok()) return bytes.error();
          auto rows = io::decode_npy_float32(*bytes, path);
          if (!rows.ok()) return rows.error();
          if (rows->shape.size() != 2 || rows->shape[1] != core::kHumanMl3dFeatures) {
            return core::make_error(core::ErrorCode::Syntax, path, 0, 0, "expected rows x 263 feature rows");
          }
          index += fmt::format("{},{},{},{},false,{}\n", io::csv_field(id), io::csv_field(clip->task.id),
                               target.name, variant.label, rows->shape[0] + 1);
          split += id + "\n";
          vecs.push_back(std::move(rows->values));
        }
      }
    }
    const fs::path dir = ctx.out_dir / std::string(kFolder);
    std::vector<std::pair<std::string, std::string>> files{{"index.csv", std::move(index)}};
    for (std::size_t s = 0; s < std::size(kSplitNames); ++s) files.emplace_back(std::string(kSplitNames[s]) + ".txt", splits[s]);
    std::vector<std::span<const float>> spans(vecs.begin(), vecs.end());
    if (!spans.empty()) {  // a corpus without a converted clip has no statistics
      auto stats = core::compute_humanml3d_stats(spans);
      if (!stats.ok()) return stats.error();
      files.emplace_back("Mean.npy", io::encode_npy(io::npy_float32("", {core::kHumanMl3dFeatures}, stats->mean)));
      files.emplace_back("Std.npy", io::encode_npy(io::npy_float32("", {core::kHumanMl3dFeatures}, stats->std)));
    }
    for (const auto& [name, bytes] : files) {
      if (auto st = io::write_file_atomic((dir / name).string(), bytes); !st.ok()) return st;
    }
    times->humanml3d_s += seconds_since(t0);
    return core::Ok{};
  }
};

}  // namespace

const ArtefactWriter& humanml3d_artefact() {
  static const HumanMl3dArtefact writer;
  return writer;
}

}  // namespace footfall::pipeline
