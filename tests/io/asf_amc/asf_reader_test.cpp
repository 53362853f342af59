#include "io/asf_amc/asf_reader.h"

#include <cctype>
#include <string>

#include "core/clip.h"
#include "core/kinematics.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

std::string fixture(const std::string& name) {
  return (test::source_dir() / "tests/data/asf_amc" / name).string();
}

TEST(AsfReader, ConvertsBonesToJointsAtBoneStarts) {
  auto asf = read_asf(fixture("tiny.asf"));
  ASSERT_TRUE(asf.ok()) << core::format_error(asf.error());
  const core::RawClip& raw = asf->skeleton_only;
  ASSERT_EQ(raw.joints.size(), 5u);
  const char* names[] = {"root", "hip", "thigh", "shin", "shin_end"};
  const int parents[] = {-1, 0, 1, 2, 3};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(raw.joints[static_cast<size_t>(i)].joint.name, names[i]);
    EXPECT_EQ(raw.joints[static_cast<size_t>(i)].joint.parent, parents[i]);
  }
  // A joint sits at the end of its parent bone: thigh starts where hip (1, 0, 0) ends.
  EXPECT_TRUE(test::vectors_near(raw.joints[1].joint.offset, Eigen::Vector3d(0, 0, 0), 0));
  EXPECT_TRUE(test::vectors_near(raw.joints[2].joint.offset, Eigen::Vector3d(1, 0, 0), 0));
  EXPECT_TRUE(test::vectors_near(raw.joints[3].joint.offset, Eigen::Vector3d(0, -4, 0), 0));
  EXPECT_TRUE(test::vectors_near(raw.joints[4].joint.offset, Eigen::Vector3d(0, -3, 0), 0));
  EXPECT_TRUE(raw.joints[4].joint.end_site);
  EXPECT_FALSE(raw.joints[3].joint.end_site);
  EXPECT_EQ(raw.joints[0].line, 10);  // :root
  EXPECT_EQ(raw.joints[2].line, 23);  // thigh's begin
}

TEST(AsfReader, TakesChannelsFromOrderAndDofLines) {
  auto asf = read_asf(fixture("tiny.asf"));
  ASSERT_TRUE(asf.ok()) << core::format_error(asf.error());
  using C = core::ChannelType;
  const auto& j = asf->skeleton_only.joints;
  EXPECT_EQ(j[0].joint.channels, (std::vector<C>{C::XPosition, C::YPosition, C::ZPosition, C::XRotation,
                                                 C::YRotation, C::ZRotation}));
  EXPECT_TRUE(j[1].joint.channels.empty());
  EXPECT_EQ(j[2].joint.channels, (std::vector<C>{C::XRotation, C::YRotation, C::ZRotation}));
  EXPECT_EQ(j[3].joint.channels, (std::vector<C>{C::XRotation}));
  EXPECT_EQ(asf->skeleton_only.channels_per_frame, 10);
  // `dof rx ry rz` applies rx first: M = Rz * Ry * Rx, order ZYX outermost first.
  EXPECT_EQ(j[0].joint.rotation_order.name(), "ZYX");
  EXPECT_EQ(j[2].joint.rotation_order.name(), "ZYX");
}

