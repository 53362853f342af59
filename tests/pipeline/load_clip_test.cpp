// Every real file Footfall is expected to read: the bundled data/ samples always, and the
// whole ../shared/data corpus when present.
#include "pipeline/load_clip.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "io/read_clip.h"
#include "pipeline/retarget_clip.h"
#include "tests/test_support.h"

namespace footfall::pipeline {
namespace {

std::vector<std::string> motion_files_under(const std::filesystem::path& root) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (e.is_regular_file() && io::is_motion_file(e.path().string())) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// What every loaded file must satisfy.
void expect_sound(const std::string& path, const LoadedClip& c) {
  SCOPED_TRACE(path);
  // The declared count is what the file holds; converter frames are the only difference.
  EXPECT_EQ(c.clip.motion.num_frames + c.converter.count, c.declared_frames);
  EXPECT_GT(c.clip.motion.num_frames, 0);
  for (const auto& t : c.clip.motion.translations) ASSERT_TRUE(t.allFinite());
  for (const auto& q : c.clip.motion.rotations) {
    ASSERT_TRUE(q.coeffs().allFinite());
    ASSERT_NEAR(q.norm(), 1.0, 1e-9);
  }
  for (const auto& p : c.poses.positions) ASSERT_TRUE(p.allFinite());
  for (const core::LegChain& leg : c.legs.legs) {
    EXPECT_GE(leg.hip, 0);
    EXPECT_GT(leg.knee, leg.hip);
    EXPECT_GT(leg.ankle, leg.knee);
    EXPECT_GE(leg.toe_tip, leg.ankle);
  }
  EXPECT_NE(c.legs.left().hip, c.legs.right().hip);
  EXPECT_EQ(c.sha256.size(), 64u);
  EXPECT_TRUE(c.clip.info.normalised);
}

TEST(LoadClip, ReadsEveryBundledSample) {
  const auto files = motion_files_under(test::source_dir() / "data");
  ASSERT_EQ(files.size(), 5u);  // four BVH and one AMC (its ASF is found by the CMU layout)
  for (const std::string& f : files) {
    auto c = load_clip(f);
    ASSERT_TRUE(c.ok()) << core::format_error(c.error());
    expect_sound(f, *c);
    const double leg = core::mean_leg_length(c->clip.skeleton, c->legs);
    EXPECT_GT(leg, 0.6) << f;
    EXPECT_LT(leg, 1.0) << f;
  }
}

TEST(LoadClip, ReadsEveryFileOfTheSharedCorpus) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  const auto files = motion_files_under(test::shared_data());
  ASSERT_GE(files.size(), 31u);  // 8 cgspeed + 4 alternative + 12 Bandai Namco BVH, 7 AMC
  for (const std::string& f : files) {
    LoadOptions options;
    // The one file whose unit cannot be detected: a Daz figure scaled by 1/128 (its unit is
    // 1.28 m; see docs/conventions.md).
    if (f.find("60_10_daz_scaled") != std::string::npos) options.normalise.unit_m = 1.28;
    auto c = load_clip(f, options);
    ASSERT_TRUE(c.ok()) << core::format_error(c.error());
    expect_sound(f, *c);
    EXPECT_TRUE(c->normalise.unit.plausible) << f;
    EXPECT_EQ(c->normalise.up.axis, core::UpAxis::Y) << f;
  }
}

TEST(LoadClip, AppliesTheKnownFrameRateFixAndTheOverride) {
  const std::string path = (test::source_dir() / "data/cmu-bvh/75_16.bvh").string();
  auto fixed = load_clip(path);
  ASSERT_TRUE(fixed.ok());
  EXPECT_NEAR(fixed->clip.motion.fps(), 60.0, 1e-9);
  EXPECT_EQ(fixed->frame_rate.source, core::FrameRateSource::KnownIssue);
  LoadOptions options;
  options.fps = 120.0;
  auto overridden = load_clip(path, options);
  ASSERT_TRUE(overridden.ok());
  EXPECT_NEAR(overridden->clip.motion.fps(), 120.0, 1e-9);
  EXPECT_EQ(overridden->frame_rate.source, core::FrameRateSource::Override);
}

TEST(LoadClip, TrimsConverterFramesUnlessTold) {
  const std::string path = (test::source_dir() / "data/cmu-bvh/07_12.bvh").string();
  auto detected = load_clip(path);
  ASSERT_TRUE(detected.ok());
  EXPECT_EQ(detected->converter.count, 2);  // the T-pose, then an all-zero frame
  LoadOptions keep;
  keep.trim_frames = 0;
  auto kept = load_clip(path, keep);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->clip.motion.num_frames, 264);
}

