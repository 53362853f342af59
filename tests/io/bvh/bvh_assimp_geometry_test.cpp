// The geometry of every BVH Footfall writes, as a reader Footfall did not write sees it:
// assimp's BVH importer (C++ API). Its node animation (a position and a rotation key per
// frame, or the OFFSET where a joint has no position key), composed down the hierarchy
// here, must put every joint and end site where Footfall's forward kinematics puts it, at
// every frame, within 1e-6 m; and Footfall must read the file back to the same positions.
// Skeleton conventions: cgspeed MotionBuilder (data/cmu-bvh), cgspeed 3dsMax
// (data/cmu-bvh-alt/131_01_max.bvh), CMU ASF/AMC (data/cmu-asf-amc), the bundled fixture
// tests/data/bvh/good/replace_translation_every_joint.bvh (translation keyed on every
// joint, replacing the OFFSET, a root with a non-zero OFFSET: the Bandai Namco layout) and,
// when ../shared/data is present, the Bandai Namco clips themselves. Each is written twice:
// re-exported as read (file units) and retargeted onto uniform-60 (metres) by
// core::retarget, the method `footfall retarget` runs. Skipped when assimp is absent.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/clip.h"
#include "core/kinematics.h"
#include "core/leg_chain.h"
#include "core/normalise.h"
#include "core/proportions.h"
#include "core/retarget.h"
#include "io/bvh/bvh_reader.h"
#include "io/bvh/bvh_writer.h"
#include "io/file_bytes.h"
#include "io/read_clip.h"
#include "tests/test_support.h"

#if FOOTFALL_HAVE_ASSIMP
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#endif

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

// Metres, as the task states the bound; file-unit errors are converted by the clip's unit.
constexpr double kTolerance_m = 1e-6;

struct Source {
  std::string label;     // the skeleton convention
  fs::path motion;
  fs::path skeleton;     // the ASF of an AMC, else empty
};

fs::path data(const char* rel) { return test::source_dir() / rel; }

std::vector<Source> bundled_sources() {
  std::vector<Source> out;
  for (const char* name : {"07_12.bvh", "16_05.bvh", "75_16.bvh"}) {
    out.push_back({"cgspeed MotionBuilder", data("data/cmu-bvh") / name, {}});
  }
  out.push_back({"cgspeed 3dsMax", data("data/cmu-bvh-alt/131_01_max.bvh"), {}});
  out.push_back({"CMU ASF/AMC", data("data/cmu-asf-amc/02_03.amc"), data("data/cmu-asf-amc/02.asf")});
  out.push_back({"fixture: translation replaces OFFSET on every joint",
                 data("tests/data/bvh/good/replace_translation_every_joint.bvh"), {}});
  return out;
}

std::vector<Source> bandai_sources() {
  std::vector<Source> out;
  const fs::path dir = test::shared_data() / "bandai-namco";
  std::error_code ec;
  if (test::shared_data().empty() || !fs::is_directory(dir, ec)) return out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".bvh") out.push_back({"Bandai Namco", entry.path(), {}});
  }
  std::sort(out.begin(), out.end(), [](const Source& a, const Source& b) { return a.motion < b.motion; });
  return out;
}

#if FOOTFALL_HAVE_ASSIMP

// A source read and built as every command builds it (Auto translation convention), in
// file units, with its legs and its unit.
struct Loaded {
  core::Clip clip;
  core::LegChains legs;
  double unit_m = 1.0;
};

::testing::AssertionResult load(const Source& source, Loaded* out) {
  auto raw = read_clip(source.motion.string(), source.skeleton.string());
  if (!raw.ok()) return ::testing::AssertionFailure() << core::format_error(raw.error());
  auto clip = core::build_clip(*raw);
  if (!clip.ok()) return ::testing::AssertionFailure() << core::format_error(clip.error());
  auto legs = core::find_leg_chains(clip->skeleton);
  if (!legs.ok()) return ::testing::AssertionFailure() << core::format_error(legs.error());
  auto unit = core::resolve_unit(clip->skeleton, *legs, {}, raw->stated_unit_m);
  if (!unit.ok()) return ::testing::AssertionFailure() << core::format_error(unit.error());
  out->clip = std::move(*clip);
  out->legs = *legs;
  out->unit_m = unit->unit_m;
  return ::testing::AssertionSuccess();
}

