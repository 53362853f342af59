#include "io/asf_amc/amc_reader.h"

#include <filesystem>
#include <fstream>
#include <cctype>
#include <string>

#include "core/clip.h"
#include "core/kinematics.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

std::string fixture(const std::string& name) {
  return (test::source_dir() / "tests/data/asf_amc" / name).string();
}

AsfSkeleton tiny_skeleton() {
  auto asf = read_asf(fixture("tiny.asf"));
  EXPECT_TRUE(asf.ok()) << core::format_error(asf.error());
  return asf.ok() ? *asf : AsfSkeleton{};
}

TEST(AmcReader, ReadsFramesInSkeletonOrder) {
  auto raw = read_amc(fixture("tiny.amc"), fixture("tiny.asf"));
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->format, core::SourceFormat::AsfAmc);
  EXPECT_EQ(raw->declared_frames, 2);
  EXPECT_EQ(raw->num_frames(), 2);
  EXPECT_EQ(raw->channels_per_frame, 10);
  EXPECT_EQ(raw->motion_line, 4);
  EXPECT_DOUBLE_EQ(raw->frame_time_s, 1.0 / 120.0);
  EXPECT_EQ(raw->skeleton_path, fixture("tiny.asf"));
  // Frame 2 lists shin first; the values come back in skeleton order root, thigh, shin.
  const std::vector<double> expected = {0, 10, 0, 0, 0, 0, 30, 40, 50, 0,
                                        1, 10, 0, 0, 90, 0, 0, 0, 0, 90};
  EXPECT_EQ(raw->values, expected);
}

TEST(AmcReader, BuildsLocalRotationsAsCTimesMTimesCInverse) {
  auto raw = read_amc(fixture("tiny.amc"), fixture("tiny.asf"));
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  auto clip = core::build_clip(*raw);
  ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const double d = core::kPi / 180.0;
  // Frame 1, thigh: axis 0 0 20, dof rx ry rz = 30 40 50 -> C * Rz(50) Ry(40) Rx(30) * C^-1.
  const Eigen::Quaterniond c(AngleAxisd(20 * d, Vector3d::UnitZ()));
  const Eigen::Quaterniond m = AngleAxisd(50 * d, Vector3d::UnitZ()) * AngleAxisd(40 * d, Vector3d::UnitY()) *
                               AngleAxisd(30 * d, Vector3d::UnitX());
  EXPECT_TRUE(test::rotations_near(clip->motion.rotation(0, 2), c * m * c.conjugate(), 1e-12));
  // Frame 2: root at (1, 10, 0) turned 90 degrees about Y; shin bent 90 degrees about the
  // x axis of its axis frame, which is world x turned 20 degrees about z.
  const core::GlobalPoses g = core::forward_kinematics(clip->skeleton, clip->motion);
  const Eigen::Quaterniond root(AngleAxisd(90 * d, Vector3d::UnitY()));
  const Eigen::Quaterniond knee(AngleAxisd(90 * d, Vector3d(std::cos(20 * d), std::sin(20 * d), 0)));
  const Vector3d shin_end = Vector3d(1, 10, 0) + root * (Vector3d(1, -4, 0) + knee * Vector3d(0, -3, 0));
  EXPECT_TRUE(test::vectors_near(g.position(1, 4), shin_end, 1e-12));
}

TEST(AmcReader, UsesTheRadiansHeader) {
  const AsfSkeleton skel = tiny_skeleton();
  auto raw = parse_amc(":RADIANS\n1\nroot 0 0 0 0 0 0\nthigh 0 0 0\nshin 1.5\n", "mem.amc", skel);
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->angle_unit, core::AngleUnit::Radians);
  EXPECT_DOUBLE_EQ(raw->values[9], 1.5);
}

TEST(AmcReader, AcceptsBonesWithoutDofsListedWithNoValues) {
  const AsfSkeleton skel = tiny_skeleton();
  auto raw = parse_amc("1\nroot 0 0 0 0 0 0\nhip\nthigh 0 0 0\nshin 0\n", "mem.amc", skel);
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  auto bad = parse_amc("1\nroot 0 0 0 0 0 0\nhip 3\nthigh 0 0 0\nshin 0\n", "mem.amc", skel);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, core::ErrorCode::ChannelCount);
  EXPECT_EQ(bad.error().line, 3);
}

