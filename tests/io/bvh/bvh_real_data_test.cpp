// Real mocap clips from ../shared/data: every BVH parses, round-trips through the writer,
// and loads in assimp. Skipped when the data folder is absent.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "core/clip.h"
#include "core/kinematics.h"
#include "io/bvh/bvh_reader.h"
#include "io/bvh/bvh_writer.h"
#include "io/file_bytes.h"
#include "tests/assimp_check.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

struct Expected {
  int joints;     // animated joints, as SOURCE.md counts them
  int end_sites;
  int channels;
};

// From the SOURCE.md of each folder.
Expected expected_for(const fs::path& file) {
  const std::string folder = file.parent_path().filename().string();
  const std::string name = file.filename().string();
  if (folder == "bandai-namco") return {22, 5, 132};
  if (folder == "cmu-bvh-alt" && name.find("_daz") != std::string::npos) return {43, 14, 132};
  return {31, 7, 96};
}

// Frame counts from the SOURCE.md tables.
const std::map<std::string, int> kFrames = {
    {"01_03.bvh", 4511}, {"05_20.bvh", 1096}, {"07_12.bvh", 264}, {"12_01.bvh", 524},
    {"16_05.bvh", 296}, {"16_36.bvh", 190}, {"75_16.bvh", 344}, {"87_04.bvh", 217},
    {"05_20_daz.bvh", 1096}, {"60_10_daz_scaled.bvh", 1197}, {"131_01_max.bvh", 994},
    {"131_02_max.bvh", 1247}, {"dataset-1_walk_normal_001.bvh", 195},
    {"dataset-1_walk_giant_001.bvh", 194}, {"dataset-1_walk-back_normal_001.bvh", 31},
    {"dataset-1_walk-left_normal_001.bvh", 135}, {"dataset-1_run_active_001.bvh", 72},
    {"dataset-1_dash_active_001.bvh", 85}, {"dataset-1_punch_normal_001.bvh", 224},
    {"dataset-1_slash_normal_001.bvh", 402}, {"dataset-1_bow_normal_001.bvh", 138},
    {"dataset-2_walk_normal_001.bvh", 273}, {"dataset-2_run_normal_001.bvh", 68},
    {"dataset-2_walk-turn-left_normal_001.bvh", 102}};

std::vector<fs::path> real_bvh_files() {
  std::vector<fs::path> files;
  for (const char* folder : {"cmu-bvh", "cmu-bvh-alt", "bandai-namco"}) {
    const fs::path dir = test::shared_data() / folder;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".bvh") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

core::Skeleton skeleton_of(const core::RawClip& raw) {
  core::Skeleton s;
  for (const core::RawJoint& rj : raw.joints) s.joints.push_back(rj.joint);
  return s;
}

// Largest distance between corresponding joint positions over all frames.
double max_position_difference(const core::Clip& a, const core::Clip& b) {
  const core::GlobalPoses pa = core::forward_kinematics(a.skeleton, a.motion);
  const core::GlobalPoses pb = core::forward_kinematics(b.skeleton, b.motion);
  EXPECT_EQ(pa.positions.size(), pb.positions.size());
  double worst = 0.0;
  for (size_t i = 0; i < std::min(pa.positions.size(), pb.positions.size()); ++i) {
    worst = std::max(worst, (pa.positions[i] - pb.positions[i]).norm());
  }
  return worst;
}

TEST(BvhRealData, EveryClipParsesWithTheDocumentedShape) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  const auto files = real_bvh_files();
  EXPECT_EQ(files.size(), 24u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    auto raw = read_bvh(file.string());
    ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
    const Expected want = expected_for(file);
    const core::Skeleton s = skeleton_of(*raw);
    EXPECT_EQ(s.num_animated_joints(), want.joints);
    EXPECT_EQ(s.num_joints() - s.num_animated_joints(), want.end_sites);
    EXPECT_EQ(raw->channels_per_frame, want.channels);
    EXPECT_EQ(raw->num_frames(), raw->declared_frames);
    ASSERT_TRUE(kFrames.count(file.filename().string()));
    EXPECT_EQ(raw->declared_frames, kFrames.at(file.filename().string()));
    EXPECT_TRUE(std::all_of(raw->values.begin(), raw->values.end(), [](double v) { return std::isfinite(v); }));
    EXPECT_GT(raw->frame_time_s, 0.008);
    EXPECT_LT(raw->frame_time_s, 0.034);
  }
}