// The clip normalised (metres, Y up) and retargeted onto uniform-60 with the default method
// (limb-vector, robust ground match), as `footfall retarget --target uniform-60` does.
::testing::AssertionResult retarget_uniform_60(const Loaded& source, core::RetargetResult* out) {
  core::Clip clip = source.clip;
  auto report = core::normalise(clip, source.legs, {});
  if (!report.ok()) return ::testing::AssertionFailure() << core::format_error(report.error());
  auto preset = core::proportion_preset("uniform-60");
  if (!preset.ok()) return ::testing::AssertionFailure() << core::format_error(preset.error());
  auto target = core::apply_proportions(clip.skeleton, source.legs, *preset);
  if (!target.ok()) return ::testing::AssertionFailure() << core::format_error(target.error());
  auto result = core::retarget(clip, source.legs, *target, {});
  if (!result.ok()) return ::testing::AssertionFailure() << core::format_error(result.error());
  *out = std::move(*result);
  return ::testing::AssertionSuccess();
}

double max_distance(const core::GlobalPoses& a, const core::GlobalPoses& b) {
  double worst = 0.0;
  for (size_t k = 0; k < a.positions.size(); ++k) worst = std::max(worst, (a.positions[k] - b.positions[k]).norm());
  return worst;
}

// Footfall reads text back (Auto convention, as every command reads) to the positions of
// want: the largest distance in skeleton units, or an error.
::testing::AssertionResult footfall_reads_back(const std::string& text, const core::GlobalPoses& want,
                                               double* worst) {
  auto raw = parse_bvh(text, "written.bvh");
  if (!raw.ok()) return ::testing::AssertionFailure() << core::format_error(raw.error());
  auto clip = core::build_clip(*raw);
  if (!clip.ok()) return ::testing::AssertionFailure() << core::format_error(clip.error());
  const core::GlobalPoses got = core::forward_kinematics(clip->skeleton, clip->motion);
  if (got.num_frames != want.num_frames || got.num_joints != want.num_joints) {
    return ::testing::AssertionFailure() << "read back " << got.num_frames << " frames x " << got.num_joints
                                         << " joints, wrote " << want.num_frames << " x " << want.num_joints;
  }
  *worst = max_distance(got, want);
  return ::testing::AssertionSuccess();
}

// Joint indices depth-first, children in index order: the order the writer puts joints in
// the file, so the order of assimp's nodes too.
std::vector<int> file_order(const core::Skeleton& skeleton) {
  std::vector<int> order;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    const std::vector<int> c = skeleton.children(j);
    for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
  }
  return order;
}

