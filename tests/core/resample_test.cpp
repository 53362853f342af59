#include "core/resample.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/clip.h"
#include "tests/core/real_bvh.h"
#include "tests/test_support.h"

namespace footfall::core {
namespace {

// Two joints; joint 0 turns about Y at 90 deg/s and moves along x at 1 m/s.
Motion turning_motion(int frames, double fps) {
  Motion m;
  m.frame_time_s = 1.0 / fps;
  m.resize(frames, 2);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    m.rotation(f, 0) = Eigen::Quaterniond(Eigen::AngleAxisd(t * M_PI / 2.0, Eigen::Vector3d::UnitY()));
    m.translation(f, 0) = Eigen::Vector3d(t, 1.0, 0.0);
    m.translation(f, 1) = Eigen::Vector3d(0.0, 0.5, 0.0);
  }
  return m;
}

TEST(ResampleMotion, HalvingTheRateKeepsEveryOtherFrame) {
  const Motion src = turning_motion(121, 120.0);
  auto out = resample_motion(src, 60.0);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->num_frames, 61);
  EXPECT_DOUBLE_EQ(out->frame_time_s, 1.0 / 60.0);
  for (int k = 0; k < out->num_frames; ++k) {
    EXPECT_TRUE(test::rotations_near(out->rotation(k, 0), src.rotation(2 * k, 0), 1e-9)) << k;
    EXPECT_TRUE(test::vectors_near(out->translation(k, 0), src.translation(2 * k, 0), 1e-9)) << k;
  }
}

TEST(ResampleMotion, SlerpsRotationsAndLerpsTranslationsBetweenFrames) {
  // 30 -> 120 fps over one second: output frame k sits at t = k / 120.
  const Motion src = turning_motion(31, 30.0);
  auto out = resample_motion(src, 120.0);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->num_frames, 121);
  for (int k : {1, 2, 3, 57, 119}) {
    const double t = k / 120.0;
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(t * M_PI / 2.0, Eigen::Vector3d::UnitY()));
    EXPECT_TRUE(test::rotations_near(out->rotation(k, 0), expected, 1e-9)) << k;  // constant rate: slerp is exact
    EXPECT_TRUE(test::vectors_near(out->translation(k, 0), Eigen::Vector3d(t, 1.0, 0.0), 1e-9)) << k;
  }
}

TEST(ResampleMotion, StopsAtTheLastSourceFrameTime) {
  const Motion src = turning_motion(100, 120.0);  // last frame at 0.825 s
  auto out = resample_motion(src, 30.0);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->num_frames, 25);  // 0 .. 0.8 s
}

// Bit for bit: the same frames, frame time and storage values.
void expect_identical(const Motion& a, const Motion& b) {
  EXPECT_EQ(a.num_frames, b.num_frames);
  EXPECT_EQ(a.num_joints, b.num_joints);
  EXPECT_EQ(a.frame_time_s, b.frame_time_s);
  ASSERT_EQ(a.rotations.size(), b.rotations.size());
  for (size_t k = 0; k < a.rotations.size(); ++k) {
    ASSERT_EQ(a.rotations[k].coeffs(), b.rotations[k].coeffs()) << k;
    ASSERT_EQ(a.translations[k], b.translations[k]) << k;
  }
}

// "Frame Time: 0.0333333" is 30 fps as headers write it (Bandai, cgspeed): resampling to
// 30 is the identity, where it used to re-interpolate and drop the last frame (358 -> 357).
TEST(ResampleMotion, ARateWithinTheToleranceOfTheClipsOwnIsTheIdentity) {
  Motion src = turning_motion(358, 30.0);
  src.frame_time_s = 0.0333333;
  for (double fps : {30.0, 1.0 / 0.0333333, 30.0 * (1.0 + 0.9e-4), 30.0 * (1.0 - 0.9e-4)}) {
    SCOPED_TRACE(fps);
    auto out = resample_motion(src, fps);
    ASSERT_TRUE(out.ok());
    expect_identical(*out, src);
  }
  // Beyond the tolerance the clip is resampled: 30.01 fps over 11.9 s gives 358 frames too,
  // now on the new grid.
  auto other = resample_motion(src, 30.0 * (1.0 + 3e-4));
  ASSERT_TRUE(other.ok());
  EXPECT_EQ(other->num_frames, 358);
  EXPECT_EQ(other->frame_time_s, 1.0 / (30.0 * (1.0 + 3e-4)));
}

// A header rounded to 1e-4 does not cost the last frame at other rates either: 4511
// frames at ".0083333" (120 fps) halve to 2256 and double to 9021, as exact ones do.
TEST(ResampleMotion, ARoundedHeaderKeepsTheLastFrameAtOtherRates) {
  Motion src = turning_motion(4511, 120.0);
  src.frame_time_s = 0.0083333;
  auto half = resample_motion(src, 60.0);
  ASSERT_TRUE(half.ok());
  EXPECT_EQ(half->num_frames, 2256);
  EXPECT_EQ(half->rotation(2255, 0).coeffs(), src.rotation(4510, 0).coeffs());  // the last frame itself
  EXPECT_EQ(half->translation(2255, 0), src.translation(4510, 0));
  auto twice = resample_motion(src, 240.0);
  ASSERT_TRUE(twice.ok());
  EXPECT_EQ(twice->num_frames, 9021);
  // The tolerance is at most half an output frame: two frames 100 s apart at 100.003 fps
  // put grid time 10001 0.7 frames past the end (1e-4 * 100 s would be a whole frame).
  auto capped = resample_motion(turning_motion(2, 0.01), 100.003);
  ASSERT_TRUE(capped.ok());
  EXPECT_EQ(capped->num_frames, 10001);
}

// Every Bandai Namco clip (30 fps written as 0.0333333) resampled to 30 fps is itself.
TEST(ResampleMotion, BandaiClipsResampledToTheirOwnRateAreUnchanged) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  const std::filesystem::path dir = test::shared_data() / "bandai-namco";
  int clips = 0;
  for (const char* name : {"dataset-1_walk_normal_001.bvh", "dataset-1_slash_normal_001.bvh"}) {
    SCOPED_TRACE(name);
    auto raw = test::load_real_bvh((dir / name).string());
    ASSERT_TRUE(raw.has_value());
    ASSERT_EQ(raw->frame_time_s, 0.0333333);
    auto clip = build_clip(*raw);
    ASSERT_TRUE(clip.ok()) << format_error(clip.error());
    auto out = resample_motion(clip->motion, 30.0);
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(out->num_frames, raw->declared_frames);
    expect_identical(*out, clip->motion);
    ++clips;
  }
  EXPECT_EQ(clips, 2);
}

TEST(ResampleMotion, RejectsABadRateAndAnEmptyMotion) {
  const Motion src = turning_motion(10, 120.0);
  EXPECT_EQ(resample_motion(src, 0.0).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(resample_motion(src, std::nan("")).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(resample_motion(Motion{}, 30.0).error().code, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace footfall::core
