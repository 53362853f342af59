#include "core/floor.h"

#include <cstdio>

#include "core/converter_frames.h"
#include "core/normalise.h"
#include "tests/core/analysis_fixtures.h"
#include "tests/core/real_bvh.h"
#include "tests/test_support.h"

namespace footfall::core {
namespace {

// A metre-scale humanoid whose lowest foot point (the toe) touches floor_m in some frames,
// with the root bobbing so the per-frame minimum varies.
Clip standing_clip(double floor_m, int frames) {
  const Skeleton s = test::make_cmu_bvh_humanoid(0.06);  // ~0.9 m legs
  Clip clip = test::make_clip(s, frames, Eigen::Vector3d::Zero(), 0.0);
  // With no rotations the toe is the lowest point, at
  // root_y - (0.3 + 0.5 + 7.5 + 7.4 + 1.0) * 0.06 = root_y - 1.002.
  for (int f = 0; f < frames; ++f) {
    clip.motion.translation(f, 0) = Eigen::Vector3d(0, floor_m + 1.002 + 0.02 * std::abs(std::sin(0.2 * f)), 0.01 * f);
  }
  return clip;
}

TEST(EstimateFloor, FindsTheContactHeightOfAStandingClip) {
  const Clip clip = standing_clip(0.25, 200);
  auto legs = find_leg_chains(clip.skeleton);
  ASSERT_TRUE(legs.ok());
  const GlobalPoses g = forward_kinematics(clip.skeleton, clip.motion);
  const FloorEstimate e = estimate_floor(clip.skeleton, g, *legs);
  EXPECT_NEAR(e.height_m, 0.25, 1e-3);
  EXPECT_NEAR(e.minimum_m, 0.25, 1e-9);
  EXPECT_EQ(e.frames, 200);
  EXPECT_NEAR(estimate_floor_height_m(clip.skeleton, g, *legs), e.height_m, 0.0);
}

TEST(EstimateFloor, IgnoresAGlitchFrameThatTheMinimumWouldFollow) {
  Clip clip = standing_clip(0.0, 200);
  clip.motion.translation(57, 0).y() = 1.002 - 0.4;  // one frame's toes 40 cm below the floor
  clip.motion.translation(58, 0).y() = 1.002 - 0.3;
  auto legs = find_leg_chains(clip.skeleton);
  ASSERT_TRUE(legs.ok());
  const GlobalPoses g = forward_kinematics(clip.skeleton, clip.motion);
  const FloorEstimate e = estimate_floor(clip.skeleton, g, *legs);
  EXPECT_NEAR(e.minimum_m, -0.4, 1e-9);
  EXPECT_NEAR(e.height_m, 0.0, 1e-3);
  // The minimum, asked for explicitly, follows the glitch.
  EXPECT_NEAR(estimate_floor(clip.skeleton, g, *legs, {.percentile = 0.0}).height_m, -0.4, 1e-9);
}

TEST(EstimateFloor, ReportsEachSidesLowestToeTip) {
  Clip clip = standing_clip(0.0, 100);
  auto legs = find_leg_chains(clip.skeleton);
  ASSERT_TRUE(legs.ok());
  // Lower the left toe tip by 5 cm (a marker placed lower on one foot).
  const int tip = legs->left().toe_tip;
  for (int f = 0; f < clip.motion.num_frames; ++f) clip.motion.translation(f, tip).y() -= 0.05;
  const GlobalPoses g = forward_kinematics(clip.skeleton, clip.motion);
  const FloorEstimate e = estimate_floor(clip.skeleton, g, *legs);
  EXPECT_NEAR(e.toe_tip_low_m[0] - e.toe_tip_low_m[1], -0.05, 1e-3);
  EXPECT_NEAR(e.height_m, e.toe_tip_low_m[0], 1e-3);  // the estimate follows the lower foot point
}

TEST(EstimateFloor, FromFootTracksIsTheEstimateFromThePoses) {
  Clip clip = standing_clip(0.1, 150);
  auto legs = find_leg_chains(clip.skeleton);
  ASSERT_TRUE(legs.ok());
  const int tip = legs->left().toe_tip;
  for (int f = 0; f < clip.motion.num_frames; ++f) clip.motion.translation(f, tip).y() -= 0.001 * (f % 7);
  const GlobalPoses g = forward_kinematics(clip.skeleton, clip.motion);
  JointTracks tracks;
  forward_kinematics_tracks(clip.skeleton, clip.motion, floor_points(*legs), &tracks);
  for (double p : {0.0, 0.02, 0.5}) {
    const FloorEstimate a = estimate_floor(clip.skeleton, g, *legs, {.percentile = p});
    const FloorEstimate b = estimate_floor(tracks, *legs, {.percentile = p});
    EXPECT_EQ(b.frames, a.frames);
    EXPECT_EQ(b.height_m, a.height_m);
    EXPECT_EQ(b.minimum_m, a.minimum_m);
    EXPECT_EQ(b.ankle_low_m, a.ankle_low_m);
    EXPECT_EQ(b.toe_tip_low_m, a.toe_tip_low_m);
  }
  // Each leg's ankle, toe and toe tip, once each.
  EXPECT_EQ(floor_points(*legs).size(), 6u);
}

TEST(EstimateFloor, GivesZerosForAClipWithoutFrames) {
  const Clip clip = standing_clip(0.3, 0);
  auto legs = find_leg_chains(clip.skeleton);
  ASSERT_TRUE(legs.ok());
  const GlobalPoses g = forward_kinematics(clip.skeleton, clip.motion);
  EXPECT_EQ(estimate_floor(clip.skeleton, g, *legs).height_m, 0.0);
}

TEST(EstimateFloor, PrintsTheFloorOfRealClips) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  const char* files[] = {"cmu-bvh/05_20.bvh", "cmu-bvh/07_12.bvh", "cmu-bvh/12_01.bvh", "cmu-bvh/16_05.bvh",
                         "cmu-bvh/87_04.bvh", "cmu-bvh-alt/131_01_max.bvh", "cmu-bvh-alt/05_20_daz.bvh",
                         "bandai-namco/dataset-1_walk_normal_001.bvh", "bandai-namco/dataset-2_run_normal_001.bvh"};
  for (const char* file : files) {
    SCOPED_TRACE(file);
    auto raw = test::load_real_bvh((test::shared_data() / file).string());
    ASSERT_TRUE(raw.has_value());
    auto clip = build_clip(*raw);
    ASSERT_TRUE(clip.ok());
    trim_leading_frames(*clip, detect_converter_frames(*clip).count);
    auto legs = find_leg_chains(clip->skeleton);
    ASSERT_TRUE(legs.ok());
    ASSERT_TRUE(normalise(*clip, *legs, {}).ok());
    const GlobalPoses g = forward_kinematics(clip->skeleton, clip->motion);
    const FloorEstimate e = estimate_floor(clip->skeleton, g, *legs);
    std::printf("  %-45s floor %+.4f m (min %+.4f), toe tips L %+.4f R %+.4f, ankles L %+.4f R %+.4f\n", file,
                e.height_m, e.minimum_m, e.toe_tip_low_m[0], e.toe_tip_low_m[1], e.ankle_low_m[0], e.ankle_low_m[1]);
    // All of these stand on a floor near y = 0 (within 10 cm) and the estimate never goes
    // below the minimum or above the lowest ankle.
    EXPECT_LT(std::abs(e.height_m), 0.10);
    EXPECT_GE(e.height_m, e.minimum_m);
    EXPECT_LE(e.height_m, std::min(e.ankle_low_m[0], e.ankle_low_m[1]));
  }
}

}  // namespace
}  // namespace footfall::core
