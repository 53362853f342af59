#include "core/clip.h"

#include <cmath>
#include <limits>

#include "core/kinematics.h"
#include "tests/test_support.h"

namespace footfall::core {
namespace {

// Root (6 channels) -> child (3 channels, ZXY) -> end site.
RawClip two_frame_clip() {
  RawClip raw;
  raw.path = "mem.bvh";
  RotationOrder zyx, zxy;
  RotationOrder::parse("ZYX", &zyx);
  RotationOrder::parse("ZXY", &zxy);
  RawJoint root;
  root.joint.name = "Hips";
  root.joint.channels = {ChannelType::XPosition, ChannelType::YPosition, ChannelType::ZPosition,
                         ChannelType::ZRotation, ChannelType::YRotation, ChannelType::XRotation};
  root.joint.rotation_order = zyx;
  RawJoint child;
  child.joint.name = "Leg";
  child.joint.parent = 0;
  child.joint.offset = Eigen::Vector3d(0, -2, 0);
  child.joint.channels = {ChannelType::ZRotation, ChannelType::XRotation, ChannelType::YRotation};
  child.joint.rotation_order = zxy;
  RawJoint end;
  end.joint.name = "Leg_end";
  end.joint.parent = 1;
  end.joint.offset = Eigen::Vector3d(0, -3, 0);
  end.joint.end_site = true;
  raw.joints = {root, child, end};
  raw.channels_per_frame = 9;
  raw.declared_frames = 2;
  raw.frame_time_s = 0.01;
  raw.values = {1, 2, 3, 0, 0, 0, 0, 0, 0,
                1, 2, 3, 90, 0, 0, 0, 0, 0};
  return raw;
}

TEST(BuildClip, BuildsRotationsAndTranslations) {
  auto clip = build_clip(two_frame_clip());
  ASSERT_TRUE(clip.ok()) << format_error(clip.error());
  EXPECT_EQ(clip->motion.num_frames, 2);
  const GlobalPoses g = forward_kinematics(clip->skeleton, clip->motion);
  EXPECT_TRUE(test::vectors_near(g.position(0, 2), Eigen::Vector3d(1, -3, 3), 1e-12));
  // Root rotated 90 degrees about Z: -Y maps to +X.
  EXPECT_TRUE(test::vectors_near(g.position(1, 2), Eigen::Vector3d(6, 2, 3), 1e-12));
}

TEST(BuildClip, RejectsFrameCountMismatch) {
  RawClip raw = two_frame_clip();
  raw.declared_frames = 3;
  auto clip = build_clip(raw);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().code, ErrorCode::FrameCount);
}

TEST(BuildClip, RejectsNonFiniteValuesWithTheirLine) {
  RawClip raw = two_frame_clip();
  raw.motion_line = 20;
  raw.values[12] = std::numeric_limits<double>::quiet_NaN();
  auto clip = build_clip(raw);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().code, ErrorCode::NonFinite);
  EXPECT_EQ(clip.error().line, 21);
}

// The gate for RawClips that no reader checked: the same limit and message as the readers.
TEST(BuildClip, RejectsValuesAndOffsetsBeyondTheLimit) {
  RawClip raw = two_frame_clip();
  raw.motion_line = 20;
  raw.values[10] = -2e6;  // frame 2, Hips Yposition
  auto clip = build_clip(raw);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().code, ErrorCode::ValueRange);
  EXPECT_EQ(clip.error().line, 21);
  EXPECT_NE(clip.error().message.find("frame 2, Hips Yposition is '-2e+06'"), std::string::npos)
      << format_error(clip.error());

  raw = two_frame_clip();
  raw.values[10] = kMaxAbsValue;
  EXPECT_TRUE(build_clip(raw).ok());

  raw = two_frame_clip();
  raw.joints[2].line = 9;
  raw.joints[2].joint.offset.z() = 1e300;
  clip = build_clip(raw);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().code, ErrorCode::ValueRange);
  EXPECT_EQ(clip.error().line, 9);
  EXPECT_NE(clip.error().message.find("joint 'Leg_end'"), std::string::npos) << format_error(clip.error());
}