TEST(AsfReader, StoresTheAxisFrameAsAQuaternion) {
  auto asf = read_asf(fixture("tiny.asf"));
  ASSERT_TRUE(asf.ok()) << core::format_error(asf.error());
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(core::deg_to_rad(20.0), Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(test::rotations_near(asf->skeleton_only.joints[2].joint.axis_rotation, expected, 1e-12));
  EXPECT_TRUE(test::rotations_near(asf->skeleton_only.joints[1].joint.axis_rotation,
                                   Eigen::Quaterniond::Identity(), 1e-12));
}

TEST(AsfReader, AxisAnglesComposeInReverseOfTheWrittenOrder) {
  // axis ax ay az XYZ: C = Rz(az) * Ry(ay) * Rx(ax) (x applied first), as CMU's viewer does.
  const std::string text =
      ":units\n angle deg\n:root\n order TX TY TZ RX RY RZ\n:bonedata\n begin\n name b\n"
      " direction 0 1 0\n length 1\n axis 10 20 30 XYZ\n dof rx\n end\n"
      ":hierarchy\n begin\n root b\n end\n";
  auto asf = parse_asf(text, "mem.asf");
  ASSERT_TRUE(asf.ok()) << core::format_error(asf.error());
  const Eigen::Quaterniond expected =
      Eigen::AngleAxisd(core::deg_to_rad(30.0), Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(core::deg_to_rad(20.0), Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(core::deg_to_rad(10.0), Eigen::Vector3d::UnitX());
  EXPECT_TRUE(test::rotations_near(asf->bones[0].axis_rotation, expected, 1e-12));
}

TEST(AsfReader, ReadsUnitsNamesAndLimits) {
  auto asf = read_asf(fixture("tiny.asf"));
  ASSERT_TRUE(asf.ok()) << core::format_error(asf.error());
  EXPECT_EQ(asf->name, "tiny");
  EXPECT_EQ(asf->version, "1.10");
  EXPECT_DOUBLE_EQ(asf->length_unit, 0.45);
  ASSERT_TRUE(asf->skeleton_only.stated_unit_m.has_value());
  EXPECT_DOUBLE_EQ(*asf->skeleton_only.stated_unit_m, 0.0254 / 0.45);
  EXPECT_EQ(asf->skeleton_only.stated_up, core::UpAxis::Y);
  EXPECT_EQ(asf->angle_unit, core::AngleUnit::Degrees);
  ASSERT_EQ(asf->bones.size(), 3u);
  EXPECT_EQ(asf->bones[1].name, "thigh");
  ASSERT_EQ(asf->bones[1].limits.size(), 3u);
  EXPECT_DOUBLE_EQ(asf->bones[1].limits[2].first, -60.0);
  EXPECT_DOUBLE_EQ(asf->bones[1].limits[2].second, 70.0);
  EXPECT_EQ(asf->bones[2].parent, 1);
  EXPECT_EQ(asf->bones[2].joint, 3);
}

TEST(AsfReader, AcceptsInfiniteLimitsAndRadians) {
  const std::string text =
      ":units\n angle rad\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n:bonedata\n begin\n name b\n"
      " direction 2 0 0\n length 1\n axis 0 0 1.5707963267948966 XYZ\n dof rx rz\n"
      " limits (-inf inf)\n (-3.0 3.0)\n end\n:hierarchy\n begin\n root b\n end\n";
  auto asf = parse_asf(text, "mem.asf");
  ASSERT_TRUE(asf.ok()) << core::format_error(asf.error());
  const AsfBone& b = asf->bones[0];
  EXPECT_TRUE(std::isinf(b.limits[0].first));
  EXPECT_TRUE(test::vectors_near(b.direction, Eigen::Vector3d(1, 0, 0), 1e-15));  // normalised
  EXPECT_TRUE(test::rotations_near(
      b.axis_rotation, Eigen::Quaterniond(Eigen::AngleAxisd(core::kPi / 2, Eigen::Vector3d::UnitZ())), 1e-12));
  // dof rx rz -> M = Rz * Rx (the absent Y in between has angle 0).
  EXPECT_EQ(asf->skeleton_only.joints[1].joint.rotation_order.axes[0], core::Axis::Z);
  EXPECT_EQ(asf->skeleton_only.joints[1].joint.rotation_order.axes[1], core::Axis::X);
}

TEST(AsfReader, RestPoseFkPutsEachBoneEndAtParentEndPlusDirectionTimesLength) {
  auto asf = read_asf(fixture("tiny.asf"));
  ASSERT_TRUE(asf.ok()) << core::format_error(asf.error());
  core::RawClip raw = asf->skeleton_only;
  raw.declared_frames = 1;
  raw.frame_time_s = 1.0 / 120.0;
  raw.values.assign(static_cast<size_t>(raw.channels_per_frame), 0.0);
  auto clip = core::build_clip(raw);
  ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
  const core::GlobalPoses g = core::forward_kinematics(clip->skeleton, clip->motion);
  // hip ends at (1,0,0), thigh at (1,-4,0), shin at (1,-7,0): the shin_end joint.
  EXPECT_TRUE(test::vectors_near(g.position(0, 3), Eigen::Vector3d(1, -4, 0), 1e-12));
  EXPECT_TRUE(test::vectors_near(g.position(0, 4), Eigen::Vector3d(1, -7, 0), 1e-12));
}

// Each malformed fixture: the error code and the line it is reported at.
struct BadAsf {
  const char* file;
  core::ErrorCode code;
  int line;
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

class AsfMalformed : public ::testing::TestWithParam<BadAsf> {};

TEST_P(AsfMalformed, ReportsTheCodeAndLine) {
  const BadAsf& bad = GetParam();
  auto asf = read_asf(fixture(bad.file));
  ASSERT_FALSE(asf.ok()) << bad.file << " parsed";
  EXPECT_EQ(asf.error().code, bad.code) << core::format_error(asf.error());
  EXPECT_EQ(asf.error().line, bad.line) << core::format_error(asf.error());
  EXPECT_EQ(asf.error().file, fixture(bad.file));
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, AsfMalformed,
    ::testing::Values(BadAsf{"asf_syntax.asf", core::ErrorCode::AsfSyntax, 29},
                      BadAsf{"asf_bad_number.asf", core::ErrorCode::BadNumber, 26},
                      BadAsf{"asf_nonfinite.asf", core::ErrorCode::NonFinite, 27},
                      BadAsf{"asf_value_range.asf", core::ErrorCode::ValueRange, 27},
                      BadAsf{"asf_unexpected_end.asf", core::ErrorCode::UnexpectedEnd, 32},
                      BadAsf{"asf_unattached.asf", core::ErrorCode::AsfSyntax, 34},
                      BadAsf{"asf_limits_short.asf", core::ErrorCode::AsfSyntax, 31},
                      BadAsf{"asf_translation_dof.asf", core::ErrorCode::AsfSyntax, 29}),
    fixture_test_name<BadAsf>);

TEST(AsfReader, RefusesAnAbsurdLengthAtTheNumber) {
  auto asf = read_asf(fixture("asf_value_range.asf"));
  ASSERT_FALSE(asf.ok());
  EXPECT_EQ(asf.error().code, core::ErrorCode::ValueRange);
  EXPECT_EQ(asf.error().line, 27);
  EXPECT_EQ(asf.error().column, 13);  // "     length 2e6"
  EXPECT_NE(asf.error().message.find("'length' of bone 'thigh' is '2e6'"), std::string::npos)
      << core::format_error(asf.error());
}

// A chain of n bones, each the child of the previous one.
std::string chain_asf(int n) {
  std::string text = ":root\n order TX TY TZ RX RY RZ\n:bonedata\n";
  for (int i = 0; i < n; ++i) {
    text += " begin\n name b" + std::to_string(i) + "\n direction 0 1 0\n length 1\n dof rx\n end\n";
  }
  text += ":hierarchy\n begin\n root b0\n";
  for (int i = 1; i < n; ++i) text += " b" + std::to_string(i - 1) + " b" + std::to_string(i) + "\n";
  return text + " end\n";
}

TEST(AsfReader, RejectsHierarchiesDeeperThanTheLimit) {
  auto ok = parse_asf(chain_asf(kMaxAsfDepth), "deep.asf");
  ASSERT_TRUE(ok.ok()) << core::format_error(ok.error());
  EXPECT_EQ(ok->skeleton_only.joints.size(), static_cast<size_t>(kMaxAsfDepth) + 2);
  auto deep = parse_asf(chain_asf(kMaxAsfDepth + 1), "deep.asf");
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.error().code, core::ErrorCode::TooDeep);
  // Reported at the hierarchy line that attached the bone beyond the limit.
  const int header_lines = 3 + 6 * (kMaxAsfDepth + 1) + 3;
  EXPECT_EQ(deep.error().line, header_lines + kMaxAsfDepth);
}

TEST(AsfReader, RejectsMoreBonesThanTheLimit) {
  std::string text = ":root\n order TX\n:bonedata\n";
  for (int i = 0; i <= kMaxAsfBones; ++i) {
    text += "begin\nname b" + std::to_string(i) + "\ndirection 0 1 0\nlength 1\nend\n";
  }
  auto asf = parse_asf(text, "many.asf");
  ASSERT_FALSE(asf.ok());
  EXPECT_EQ(asf.error().code, core::ErrorCode::TooLarge);
  EXPECT_EQ(asf.error().line, 3 + 5 * kMaxAsfBones + 1);
}

TEST(AsfReader, RejectsDuplicateBonesAndCycles) {
  const std::string dup =
      ":root\n order TX\n:bonedata\n begin\n name a\n direction 0 1 0\n length 1\n end\n"
      " begin\n name a\n direction 0 1 0\n length 1\n end\n";
  auto d = parse_asf(dup, "dup.asf");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, core::ErrorCode::AsfSyntax);
  EXPECT_EQ(d.error().line, 9);
  const std::string cycle =
      ":root\n order TX\n:bonedata\n begin\n name a\n direction 0 1 0\n length 1\n end\n"
      " begin\n name b\n direction 0 1 0\n length 1\n end\n:hierarchy\n begin\n a b\n b a\n end\n";
  auto c = parse_asf(cycle, "cycle.asf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, core::ErrorCode::AsfSyntax);
  EXPECT_EQ(c.error().line, 4);  // a <-> b never reaches the root: reported at a's begin
}

TEST(AsfReader, RejectsAMissingRoot) {
  auto asf = parse_asf(":units\n length 1\n", "noroot.asf");
  ASSERT_FALSE(asf.ok());
  EXPECT_EQ(asf.error().code, core::ErrorCode::AsfSyntax);
}

TEST(AsfReader, ReportsAMissingFileAsIo) {
  auto asf = read_asf(fixture("does_not_exist.asf"));
  ASSERT_FALSE(asf.ok());
  EXPECT_EQ(asf.error().code, core::ErrorCode::Io);
}

}  // namespace
}  // namespace footfall::io