// Global positions of a BVH text as assimp reads it, in the order of a Footfall skeleton.
// A fresh importer per file: assimp 5.2's BVH loader keeps the previous file's joints
// when an importer is reused, and then fails ("Unexpected end of file"). Per file, not
// per frame: the frame loop below only reads keys.
class AssimpPoses {
 public:
  // Fills *out (frames x skeleton joints, file units). assimp names end sites itself
  // ("EndSite_<parent>"), so end sites are matched by place in the hierarchy, joints by
  // place and name.
  ::testing::AssertionResult read(const std::string& text, const core::Skeleton& skeleton, int frames,
                                  core::GlobalPoses* out) {
    importer_ = std::make_unique<Assimp::Importer>();
    const aiScene* scene = importer_->ReadFileFromMemory(text.data(), text.size(), 0, "bvh");
    if (scene == nullptr || scene->mRootNode == nullptr) {
      return ::testing::AssertionFailure() << "assimp: " << importer_->GetErrorString();
    }
    if (scene->mNumAnimations != 1) return ::testing::AssertionFailure() << scene->mNumAnimations << " animations";
    std::map<std::string, const aiNodeAnim*> anim_of;
    const aiAnimation* animation = scene->mAnimations[0];
    for (unsigned i = 0; i < animation->mNumChannels; ++i) {
      anim_of[animation->mChannels[i]->mNodeName.C_Str()] = animation->mChannels[i];
    }
    // assimp's nodes depth-first, with each one's parent place.
    std::vector<const aiNode*> nodes;
    std::vector<int> parent_place;
    std::vector<std::pair<const aiNode*, int>> stack = {{scene->mRootNode, -1}};
    while (!stack.empty()) {
      const auto [node, parent] = stack.back();
      stack.pop_back();
      const int place = static_cast<int>(nodes.size());
      nodes.push_back(node);
      parent_place.push_back(parent);
      for (unsigned c = node->mNumChildren; c-- > 0;) stack.push_back({node->mChildren[c], place});
    }
    const std::vector<int> order = file_order(skeleton);
    if (nodes.size() != order.size()) {
      return ::testing::AssertionFailure() << "assimp has " << nodes.size() << " nodes, the skeleton "
                                           << order.size() << " joints";
    }
    std::vector<const aiNodeAnim*> anims(nodes.size(), nullptr);
    for (size_t k = 0; k < nodes.size(); ++k) {
      const core::Joint& joint = skeleton.joints[static_cast<size_t>(order[k])];
      if (joint.end_site != (nodes[k]->mNumChildren == 0 && !anim_of.count(nodes[k]->mName.C_Str()))) {
        return ::testing::AssertionFailure() << "node " << nodes[k]->mName.C_Str() << " is not joint " << joint.name;
      }
      if (joint.end_site) continue;
      if (joint.name != nodes[k]->mName.C_Str()) {
        return ::testing::AssertionFailure() << "node " << nodes[k]->mName.C_Str() << " is not joint " << joint.name;
      }
      anims[k] = anim_of[joint.name];
      const aiNodeAnim* a = anims[k];
      if (a->mNumRotationKeys != static_cast<unsigned>(frames) ||
          (a->mNumPositionKeys != static_cast<unsigned>(frames) && a->mNumPositionKeys != 1)) {
        return ::testing::AssertionFailure() << joint.name << ": " << a->mNumPositionKeys << " position and "
                                             << a->mNumRotationKeys << " rotation keys for " << frames << " frames";
      }
      for (unsigned s = 0; s < a->mNumScalingKeys; ++s) {
        const aiVector3D& v = a->mScalingKeys[s].mValue;
        if (v.x != 1.0f || v.y != 1.0f || v.z != 1.0f) return ::testing::AssertionFailure() << joint.name << " scales";
      }
    }

    out->num_frames = frames;
    out->num_joints = skeleton.num_joints();
    out->positions.assign(static_cast<size_t>(frames) * skeleton.joints.size(), Eigen::Vector3d::Zero());
    out->rotations.assign(out->positions.size(), Eigen::Quaterniond::Identity());
    std::vector<Eigen::Vector3d> position(nodes.size());
    std::vector<Eigen::Quaterniond> rotation(nodes.size());
    for (int f = 0; f < frames; ++f) {
      for (size_t k = 0; k < nodes.size(); ++k) {
        Eigen::Vector3d t;
        Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
        if (const aiNodeAnim* a = anims[k]) {
          const aiVector3D& p = a->mPositionKeys[a->mNumPositionKeys == 1 ? 0 : f].mValue;
          const aiQuaternion& r = a->mRotationKeys[f].mValue;
          t = Eigen::Vector3d(p.x, p.y, p.z);
          q = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized();
        } else {
          const aiMatrix4x4& m = nodes[k]->mTransformation;
          t = Eigen::Vector3d(m.a4, m.b4, m.c4);
        }
        const int p = parent_place[k];
        position[k] = p < 0 ? t : Eigen::Vector3d(position[static_cast<size_t>(p)] + rotation[static_cast<size_t>(p)] * t);
        rotation[k] = p < 0 ? q : rotation[static_cast<size_t>(p)] * q;
        const size_t i = out->index(f, order[k]);
        out->positions[i] = position[k];
        out->rotations[i] = rotation[k];
      }
    }
    return ::testing::AssertionSuccess();
  }

 private:
  std::unique_ptr<Assimp::Importer> importer_;  // owns the scene read last
};

// Worst errors over one group of written files, in metres, for the report.
struct Worst {
  double assimp_m = 0.0;
  double readback_m = 0.0;
};

// Writes skeleton + motion with format_bvh(Motion) and checks both readers against
// Footfall's forward kinematics. unit_m converts skeleton units to metres.
void check_written(AssimpPoses& assimp, const std::string& what, const core::Skeleton& skeleton,
                   const core::Motion& motion, double unit_m, Worst* worst) {
  SCOPED_TRACE(what);
  const std::string text = format_bvh(skeleton, motion);
  const core::GlobalPoses want = core::forward_kinematics(skeleton, motion);
  core::GlobalPoses seen;
  ASSERT_TRUE(assimp.read(text, skeleton, motion.num_frames, &seen));
  const double assimp_m = max_distance(seen, want) * unit_m;
  double readback = 0.0;
  ASSERT_TRUE(footfall_reads_back(text, want, &readback));
  const double readback_m = readback * unit_m;
  EXPECT_LE(assimp_m, kTolerance_m) << "assimp puts joints elsewhere";
  EXPECT_LE(readback_m, kTolerance_m) << "Footfall reads its own output elsewhere";
  worst->assimp_m = std::max(worst->assimp_m, assimp_m);
  worst->readback_m = std::max(worst->readback_m, readback_m);
}

