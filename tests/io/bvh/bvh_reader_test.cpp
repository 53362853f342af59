#include "io/bvh/bvh_reader.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/clip.h"
#include "io/bvh/bvh_number.h"
#include "io/file_bytes.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

using core::ChannelType;
using core::ErrorCode;

std::string fixture_path(const std::string& name) {
  return (test::source_dir() / "tests" / "data" / "bvh" / name).string();
}

std::string fixture_text(const std::string& name) {
  auto bytes = read_file_bytes(fixture_path(name));
  EXPECT_TRUE(bytes.ok()) << name;
  return bytes.ok() ? *bytes : std::string();
}

std::string rotation_order_name(const core::RawClip& raw, size_t joint) {
  return std::string(raw.joints[joint].joint.rotation_order.name());
}

// The values every variant of three_joints.bvh holds.
const std::vector<double> kThreeJointValues = {1,   10,    -2,   0,  0,  0,  0,  0, 0, 0,  0,  0,
                                               1.5, 10.25, -2.5, 90, -45.5, 12, .5, -.25, 3, 10, 20, 30};

TEST(BvhReader, ReadsTheThreeJointTwoFrameFixture) {
  auto raw = read_bvh(fixture_path("good/three_joints.bvh"));
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->path, fixture_path("good/three_joints.bvh"));
  EXPECT_EQ(raw->skeleton_path, raw->path);
  EXPECT_EQ(raw->format, core::SourceFormat::Bvh);
  EXPECT_EQ(raw->angle_unit, core::AngleUnit::Degrees);
  EXPECT_FALSE(raw->stated_unit_m.has_value());
  EXPECT_FALSE(raw->stated_up.has_value());
  ASSERT_EQ(raw->joints.size(), 4u);
  const char* names[] = {"Hips", "Spine", "Head", "Head_End"};
  const int parents[] = {-1, 0, 1, 2};
  const int lines[] = {2, 6, 10, 14};
  for (size_t j = 0; j < 4; ++j) {
    EXPECT_EQ(raw->joints[j].joint.name, names[j]);
    EXPECT_EQ(raw->joints[j].joint.parent, parents[j]);
    EXPECT_EQ(raw->joints[j].line, lines[j]);
    EXPECT_EQ(raw->joints[j].joint.end_site, j == 3);
  }
  EXPECT_TRUE(test::vectors_near(raw->joints[2].joint.offset, Eigen::Vector3d(0, 3, 0.5), 0));
  EXPECT_TRUE(test::vectors_near(raw->joints[3].joint.offset, Eigen::Vector3d(0, 2, 0), 0));
  const std::vector<ChannelType> root_channels = {ChannelType::XPosition, ChannelType::YPosition,
                                                  ChannelType::ZPosition, ChannelType::ZRotation,
                                                  ChannelType::YRotation, ChannelType::XRotation};
  EXPECT_EQ(raw->joints[0].joint.channels, root_channels);
  EXPECT_TRUE(raw->joints[3].joint.channels.empty());
  EXPECT_EQ(rotation_order_name(*raw, 0), "ZYX");
  EXPECT_EQ(raw->channels_per_frame, 12);
  EXPECT_EQ(raw->declared_frames, 2);
  EXPECT_EQ(raw->num_frames(), 2);
  EXPECT_EQ(raw->frame_time_s, 0.0333333);
  EXPECT_EQ(raw->frame_time_line, 23);
  EXPECT_EQ(raw->motion_line, 24);
  EXPECT_EQ(raw->values, kThreeJointValues);
}

class BvhVariant : public ::testing::TestWithParam<const char*> {};