TEST(BuildClip, ImplausibleValueSaysNonFiniteOrValueRange) {
  EXPECT_TRUE(plausible_value(0.0));
  EXPECT_TRUE(plausible_value(-kMaxAbsValue));
  EXPECT_FALSE(plausible_value(std::nextafter(kMaxAbsValue, 2 * kMaxAbsValue)));
  EXPECT_FALSE(plausible_value(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(plausible_value(-std::numeric_limits<double>::infinity()));
  const Error nan = implausible_value(std::numeric_limits<double>::quiet_NaN(), "a.bvh", 3, 4, "frame 1, X", "nan");
  EXPECT_EQ(nan.code, ErrorCode::NonFinite);
  EXPECT_EQ(format_error(nan), "a.bvh:3:4: error: frame 1, X is 'nan', not a finite number [non_finite]");
  const Error big = implausible_value(2e6, "a.bvh", 3, 4, "frame 1, X", "2e6");
  EXPECT_EQ(big.code, ErrorCode::ValueRange);
  EXPECT_EQ(format_error(big),
            "a.bvh:3:4: error: frame 1, X is '2e6', beyond the magnitude 1e6 that any motion file plausibly "
            "holds [value_range]");
}

TEST(BuildClip, RejectsAnAbsurdFrameTimeOverride) {
  RawClip raw = two_frame_clip();
  raw.frame_time_line = 7;
  BuildOptions options;
  options.frame_time_s = 1e-300;  // an fps override of 1e300
  auto clip = build_clip(raw, options);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().code, ErrorCode::FrameTime);
  EXPECT_EQ(clip.error().line, 0);  // not the file's frame time
  options.frame_time_s = 1e-6;
  EXPECT_TRUE(build_clip(raw, options).ok());
}

TEST(BuildClip, AcceptsAClipWithoutFramesAsASkeleton) {
  RawClip raw = two_frame_clip();
  raw.values.clear();
  raw.declared_frames = 0;
  auto clip = build_clip(raw);
  ASSERT_TRUE(clip.ok()) << format_error(clip.error());
  EXPECT_EQ(clip->motion.num_frames, 0);
  EXPECT_EQ(clip->skeleton.num_joints(), 3);
}

TEST(BuildClip, RejectsNonPositiveFrameTime) {
  RawClip raw = two_frame_clip();
  raw.frame_time_s = 0.0;
  auto clip = build_clip(raw);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().code, ErrorCode::FrameTime);
}

TEST(BuildClip, DetectsTranslationsThatReplaceTheOffset) {
  RawClip raw = two_frame_clip();
  raw.joints[0].joint.offset = Eigen::Vector3d(0, 90, -450);
  raw.values[1] = 90.5; raw.values[2] = -451;
  raw.values[10] = 90.2; raw.values[11] = -449;
  EXPECT_EQ(detect_translation_convention(raw), TranslationConvention::ReplaceOffset);
  auto clip = build_clip(raw);
  ASSERT_TRUE(clip.ok());
  EXPECT_TRUE(test::vectors_near(clip->motion.translation(0, 0), Eigen::Vector3d(1, 90.5, -451), 1e-12));
  raw.values[2] = 3; raw.values[11] = 3;  // small channel values: they add to the OFFSET
  raw.values[1] = 2; raw.values[10] = 2;
  EXPECT_EQ(detect_translation_convention(raw), TranslationConvention::AddToOffset);
}

TEST(BuildClip, ChannelsRoundTripThroughMotion) {
  RawClip raw = two_frame_clip();
  raw.values[15] = 30; raw.values[16] = -20; raw.values[17] = 10;
  auto clip = build_clip(raw);
  ASSERT_TRUE(clip.ok());
  const std::vector<double> ch = motion_to_channels(clip->skeleton, clip->motion);
  ASSERT_EQ(ch.size(), raw.values.size());
  for (size_t i = 0; i < ch.size(); ++i) EXPECT_NEAR(ch[i], raw.values[i], 1e-9) << i;
}

TEST(BuildClip, AppliesAsfAxisByConjugation) {
  RawClip raw = two_frame_clip();
  raw.joints[1].joint.axis_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  raw.values[7] = 90;  // the child's channels are Z, X, Y: 90 degrees about the bone's X
  auto clip = build_clip(raw);
  ASSERT_TRUE(clip.ok());
  const Eigen::Quaterniond expected = raw.joints[1].joint.axis_rotation *
                                      Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX())) *
                                      raw.joints[1].joint.axis_rotation.conjugate();
  EXPECT_TRUE(test::rotations_near(clip->motion.rotation(0, 1), expected, 1e-12));
}

}  // namespace
}  // namespace footfall::core