void check_sources(const std::vector<Source>& sources) {
  AssimpPoses assimp;
  std::map<std::string, std::pair<Worst, Worst>> by_label;  // re-export, retarget
  for (const Source& source : sources) {
    SCOPED_TRACE(source.motion.string());
    Loaded loaded;
    ASSERT_TRUE(load(source, &loaded));
    auto& [plain, retargeted] = by_label[source.label];
    check_written(assimp, "re-export", loaded.clip.skeleton, loaded.clip.motion, loaded.unit_m, &plain);
    core::RetargetResult result;
    ASSERT_TRUE(retarget_uniform_60(loaded, &result));
    check_written(assimp, "retarget uniform-60", result.skeleton, result.motion, 1.0, &retargeted);
  }
  for (const auto& [label, worst] : by_label) {
    std::cout << "[ geometry ] " << label << ": max |assimp - FK| re-export " << worst.first.assimp_m
              << " m, retarget " << worst.second.assimp_m << " m; max |read back - FK| re-export "
              << worst.first.readback_m << " m, retarget " << worst.second.readback_m << " m\n";
  }
}

// Runs `footfall retarget SOURCE --target uniform-60 -o OUT` on the fixture and on one
// Bandai clip when present, and compares assimp's reading of OUT with Footfall's.
void check_footfall_retarget_output(const char* exe) {
  std::vector<Source> sources = {bundled_sources().back()};
  const std::vector<Source> bandai = bandai_sources();
  if (!bandai.empty()) sources.push_back(bandai.front());
  const fs::path dir = test::temp_dir("bvh_assimp_cli");
  AssimpPoses assimp;
  for (const Source& source : sources) {
    SCOPED_TRACE(source.motion.string());
    const fs::path out = dir / source.motion.filename();
    int code = -1;
    const std::string log = test::run_command("'" + std::string(exe) + "' retarget '" + source.motion.string() +
                                                  "' --target uniform-60 -o '" + out.string() + "' 2>&1",
                                              &code);
    ASSERT_EQ(code, 0) << log;
    auto text = read_file_bytes(out.string());
    ASSERT_TRUE(text.ok()) << core::format_error(text.error());
    auto raw = parse_bvh(*text, out.string());
    ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
    auto clip = core::build_clip(*raw);
    ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
    const core::GlobalPoses footfall = core::forward_kinematics(clip->skeleton, clip->motion);
    core::GlobalPoses seen;
    ASSERT_TRUE(assimp.read(*text, clip->skeleton, clip->motion.num_frames, &seen));
    EXPECT_LE(max_distance(seen, footfall), kTolerance_m);  // the file is in metres
  }
  fs::remove_all(dir);
}

constexpr bool kHaveAssimp = true;

#else

constexpr bool kHaveAssimp = false;
void check_sources(const std::vector<Source>&) {}
void check_footfall_retarget_output(const char*) {}

#endif  // FOOTFALL_HAVE_ASSIMP

// The fixture is what it claims to be, so the tests below cover the convention even
// without ../shared/data: every joint keys all three translations, the root's OFFSET is not
// zero, and the channels hold full translations (Footfall detects ReplaceOffset).
TEST(BvhAssimpGeometry, FixtureKeysTranslationOnEveryJointReplacingTheOffset) {
  auto raw = read_bvh(data("tests/data/bvh/good/replace_translation_every_joint.bvh").string());
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_NE(raw->joints[0].joint.offset, Eigen::Vector3d::Zero());
  for (const core::RawJoint& rj : raw->joints) {
    if (rj.joint.end_site) continue;
    int positions = 0;
    for (core::ChannelType c : rj.joint.channels) positions += core::is_position(c) ? 1 : 0;
    EXPECT_EQ(positions, 3) << rj.joint.name;
  }
  EXPECT_EQ(core::detect_translation_convention(*raw), core::TranslationConvention::ReplaceOffset);
}

TEST(BvhAssimpGeometry, BundledConventionsReExportedAndRetargetedMatchForwardKinematics) {
  if (!kHaveAssimp) GTEST_SKIP() << "assimp's development files (libassimp-dev) are absent";
  check_sources(bundled_sources());
}

TEST(BvhAssimpGeometry, BandaiNamcoClipsReExportedAndRetargetedMatchForwardKinematics) {
  if (!kHaveAssimp) GTEST_SKIP() << "assimp's development files (libassimp-dev) are absent";
  const std::vector<Source> sources = bandai_sources();
  if (sources.empty()) GTEST_SKIP() << "../shared/data/bandai-namco is absent; set FOOTFALL_SHARED_DATA to run";
  check_sources(sources);
}

// `footfall retarget` end to end (the command of the report): assimp and Footfall read its
// output file to the same positions.
TEST(BvhAssimpGeometry, FootfallRetargetOutputReadsTheSameInAssimpAndFootfall) {
  if (!kHaveAssimp) GTEST_SKIP() << "assimp's development files (libassimp-dev) are absent";
  const char* exe = std::getenv("FOOTFALL_EXE");
  if (exe == nullptr || *exe == '\0') GTEST_SKIP() << "FOOTFALL_EXE is not set (run via ctest)";
  check_footfall_retarget_output(exe);
}

}  // namespace
}  // namespace footfall::io