TEST(AmcReader, SkipsAUtf8ByteOrderMark) {
  const AsfSkeleton skel = tiny_skeleton();
  auto raw = parse_amc("\xEF\xBB\xBF:DEGREES\n1\nroot 0 0 0 0 0 0\nthigh 0 0 0\nshin 2\n", "bom.amc", skel);
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_DOUBLE_EQ(raw->values[9], 2.0);
}

struct BadAmc {
  const char* file;
  core::ErrorCode code;
  int line;
  int column;  // 0 = not checked
};

// Test names from the fixture file: "asf_syntax.asf" -> "asf_syntax_asf".
template <typename T>
std::string fixture_test_name(const ::testing::TestParamInfo<T>& info) {
  std::string name = info.param.file;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

class AmcMalformed : public ::testing::TestWithParam<BadAmc> {};

TEST_P(AmcMalformed, ReportsTheCodeAndLine) {
  const BadAmc& bad = GetParam();
  const AsfSkeleton skel = tiny_skeleton();
  auto bytes = std::ifstream(fixture(bad.file), std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(bytes)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  auto raw = parse_amc(text, bad.file, skel);
  ASSERT_FALSE(raw.ok()) << bad.file << " parsed";
  EXPECT_EQ(raw.error().code, bad.code) << core::format_error(raw.error());
  EXPECT_EQ(raw.error().line, bad.line) << core::format_error(raw.error());
  if (bad.column > 0) {
    EXPECT_EQ(raw.error().column, bad.column) << core::format_error(raw.error());
  }
  EXPECT_EQ(raw.error().file, bad.file);
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, AmcMalformed,
    ::testing::Values(BadAmc{"amc_missing_bone.amc", core::ErrorCode::AmcBoneCount, 8, 1},
                      BadAmc{"amc_duplicate_bone.amc", core::ErrorCode::AmcBoneCount, 11, 1},
                      BadAmc{"amc_unknown_bone.amc", core::ErrorCode::AmcUnknownBone, 6, 1},
                      BadAmc{"amc_bad_number.amc", core::ErrorCode::BadNumber, 10, 15},
                      BadAmc{"amc_nonfinite.amc", core::ErrorCode::NonFinite, 6, 10},
                      BadAmc{"amc_no_frames.amc", core::ErrorCode::EmptyClip, 3, 1},
                      BadAmc{"amc_value_range.amc", core::ErrorCode::ValueRange, 6, 10},
                      BadAmc{"amc_frame_gap.amc", core::ErrorCode::FrameCount, 8, 1},
                      BadAmc{"amc_too_large.amc", core::ErrorCode::TooLarge, 4, 1},
                      BadAmc{"amc_value_count.amc", core::ErrorCode::ChannelCount, 7, 8},
                      BadAmc{"amc_bone_before_frame.amc", core::ErrorCode::Syntax, 4, 1}),
    fixture_test_name<BadAmc>);

// A ValueRange error at line:column whose message says `says`.
void expect_value_range(const core::Result<core::RawClip>& raw, int line, int column, const std::string& says) {
  ASSERT_FALSE(raw.ok());
  EXPECT_EQ(raw.error().code, core::ErrorCode::ValueRange);
  EXPECT_EQ(raw.error().line, line);
  EXPECT_EQ(raw.error().column, column);
  EXPECT_NE(raw.error().message.find(says), std::string::npos) << core::format_error(raw.error());
}

// Messages number frames from 1 as they appear and name the bone and channel; the file's
// own frame number is added when it differs.
TEST(AmcReader, RefusesAnAbsurdValueAtTheNumber) {
  expect_value_range(read_amc(fixture("amc_value_range.amc"), fixture("tiny.asf")), 6, 10,
                     "frame 1, thigh Yrotation is '1e300'");
  const std::string cmu_asf = (test::source_dir() / "data" / "cmu-asf-amc" / "02.asf").string();
  expect_value_range(read_amc(fixture("02_root_1e300.amc"), cmu_asf), 185, 6, "frame 7, root Xposition is '1e300'");
  const std::string zero_based = "#!OML:ASF tiny.asf\n:DEGREES\n0\nroot 0 10 0 0 0 0\nthigh 1 2 3\nshin 0\n"
                                 "1\nroot 0 10 0 0 0 0\nthigh 1 2 3\nshin 2e6\n";
  expect_value_range(parse_amc(zero_based, "zero_based.amc", tiny_skeleton()), 10, 6,
                     "frame 2 (numbered 1 in the file), shin Xrotation is '2e6'");
}

TEST(AmcReader, ReportsAMissingBoneInTheLastFrame) {
  const AsfSkeleton skel = tiny_skeleton();
  auto raw = parse_amc("1\nroot 0 0 0 0 0 0\nthigh 0 0 0\nshin 0\n2\nroot 0 0 0 0 0 0\n", "cut.amc", skel);
  ASSERT_FALSE(raw.ok());
  EXPECT_EQ(raw.error().code, core::ErrorCode::AmcBoneCount);
  EXPECT_EQ(raw.error().line, 5);
}

TEST(AmcReader, FindsTheSkeletonByTheCmuLayout) {
  const fs::path dir = test::temp_dir("amc-layout");
  fs::copy_file(fixture("tiny.asf"), dir / "02.asf");
  fs::copy_file(fixture("tiny.amc"), dir / "02_01.amc");
  EXPECT_EQ(find_asf_for_amc((dir / "02_01.amc").string()), (dir / "02.asf").string());
  auto raw = read_amc((dir / "02_01.amc").string());
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->skeleton_path, (dir / "02.asf").string());
  EXPECT_EQ(raw->path, (dir / "02_01.amc").string());
  // Without a subject file, an ASF of the same name is used.
  fs::rename(dir / "02.asf", dir / "02_01.asf");
  EXPECT_EQ(find_asf_for_amc((dir / "02_01.amc").string()), (dir / "02_01.asf").string());
  fs::remove_all(dir);
}

TEST(AmcReader, UsesAnExplicitSkeletonPath) {
  const fs::path dir = test::temp_dir("amc-explicit");
  fs::copy_file(fixture("tiny.asf"), dir / "subject.asf");
  fs::copy_file(fixture("tiny.amc"), dir / "07_05.amc");
  EXPECT_EQ(find_asf_for_amc((dir / "07_05.amc").string()), "");
  auto raw = read_amc((dir / "07_05.amc").string(), (dir / "subject.asf").string());
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->skeleton_path, (dir / "subject.asf").string());
  auto missing = read_amc((dir / "07_05.amc").string(), (dir / "other.asf").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, core::ErrorCode::SkeletonNotFound);
  EXPECT_NE(missing.error().message.find("other.asf"), std::string::npos);
  fs::remove_all(dir);
}

TEST(AmcReader, NamesBothPathsTriedWhenNoSkeletonIsFound) {
  const fs::path dir = test::temp_dir("amc-missing");
  fs::copy_file(fixture("tiny.amc"), dir / "09_11.amc");
  auto raw = read_amc((dir / "09_11.amc").string());
  ASSERT_FALSE(raw.ok());
  EXPECT_EQ(raw.error().code, core::ErrorCode::SkeletonNotFound);
  EXPECT_EQ(raw.error().file, (dir / "09_11.amc").string());
  EXPECT_NE(raw.error().message.find((dir / "09.asf").string()), std::string::npos) << raw.error().message;
  EXPECT_NE(raw.error().message.find((dir / "09_11.asf").string()), std::string::npos) << raw.error().message;
  fs::remove_all(dir);
}

TEST(AmcReader, ReportsAMissingMotionFileAsIo) {
  auto raw = read_amc(fixture("does_not_exist.amc"), fixture("tiny.asf"));
  ASSERT_FALSE(raw.ok());
  EXPECT_EQ(raw.error().code, core::ErrorCode::Io);
}

}  // namespace
}  // namespace footfall::io