TEST(LoadClip, ReportsAReaderErrorWithItsLocation) {
  const auto dir = test::temp_dir("load-bad");
  const std::string path = (dir / "broken.bvh").string();
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fputs("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Wrotation\n", f);
  std::fclose(f);
  auto c = load_clip(path);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().file, path);
  EXPECT_EQ(c.error().line, 5);
  std::filesystem::remove_all(dir);
}

std::string bad_bvh(const std::string& name) {
  return (test::source_dir() / "tests/data/bvh/bad" / name).string();
}

TEST(LoadClip, RefusesAFileWithoutFramesAtItsFrameCount) {
  const std::string path = bad_bvh("empty_zero_frames.bvh");
  auto c = load_clip(path);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, core::ErrorCode::EmptyClip);
  EXPECT_EQ(c.error().file, path);
  EXPECT_EQ(c.error().line, 186);  // "Frames: 0": the 0
  EXPECT_EQ(c.error().column, 9);
  // As a target skeleton only its skeleton counts.
  LoadOptions skeleton;
  skeleton.skeleton_only = true;
  auto s = load_clip(path, skeleton);
  ASSERT_TRUE(s.ok()) << core::format_error(s.error());
  EXPECT_EQ(s->clip.skeleton.num_joints(), 38);
  auto target = read_target_skeleton(path);
  EXPECT_TRUE(target.ok()) << core::format_error(target.error());
}

TEST(LoadClip, RefusesATrimThatLeavesNoFrames) {
  const std::string path = (test::source_dir() / "data/cmu-bvh/07_12.bvh").string();
  LoadOptions options;
  options.trim_frames = 264;  // every frame of the file
  auto c = load_clip(path, options);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, core::ErrorCode::EmptyClip);
  EXPECT_EQ(c.error().file, path);
  EXPECT_GT(c.error().line, 0);
  EXPECT_EQ(c.error().column, 9);
  EXPECT_NE(c.error().message.find("trimming 264"), std::string::npos) << core::format_error(c.error());
  options.trim_frames = 263;
  auto one = load_clip(path, options);
  ASSERT_TRUE(one.ok()) << core::format_error(one.error());
  EXPECT_EQ(one->clip.motion.num_frames, 1);
}

// The file's numbers are within the limit in file units; a unit can still scale them
// beyond it (or shrink the body to nothing), which would give infinite statistics.
TEST(LoadClip, RefusesAUnitThatMakesTheClipAbsurd) {
  const std::string path = (test::source_dir() / "data/cmu-bvh/16_05.bvh").string();
  LoadOptions options;
  options.normalise.unit_m = 1e300;
  auto huge = load_clip(path, options);
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error().code, core::ErrorCode::ValueRange);
  EXPECT_EQ(huge.error().file, path);
  EXPECT_NE(huge.error().message.find("frame 2: joint 'Hips'"), std::string::npos)  // frame 1 is trimmed
      << core::format_error(huge.error());
  EXPECT_NE(huge.error().message.find("1e+300 m per file unit (option)"), std::string::npos)
      << core::format_error(huge.error());

  options.normalise.unit_m = 1e-300;
  auto tiny = load_clip(path, options);
  ASSERT_FALSE(tiny.ok());
  EXPECT_EQ(tiny.error().code, core::ErrorCode::ValueRange);
  EXPECT_EQ(tiny.error().file, path);
  EXPECT_NE(tiny.error().message.find("the legs measure"), std::string::npos) << core::format_error(tiny.error());

  options.normalise.unit_m = 1000.0;  // a giant, but a finite one
  auto big = load_clip(path, options);
  EXPECT_TRUE(big.ok()) << core::format_error(big.error());
}

TEST(LoadClip, NamesFramesAsTheFileNumbersThem) {
  const std::string path = (test::source_dir() / "data/cmu-bvh/07_12.bvh").string();
  auto c = load_clip(path);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c->converter.count, 2);
  EXPECT_EQ(frame_label(*c, 0, false), "frame 3");
  EXPECT_EQ(frame_label(*c, 0, true), "resampled frame 1");
  EXPECT_TRUE(check_positions(*c, path).ok());
  c->poses.positions[c->poses.index(4, 1)].y() = std::numeric_limits<double>::infinity();
  const core::Status st = check_positions(*c, path, /*resampled=*/true);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, core::ErrorCode::ValueRange);
  EXPECT_EQ(st.error().file, path);
  EXPECT_EQ(st.error().message.rfind("resampled frame 5: joint '" + c->clip.skeleton.joints[1].name + "'", 0), 0u)
      << st.error().message;
}