TEST_P(BvhVariant, ParsesToTheSameValuesAsTheBaseFixture) {
  const std::string name = std::string("good/") + GetParam();
  auto raw = parse_bvh(fixture_text(name), name);
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->joints.size(), 4u);
  EXPECT_EQ(raw->declared_frames, 2);
  EXPECT_NEAR(raw->frame_time_s, 0.0333333, 1e-18);
  EXPECT_EQ(raw->values, kThreeJointValues);
  EXPECT_EQ(raw->joints[3].joint.parent, 2);
  EXPECT_TRUE(raw->joints[3].joint.end_site);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BvhVariant,
                         ::testing::Values("crlf.bvh", "mixed_crlf_lf.bvh", "no_final_newline.bvh",
                                           "tabs_and_blank_lines.bvh", "exponent.bvh",
                                           "frame_time_spacing.bvh", "lowercase_keywords.bvh",
                                           "names_with_spaces.bvh"));

TEST(BvhReader, CountsLinesTheSameWithCrlfAndLf) {
  auto lf = parse_bvh(fixture_text("good/three_joints.bvh"), "lf.bvh");
  auto crlf = parse_bvh(fixture_text("good/crlf.bvh"), "crlf.bvh");
  auto mixed = parse_bvh(fixture_text("good/mixed_crlf_lf.bvh"), "mixed.bvh");
  ASSERT_TRUE(lf.ok() && crlf.ok() && mixed.ok());
  for (const auto* r : {&crlf, &mixed}) {
    EXPECT_EQ((*r)->motion_line, lf->motion_line);
    EXPECT_EQ((*r)->frame_time_line, lf->frame_time_line);
    for (size_t j = 0; j < lf->joints.size(); ++j) EXPECT_EQ((*r)->joints[j].line, lf->joints[j].line);
  }
}