TEST(BvhRealData, MixedRotationOrdersOfThe3dsMaxConversionAreKept) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  auto raw = read_bvh((test::shared_data() / "cmu-bvh-alt" / "131_01_max.bvh").string());
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  int zyx = 0, zxy = 0;
  for (const core::RawJoint& rj : raw->joints) {
    if (rj.joint.end_site || rj.joint.parent < 0) continue;
    const std::string_view order = rj.joint.rotation_order.name();
    zyx += order == "ZYX";
    zxy += order == "ZXY";
  }
  // SOURCE.md: 18 joints Z-Y-X and 12 joints Z-X-Y besides the root.
  EXPECT_EQ(zyx, 18);
  EXPECT_EQ(zxy, 12);
}

TEST(BvhRealData, ChannelRoundTripIsExactAndKeepsJointPositions) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  for (const fs::path& file : real_bvh_files()) {
    SCOPED_TRACE(file.string());
    auto raw = read_bvh(file.string());
    ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
    const core::Skeleton s = skeleton_of(*raw);
    const std::string text =
        format_bvh(s, raw->values, static_cast<int>(raw->declared_frames), raw->frame_time_s);
    auto again = parse_bvh(text, "roundtrip.bvh");
    ASSERT_TRUE(again.ok()) << core::format_error(again.error());
    ASSERT_EQ(again->joints.size(), raw->joints.size());
    for (size_t j = 0; j < raw->joints.size(); ++j) {
      const core::Joint& a = raw->joints[j].joint;
      const core::Joint& b = again->joints[j].joint;
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.parent, b.parent);
      EXPECT_EQ(a.offset, b.offset);  // bit-identical
      EXPECT_EQ(a.channels, b.channels);
      EXPECT_EQ(a.rotation_order, b.rotation_order);
      EXPECT_EQ(a.end_site, b.end_site);
    }
    EXPECT_EQ(again->frame_time_s, raw->frame_time_s);
    EXPECT_EQ(again->declared_frames, raw->declared_frames);
    EXPECT_EQ(again->values, raw->values);  // bit-identical, stronger than 1e-6

    auto clip_a = core::build_clip(*raw);
    auto clip_b = core::build_clip(*again);
    ASSERT_TRUE(clip_a.ok() && clip_b.ok());
    // File units (CMU ASF units, Daz units, centimetres).
    EXPECT_LE(max_position_difference(*clip_a, *clip_b), 1e-6);
  }
}

TEST(BvhRealData, MotionRoundTripKeepsJointPositions) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  for (const fs::path& file : real_bvh_files()) {
    SCOPED_TRACE(file.string());
    auto raw = read_bvh(file.string());
    ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
    auto clip = core::build_clip(*raw);
    ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
    auto again = parse_bvh(format_bvh(clip->skeleton, clip->motion), "motion.bvh");
    ASSERT_TRUE(again.ok()) << core::format_error(again.error());
    // format_bvh(Motion) writes full translations; Footfall reads them back as every
    // command does, detecting the convention.
    auto rebuilt = core::build_clip(*again);
    ASSERT_TRUE(rebuilt.ok()) << core::format_error(rebuilt.error());
    EXPECT_EQ(rebuilt->motion.num_frames, clip->motion.num_frames);
    EXPECT_EQ(rebuilt->motion.frame_time_s, clip->motion.frame_time_s);
    // Positions in file units; Euler angles may differ by equivalent representations.
    EXPECT_LE(max_position_difference(*clip, *rebuilt), 1e-6);
  }
}

// --- assimp as a third-party reader ---------------------------------------------------

// assimp (tests/assimp_check.h) sees the same joints, animated joints and frames.
TEST(BvhRealData, AssimpReadsOurOutputWithTheSameJointsAndFrames) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  if (!test::have_assimp()) GTEST_SKIP() << "assimp is not on PATH";
  const auto dir = test::temp_dir("bvh_assimp");
  for (const char* rel : {"cmu-bvh/16_36.bvh", "cmu-bvh-alt/131_01_max.bvh", "cmu-bvh-alt/60_10_daz_scaled.bvh",
                          "bandai-namco/dataset-1_walk-back_normal_001.bvh"}) {
    SCOPED_TRACE(rel);
    auto raw = read_bvh((test::shared_data() / rel).string());
    ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
    const core::Skeleton s = skeleton_of(*raw);
    const fs::path out = dir / fs::path(rel).filename();
    ASSERT_TRUE(write_bvh_file(out.string(), format_bvh(s, raw->values, static_cast<int>(raw->declared_frames),
                                                         raw->frame_time_s))
                    .ok());
    const test::AssimpCounts a = test::assimp_counts(out, dir / fs::path(rel).stem());
    EXPECT_EQ(a.nodes, s.num_joints()) << a.info;
    EXPECT_EQ(a.animation_channels, s.num_animated_joints()) << a.info;
    EXPECT_EQ(a.position_keys, raw->declared_frames);
    EXPECT_EQ(a.rotation_keys, raw->declared_frames);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace footfall::io