// load_clip_report (what inspect reads) is load_clip without the poses: the same clip,
// decisions and floor, bit for bit.
void expect_same_report(const std::string& path, const LoadOptions& options) {
  SCOPED_TRACE(path);
  auto full = load_clip(path, options);
  auto report = load_clip_report(path, options, /*with_sha256=*/true);
  ASSERT_EQ(full.ok(), report.ok());
  if (!full.ok()) {
    EXPECT_EQ(core::format_error(report.error()), core::format_error(full.error()));
    return;
  }
  EXPECT_TRUE(report->poses.positions.empty());
  EXPECT_EQ(report->sha256, full->sha256);
  EXPECT_EQ(report->declared_frames, full->declared_frames);
  EXPECT_EQ(report->converter.count, full->converter.count);
  EXPECT_EQ(report->converter.reasons, full->converter.reasons);
  EXPECT_EQ(report->clip.motion.num_frames, full->clip.motion.num_frames);
  EXPECT_EQ(report->clip.motion.frame_time_s, full->clip.motion.frame_time_s);
  EXPECT_EQ(report->normalise.unit.unit_m, full->normalise.unit.unit_m);
  EXPECT_EQ(report->normalise.up.axis, full->normalise.up.axis);
  EXPECT_EQ(report->normalise.up.agreement, full->normalise.up.agreement);
  EXPECT_EQ(report->floor.frames, full->floor.frames);
  EXPECT_EQ(report->floor.height_m, full->floor.height_m);
  EXPECT_EQ(report->floor.minimum_m, full->floor.minimum_m);
  EXPECT_EQ(report->floor.ankle_low_m, full->floor.ankle_low_m);
  EXPECT_EQ(report->floor.toe_tip_low_m, full->floor.toe_tip_low_m);
  EXPECT_TRUE(load_clip_report(path, options, /*with_sha256=*/false)->sha256.empty());
}

TEST(LoadClipReport, IsLoadClipWithoutThePosesForEveryBundledSample) {
  for (const std::string& f : motion_files_under(test::source_dir() / "data")) {
    expect_same_report(f, {});
    LoadOptions up_z;  // a rotated clip, to exercise the normalisation too
    up_z.normalise.up_axis = core::UpAxis::Z;
    expect_same_report(f, up_z);
  }
}

TEST(LoadClipReport, IsLoadClipWithoutThePosesForTheSharedCorpus) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  for (const std::string& f : motion_files_under(test::shared_data())) expect_same_report(f, {});
}

TEST(LoadClipReport, RefusesAnAbsurdUnitAsLoadClipDoes) {
  const std::string path = (test::source_dir() / "data/cmu-bvh/16_05.bvh").string();
  for (double unit_m : {1e300, 1e-300}) {
    LoadOptions options;
    options.normalise.unit_m = unit_m;
    expect_same_report(path, options);
  }
}

// The range check runs a block of frames at a time: a clip that first leaves the range
// late in the clip is refused at the same frame as load_clip's whole-clip check.
TEST(LoadClipReport, NamesTheSameFrameForAFaultPastTheFirstBlock) {
  const std::string path = (test::source_dir() / "data/cmu-bvh/16_05.bvh").string();
  LoadOptions metres;
  metres.normalise.unit_m = 1.0;
  auto c = load_clip(path, metres);
  ASSERT_TRUE(c.ok());
  // The first frame past 100 whose largest coordinate beats every earlier frame's: a unit
  // between the two puts it, and no earlier frame, beyond the limit.
  double before = 0.0;
  int frame = -1;
  double at = 0.0;
  for (int f = 0; f < c->poses.num_frames; ++f) {
    double m = 0.0;
    for (int j = 0; j < c->poses.num_joints; ++j) m = std::max(m, c->poses.position(f, j).cwiseAbs().maxCoeff());
    if (f > 100 && m > before * (1 + 1e-6)) {
      frame = f;
      at = m;
      break;
    }
    before = std::max(before, m);
  }
  ASSERT_GT(frame, 100) << "no frame past 100 reaches a new extreme";
  LoadOptions options;
  options.normalise.unit_m = core::kMaxAbsValue / (0.5 * (before + at));
  auto full = load_clip(path, options);
  ASSERT_FALSE(full.ok());
  EXPECT_NE(full.error().message.find(frame_label(*c, frame, false) + ": "), std::string::npos)
      << full.error().message;
  expect_same_report(path, options);
}

}  // namespace
}  // namespace footfall::pipeline
