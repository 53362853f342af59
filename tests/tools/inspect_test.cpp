// `footfall inspect` reports what pipeline::load_clip computes: its lighter load
// (load_clip_report, without the clip's poses) cannot drift from the path every other
// command takes. The numbers are compared exactly: JSON prints doubles so they read back
// bit for bit, and the text prints them at its own precision from the same value.
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pipeline/load_clip.h"
#include "tests/test_support.h"

namespace footfall {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Sample {
  const char* file;      // under data/
  const char* skeleton;  // under data/, or ""
};

const Sample kSamples[] = {
    {"cmu-bvh/07_12.bvh", ""},
    {"cmu-bvh/16_05.bvh", ""},
    {"cmu-bvh/75_16.bvh", ""},
    {"cmu-bvh-alt/131_01_max.bvh", ""},
    {"cmu-asf-amc/02_03.amc", "cmu-asf-amc/02.asf"},
};

std::string inspect(const std::string& args, int* code) {
  return test::run_command(test::footfall_exe() + " inspect " + args + " 2>&1", code);
}

TEST(Inspect, PrintsWhatLoadClipComputesForEveryBundledSample) {
  FOOTFALL_REQUIRE_EXE();
  for (const Sample& s : kSamples) {
    const std::string path = (test::source_dir() / "data" / s.file).string();
    SCOPED_TRACE(path);
    pipeline::LoadOptions options;
    std::string args = "'" + path + "'";
    if (*s.skeleton) {
      options.skeleton_path = (test::source_dir() / "data" / s.skeleton).string();
      args += " --skeleton '" + options.skeleton_path + "'";
    }
    auto c = pipeline::load_clip(path, options);
    ASSERT_TRUE(c.ok()) << core::format_error(c.error());

    int code = -1;
    const json all = json::parse(inspect("--json " + args, &code));
    ASSERT_EQ(code, 0);
    ASSERT_EQ(all.size(), 1u);
    const json& j = all[0];
    EXPECT_EQ(j["sha256"].get<std::string>(), c->sha256);
    EXPECT_EQ(j["declared_frames"].get<std::int64_t>(), c->declared_frames);
    EXPECT_EQ(j["converter_frames"]["count"].get<int>(), c->converter.count);
    EXPECT_EQ(j["frames"].get<int>(), c->clip.motion.num_frames);
    EXPECT_EQ(j["frame_rate"]["fps"].get<double>(), c->clip.motion.fps());
    EXPECT_EQ(j["duration_s"].get<double>(), c->clip.motion.duration_s());
    EXPECT_EQ(j["units"]["metres_per_unit"].get<double>(), c->normalise.unit.unit_m);
    EXPECT_EQ(j["up_axis"]["agreement"].get<double>(), c->normalise.up.agreement);
    EXPECT_EQ(j["floor_height_m"].get<double>(), c->floor.height_m);
    EXPECT_EQ(j["lowest_foot_point_m"].get<double>(), c->floor.minimum_m);

    const std::string text = inspect(args, &code);
    ASSERT_EQ(code, 0);
    EXPECT_NE(text.find(fmt::format("\n  frames: {} declared", c->declared_frames)), std::string::npos) << text;
    EXPECT_NE(text.find(fmt::format("\n  frame rate: {:.6g} fps (", c->clip.motion.fps())), std::string::npos)
        << text;
    EXPECT_NE(text.find(fmt::format("), duration {:.3f} s\n", c->clip.motion.duration_s())), std::string::npos)
        << text;
    EXPECT_NE(text.find(fmt::format("\n  floor: {:.4f} m (lowest foot point {:.4f} m)\n", c->floor.height_m,
                                    c->floor.minimum_m)),
              std::string::npos)
        << text;
  }
}

// A file load_clip refuses at its range check (a unit that puts the body beyond 1e6 m),
// inspect refuses with load_clip's message.
TEST(Inspect, RefusesWhatLoadClipRefusesWithItsMessage) {
  FOOTFALL_REQUIRE_EXE();
  const std::string path = (test::source_dir() / "data/cmu-bvh/16_05.bvh").string();
  for (const char* unit : {"1e300", "1e-300"}) {
    SCOPED_TRACE(unit);
    pipeline::LoadOptions options;
    options.normalise.unit_m = std::stod(unit);
    auto c = pipeline::load_clip(path, options);
    ASSERT_FALSE(c.ok());
    int code = -1;
    const std::string out = inspect("--unit-m " + std::string(unit) + " '" + path + "'", &code);
    EXPECT_EQ(code, 1);
    EXPECT_EQ(out, core::format_error(c.error()) + "\n");
  }
}

}  // namespace
}  // namespace footfall