TEST(BvhReader, KeepsSpacesInsideJointNamesAndTrimsTheEnds) {
  auto raw = parse_bvh(fixture_text("good/names_with_spaces.bvh"), "n.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->joints[0].joint.name, "Bip01 Pelvis");
  EXPECT_EQ(raw->joints[2].joint.name, "Bip01 Head");
  EXPECT_EQ(raw->joints[3].joint.name, "Bip01 Head_End");
}

TEST(BvhReader, ReadsEachJointsOwnRotationOrder) {
  auto raw = parse_bvh(fixture_text("good/mixed_orders.bvh"), "m.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(rotation_order_name(*raw, 0), "ZYX");
  EXPECT_EQ(rotation_order_name(*raw, 1), "XZY");
  // Two rotation channels: the present axes in file order, then the missing one.
  EXPECT_EQ(rotation_order_name(*raw, 2), "YXZ");
  EXPECT_EQ(raw->channels_per_frame, 11);
  EXPECT_EQ(raw->values.size(), 22u);
  EXPECT_EQ(raw->values.back(), 30);
}

TEST(BvhReader, ReadsTranslationChannelsOnAChildJoint) {
  auto raw = parse_bvh(fixture_text("good/translation_on_child.bvh"), "t.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  const std::vector<ChannelType> spine = {ChannelType::ZRotation, ChannelType::XRotation,
                                          ChannelType::YRotation, ChannelType::XPosition,
                                          ChannelType::YPosition, ChannelType::ZPosition};
  EXPECT_EQ(raw->joints[1].joint.channels, spine);
  EXPECT_EQ(rotation_order_name(*raw, 1), "ZXY");
  EXPECT_EQ(raw->channels_per_frame, 15);
  EXPECT_EQ(raw->values[9], 0.1);
  EXPECT_EQ(raw->values[15 + 9], -1);
  auto clip = core::build_clip(*raw, {core::TranslationConvention::AddToOffset, {}});
  ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
  EXPECT_TRUE(test::vectors_near(clip->motion.translation(0, 1), Eigen::Vector3d(0.1, 5.2, 0.3), 1e-15));
}

struct BadFixture {
  const char* file;
  ErrorCode code;
  int line;
};

class BvhMalformed : public ::testing::TestWithParam<BadFixture> {};

TEST_P(BvhMalformed, ReportsTheCodeAndLine) {
  const BadFixture& f = GetParam();
  const std::string path = std::string("bad/") + f.file;
  auto raw = parse_bvh(fixture_text(path), path);
  ASSERT_FALSE(raw.ok()) << f.file << " parsed";
  EXPECT_EQ(raw.error().code, f.code) << core::format_error(raw.error());
  EXPECT_EQ(raw.error().line, f.line) << core::format_error(raw.error());
  EXPECT_GE(raw.error().column, 1) << core::format_error(raw.error());
  EXPECT_EQ(raw.error().file, path);
  EXPECT_FALSE(raw.error().message.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, BvhMalformed,
    ::testing::Values(BadFixture{"syntax_garbage.bvh", ErrorCode::Syntax, 1},
                      BadFixture{"syntax_unexpected_token.bvh", ErrorCode::Syntax, 8},
                      BadFixture{"unexpected_end.bvh", ErrorCode::UnexpectedEnd, 4},
                      BadFixture{"bad_number.bvh", ErrorCode::BadNumber, 12},
                      BadFixture{"bad_number_motion.bvh", ErrorCode::BadNumber, 25},
                      BadFixture{"non_finite_offset.bvh", ErrorCode::NonFinite, 8},
                      BadFixture{"non_finite_motion.bvh", ErrorCode::NonFinite, 25},
                      BadFixture{"non_finite_offset_nan.bvh", ErrorCode::NonFinite, 45},
                      BadFixture{"value_range_root_1e300.bvh", ErrorCode::ValueRange, 194},
                      BadFixture{"value_range_motion_2e6.bvh", ErrorCode::ValueRange, 190},
                      BadFixture{"value_range_offset_2e6.bvh", ErrorCode::ValueRange, 16},
                      BadFixture{"channel_count_declared.bvh", ErrorCode::ChannelCount, 9},
                      BadFixture{"channel_count_too_few_names.bvh", ErrorCode::ChannelCount, 10},
                      BadFixture{"channel_count_too_many_names.bvh", ErrorCode::ChannelCount, 9},
                      BadFixture{"channel_count_short_line.bvh", ErrorCode::ChannelCount, 24},
                      BadFixture{"channel_count_long_line.bvh", ErrorCode::ChannelCount, 24},
                      BadFixture{"channel_count_end_site.bvh", ErrorCode::ChannelCount, 17},
                      BadFixture{"unknown_channel.bvh", ErrorCode::UnknownChannel, 9},
                      BadFixture{"frame_count_negative.bvh", ErrorCode::FrameCount, 22},
                      BadFixture{"frame_count_not_integer.bvh", ErrorCode::FrameCount, 22},
                      BadFixture{"frame_count_huge.bvh", ErrorCode::FrameCount, 22},
                      BadFixture{"frame_count_fewer_lines.bvh", ErrorCode::FrameCount, 26},
                      BadFixture{"frame_count_more_lines.bvh", ErrorCode::FrameCount, 25},
                      BadFixture{"frame_time_zero.bvh", ErrorCode::FrameTime, 23},
                      BadFixture{"frame_time_negative.bvh", ErrorCode::FrameTime, 23},
                      BadFixture{"hierarchy_extra_brace.bvh", ErrorCode::Hierarchy, 21},
                      BadFixture{"hierarchy_missing_brace.bvh", ErrorCode::Hierarchy, 20},
                      BadFixture{"hierarchy_no_joints.bvh", ErrorCode::Hierarchy, 2},
                      BadFixture{"hierarchy_duplicate_name.bvh", ErrorCode::Hierarchy, 10}),
    [](const ::testing::TestParamInfo<BadFixture>& param_info) {
      std::string name = param_info.param.file;
      name = name.substr(0, name.find('.'));
      return name;
    });

// Values no motion file plausibly holds are refused at the number, with the frame as the
// MOTION section counts it (from 1) and the joint and channel.
TEST(BvhReader, RefusesAbsurdValuesAtTheNumber) {
  struct Case {
    const char* file;
    int line, column;
    const char* says;
  };
  for (const Case& c : {Case{"value_range_root_1e300.bvh", 194, 1, "frame 7, Hips Xposition is '1e300'"},
                        Case{"value_range_motion_2e6.bvh", 190, 68, "frame 3, LeftUpLeg Zrotation is '-2e6'"},
                        Case{"value_range_offset_2e6.bvh", 16, 20, "OFFSET component of joint 'LeftLeg' is '-2e6'"},
                        Case{"non_finite_offset_nan.bvh", 45, 21, "OFFSET component of joint 'RightLeg' is 'nan'"}}) {
    const std::string path = std::string("bad/") + c.file;
    auto raw = parse_bvh(fixture_text(path), path);
    ASSERT_FALSE(raw.ok()) << c.file;
    EXPECT_EQ(raw.error().line, c.line) << core::format_error(raw.error());
    EXPECT_EQ(raw.error().column, c.column) << core::format_error(raw.error());
    EXPECT_NE(raw.error().message.find(c.says), std::string::npos) << core::format_error(raw.error());
  }
}

TEST(BvhReader, AcceptsValuesAtTheLimitAndRefusesTheNextOneUp) {
  const std::string base = fixture_text("good/three_joints.bvh");
  const std::string first_frame = "1 10 -2 0 0 0 0 0 0 0 0 0";
  ASSERT_NE(base.find(first_frame), std::string::npos);
  for (const char* value : {"1e6", "-1000000", "1000000.0"}) {
    std::string text = base;
    text.replace(text.find(first_frame), 1, value);
    auto raw = parse_bvh(text, "limit.bvh");
    EXPECT_TRUE(raw.ok()) << value << ": " << core::format_error(raw.error());
  }
  for (const char* value : {"1000000.1", "-1.000001e6", "1e308", "1e999"}) {
    std::string text = base;
    text.replace(text.find(first_frame), 1, value);
    auto raw = parse_bvh(text, "limit.bvh");
    ASSERT_FALSE(raw.ok()) << value;
    EXPECT_EQ(raw.error().code, std::string(value) == "1e999" ? ErrorCode::NonFinite : ErrorCode::ValueRange)
        << core::format_error(raw.error());
    EXPECT_EQ(raw.error().line, 24);
    EXPECT_EQ(raw.error().column, 1);
  }
}

TEST(BvhReader, RefusesAnAbsurdFrameTime) {
  const std::string base = fixture_text("good/three_joints.bvh");
  const std::string header = "Frame Time: 0.0333333";
  ASSERT_NE(base.find(header), std::string::npos);
  for (const char* value : {"1e-300", "1e-7", "2e6", "inf", "nan"}) {
    std::string text = base;
    text.replace(text.find(header), header.size(), std::string("Frame Time: ") + value);
    auto raw = parse_bvh(text, "time.bvh");
    ASSERT_FALSE(raw.ok()) << value;
    EXPECT_EQ(raw.error().code, ErrorCode::FrameTime) << core::format_error(raw.error());
    EXPECT_EQ(raw.error().line, 23) << value;
    EXPECT_EQ(raw.error().column, 13) << value;
  }
  for (const char* value : {"1e-6", "1e6"}) {
    std::string text = base;
    text.replace(text.find(header), header.size(), std::string("Frame Time: ") + value);
    auto raw = parse_bvh(text, "time.bvh");
    EXPECT_TRUE(raw.ok()) << value << ": " << core::format_error(raw.error());
  }
}

TEST(BvhReader, PrintsErrorsAsPathLineColumn) {
  auto raw = parse_bvh(fixture_text("bad/unknown_channel.bvh"), "clips/u.bvh");
  ASSERT_FALSE(raw.ok());
  // "\t\tCHANNELS 3 Zrotation Yrotaton": the bad name starts in column 24.
  EXPECT_EQ(raw.error().column, 24);
  EXPECT_EQ(core::format_error(raw.error()).rfind("clips/u.bvh:9:24: error: ", 0), 0u)
      << core::format_error(raw.error());
}

TEST(BvhReader, ReportsAMissingFileAsIo) {
  auto raw = read_bvh(fixture_path("does_not_exist.bvh"));
  ASSERT_FALSE(raw.ok());
  EXPECT_EQ(raw.error().code, ErrorCode::Io);
}

TEST(BvhReader, RejectsAFrameCountTheRemainingBytesCannotHold) {
  std::string text = fixture_text("good/three_joints.bvh");
  for (const char* claim : {"Frames: 2000000000", "Frames: 1000000000000", "Frames: 13"}) {
    std::string t = text;
    t.replace(t.find("Frames: 2"), 9, claim);
    auto raw = parse_bvh(t, "claim.bvh");
    ASSERT_FALSE(raw.ok()) << claim;
    EXPECT_EQ(raw.error().code, ErrorCode::FrameCount) << claim;
    EXPECT_EQ(raw.error().line, 22) << claim;
  }
}

TEST(BvhReader, RejectsNestingDeeperThanTheLimitWithoutRecursing) {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  const int depth = 100000;
  text.reserve(static_cast<size_t>(depth) * 40);
  for (int i = 1; i < depth; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  for (int i = 0; i < depth; ++i) text += "}\n";
  text += "MOTION\nFrames: 0\nFrame Time: 0.01\n";
  auto raw = parse_bvh(text, "deep.bvh");
  ASSERT_FALSE(raw.ok());
  EXPECT_EQ(raw.error().code, ErrorCode::TooDeep);
  // Joint j513 (depth 513) is declared on line 2 + 513 * 4.
  EXPECT_EQ(raw.error().line, 2 + (kMaxBvhDepth + 1) * 4);
}

TEST(BvhReader, AcceptsNestingExactlyAtTheLimit) {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int i = 1; i <= kMaxBvhDepth; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\n";
  for (int i = 0; i <= kMaxBvhDepth; ++i) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.01\n";
  for (int i = 0; i <= kMaxBvhDepth; ++i) text += "1 ";
  auto raw = parse_bvh(text, "deep_ok.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->joints.size(), static_cast<size_t>(kMaxBvhDepth) + 1);
  EXPECT_EQ(raw->joints.back().joint.parent, kMaxBvhDepth - 1);
}

TEST(BvhReader, RejectsMoreJointsThanTheLimit) {
  std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  text.reserve(static_cast<size_t>(kMaxBvhJoints) * 36);
  for (int i = 1; i <= kMaxBvhJoints; ++i) text += "JOINT j" + std::to_string(i) + " {OFFSET 0 0 0 CHANNELS 0}\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0\n";
  auto raw = parse_bvh(text, "wide.bvh");
  ASSERT_FALSE(raw.ok());
  EXPECT_EQ(raw.error().code, ErrorCode::TooLarge);
  EXPECT_EQ(raw.error().line, 5 + kMaxBvhJoints);
}

TEST(BvhReader, RejectsInputWithoutJoints) {
  struct Case {
    const char* text;
    ErrorCode code;
  };
  for (const Case& c : {Case{"", ErrorCode::UnexpectedEnd}, Case{" \r\n\t\n", ErrorCode::UnexpectedEnd},
                        Case{"HIERARCHY", ErrorCode::Hierarchy}, Case{"HIERARCHY\r\n", ErrorCode::Hierarchy},
                        Case{"HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 1\n", ErrorCode::Hierarchy},
                        Case{"MOTION\nFrames: 0\n", ErrorCode::Syntax}}) {
    auto raw = parse_bvh(c.text, "empty.bvh");
    ASSERT_FALSE(raw.ok()) << c.text;
    EXPECT_EQ(raw.error().code, c.code) << core::format_error(raw.error());
  }
}

TEST(BvhReader, RejectsAHierarchyWithoutChannels) {
  auto raw = parse_bvh("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n\n",
                       "nochannels.bvh");
  ASSERT_FALSE(raw.ok());
  EXPECT_EQ(raw.error().code, ErrorCode::ChannelCount);
  EXPECT_EQ(raw.error().line, 7);
}

TEST(BvhReader, ParsesZeroFrames) {
  std::string text = fixture_text("good/three_joints.bvh");
  text = text.substr(0, text.find("Frames: 2")) + "Frames: 0\nFrame Time: 0.01\n";
  auto raw = parse_bvh(text, "zero.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->declared_frames, 0);
  EXPECT_TRUE(raw->values.empty());
  // Where the count is, for pipeline::load_clip's refusal of a clip without motion.
  EXPECT_EQ(raw->frames_line, 22);
  EXPECT_EQ(raw->frames_column, 9);
}

TEST(BvhReader, RecordsWhereTheFrameCountIs) {
  auto raw = parse_bvh(fixture_text("bad/empty_zero_frames.bvh"), "empty.bvh");
  ASSERT_TRUE(raw.ok()) << core::format_error(raw.error());
  EXPECT_EQ(raw->declared_frames, 0);
  EXPECT_EQ(raw->frames_line, 186);
  EXPECT_EQ(raw->frames_column, 9);
}

// --- the number scanner --------------------------------------------------------------

double scan(const std::string& text, size_t* consumed = nullptr) {
  const char* p = text.data();
  double v = -12345.0;
  EXPECT_EQ(detail::scan_bvh_number(&p, text.data() + text.size(), &v), detail::NumberScan::Ok) << text;
  if (consumed) *consumed = static_cast<size_t>(p - text.data());
  return v;
}

TEST(BvhNumber, ReadsTheSpellingsFoundInRealFiles) {
  EXPECT_EQ(scan(".0083333"), 0.0083333);
  EXPECT_EQ(scan("-.5"), -0.5);
  EXPECT_EQ(scan("5."), 5.0);
  EXPECT_EQ(scan("+7.25"), 7.25);
  EXPECT_EQ(scan("-21"), -21.0);
  EXPECT_EQ(scan("1e-05"), 1e-05);
  EXPECT_EQ(scan("-2.5E+3"), -2500.0);
  EXPECT_TRUE(std::signbit(scan("-0.000")));
  EXPECT_TRUE(std::isnan(scan("nan")));
  EXPECT_TRUE(std::isinf(scan("-inf")));
  EXPECT_TRUE(std::isinf(scan("1e999")));
  size_t consumed = 0;
  EXPECT_EQ(scan("12.5abc", &consumed), 12.5);
  EXPECT_EQ(consumed, 4u);
}

TEST(BvhNumber, RejectsTextThatIsNoNumber) {
  for (const std::string text : {"", "-", "+", ".", "-.", "abc", "+-1", "e5", "}"}) {
    const char* p = text.data();
    double v = 0;
    EXPECT_EQ(detail::scan_bvh_number(&p, text.data() + text.size(), &v), detail::NumberScan::NotANumber) << text;
    EXPECT_EQ(p, text.data()) << text;
  }
}

TEST(BvhNumber, NeverReadsPastTheEnd) {
  // The buffer continues with digits that must not be read.
  const std::string buffer = "12.34567";
  const char* p = buffer.data();
  double v = 0;
  ASSERT_EQ(detail::scan_bvh_number(&p, buffer.data() + 4, &v), detail::NumberScan::Ok);
  EXPECT_EQ(v, 12.3);
  EXPECT_EQ(p, buffer.data() + 4);
}

TEST(BvhNumber, MatchesStrtodBitForBitOnRandomDecimals) {
  std::mt19937_64 rng(20240611);
  std::uniform_int_distribution<int> digits(0, 21), coin(0, 1), digit(0, 9);
  int mismatches = 0;
  for (int i = 0; i < 200000; ++i) {
    std::string s = coin(rng) ? "-" : "";
    const int int_digits = digits(rng) % 8;
    for (int k = 0; k < int_digits; ++k) s += static_cast<char>('0' + digit(rng));
    const int frac_digits = digits(rng);
    if (frac_digits > 0 || int_digits == 0) {
      s += '.';
      for (int k = 0; k < std::max(frac_digits, 1); ++k) s += static_cast<char>('0' + digit(rng));
    }
    const double expected = std::strtod(s.c_str(), nullptr);
    const double got = scan(s);
    if (std::bit_cast<std::uint64_t>(expected) != std::bit_cast<std::uint64_t>(got)) {
      if (++mismatches < 5) ADD_FAILURE() << s << ": strtod " << expected << ", scanner " << got;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(BvhNumber, RoundTripsShortestAndFullPrecisionDoubles) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  for (int i = 0; i < 100000; ++i) {
    const double x = i % 3 == 0 ? std::bit_cast<double>(rng() & 0x7fefffffffffffffULL) : u(rng);
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, x);
    ASSERT_EQ(scan(std::string(buf, r.ptr)), x);
    const int n = std::snprintf(buf, sizeof buf, "%.17g", x);
    ASSERT_EQ(scan(std::string(buf, static_cast<size_t>(n))), x);
  }
}

// --- damage --------------------------------------------------------------------------

bool is_reader_code(ErrorCode c) {
  switch (c) {
    case ErrorCode::Syntax: case ErrorCode::UnexpectedEnd: case ErrorCode::BadNumber:
    case ErrorCode::NonFinite: case ErrorCode::ValueRange: case ErrorCode::ChannelCount: case ErrorCode::UnknownChannel:
    case ErrorCode::FrameCount: case ErrorCode::FrameTime: case ErrorCode::Hierarchy:
    case ErrorCode::TooDeep: case ErrorCode::TooLarge:
      return true;
    default:
      return false;
  }
}

int count_lines(const std::string& text) {
  return 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// Any outcome is fine as long as it is clean: an error with a reader code and a position
// inside the text, or a clip that build_clip can take.
void expect_clean_outcome(const std::string& text, const std::string& what) {
  auto raw = parse_bvh(text, "damaged.bvh");
  if (!raw.ok()) {
    EXPECT_TRUE(is_reader_code(raw.error().code)) << what << ": " << core::format_error(raw.error());
    EXPECT_GE(raw.error().line, 1) << what;
    EXPECT_LE(raw.error().line, count_lines(text)) << what;
    EXPECT_GE(raw.error().column, 1) << what;
    return;
  }
  EXPECT_EQ(raw->num_frames(), raw->declared_frames) << what;
  auto clip = core::build_clip(*raw);
  EXPECT_TRUE(clip.ok()) << what << ": " << core::format_error(clip.error());
}

TEST(BvhDamage, EveryTruncationEndsInACleanResult) {
  for (const char* name : {"good/three_joints.bvh", "good/crlf.bvh", "good/translation_on_child.bvh"}) {
    const std::string text = fixture_text(name);
    const size_t last_line = text.rfind('\n', text.size() - 2) + 1;
    for (size_t cut = 0; cut < text.size(); ++cut) {
      const std::string part = text.substr(0, cut);
      expect_clean_outcome(part, std::string(name) + " cut at " + std::to_string(cut));
      // Anything that stops before the last frame's line lacks data.
      if (cut < last_line) {
        EXPECT_FALSE(parse_bvh(part, "cut.bvh").ok()) << name << " cut at " << cut;
      }
    }
  }
}

TEST(BvhDamage, RandomOverwritesEndInACleanResult) {
  const std::string text = fixture_text("good/three_joints.bvh");
  std::mt19937 rng(12345);
  std::uniform_int_distribution<size_t> pos(0, text.size() - 1);
  std::uniform_int_distribution<int> len(1, 16), byte(0, 255), kind(0, 3);
  const std::string alphabet = " \t\r\n{}.-+eE0123456789:";
  int errors = 0;
  for (int attempt = 0; attempt < 4000; ++attempt) {
    std::string t = text;
    const size_t at = pos(rng);
    const int n = len(rng);
    const int k = kind(rng);
    for (int i = 0; i < n && at + static_cast<size_t>(i) < t.size(); ++i) {
      // Mix arbitrary bytes with characters that matter to the grammar.
      t[at + static_cast<size_t>(i)] = k == 0 ? static_cast<char>(byte(rng))
                                              : alphabet[static_cast<size_t>(byte(rng)) % alphabet.size()];
    }
    expect_clean_outcome(t, "attempt " + std::to_string(attempt));
    errors += parse_bvh(t, "x.bvh").ok() ? 0 : 1;
  }
  // Most damage must be caught; a few overwrites land on harmless spots (digits, spaces).
  EXPECT_GT(errors, 1000);
}

}  // namespace
}  // namespace footfall::io
