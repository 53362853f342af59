// One validation, one message: every command that reads a motion file (run, retarget,
// stats, inspect) refuses the same bad file with the same path:line:col error and a
// non-zero exit, because they all load through pipeline::load_clip.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace footfall {
namespace {

namespace fs = std::filesystem;

std::string footfall_exe() {
  const char* exe = std::getenv("FOOTFALL_EXE");
  return exe ? exe : "";
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

Outcome footfall(const std::string& args) {
  Outcome o;
  o.output = test::run_command(footfall_exe() + " " + args + " 2>&1", &o.code);
  return o;
}

// The first line of output that is an error about path.
std::string error_line_about(const std::string& output, const fs::path& path) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(path.string() + ":", 0) == 0 && line.find(": error: ") != std::string::npos) return line;
  }
  return "";
}

struct BadFile {
  const char* name;      // test name
  const char* fixture;   // under tests/data
  const char* location;  // ":line:col" the error must point at
};

void PrintTo(const BadFile& bad, std::ostream* os) { *os << bad.fixture; }

// A file a user could hand to every command: a full CMU skeleton, so without the bad value
// each command would succeed.
const BadFile kBadFiles[] = {
    {"RootPosition1e300", "bvh/bad/value_range_root_1e300.bvh", ":194:1"},
    {"Rotation2e6", "bvh/bad/value_range_motion_2e6.bvh", ":190:68"},
    {"Offset2e6", "bvh/bad/value_range_offset_2e6.bvh", ":16:20"},
    {"OffsetNaN", "bvh/bad/non_finite_offset_nan.bvh", ":45:21"},
    {"ZeroFrames", "bvh/bad/empty_zero_frames.bvh", ":186:9"},
    {"AmcRoot1e300", "asf_amc/02_root_1e300.amc", ":185:6"},
};

class EveryCommand : public ::testing::TestWithParam<BadFile> {};

TEST_P(EveryCommand, RefusesTheFileWithTheSameMessage) {
  if (footfall_exe().empty()) GTEST_SKIP() << "FOOTFALL_EXE is not set (run via ctest)";
  const BadFile& bad = GetParam();
  const fs::path dir = test::temp_dir(std::string("refuse-") + bad.name);
  const fs::path corpus = dir / "corpus";
  fs::create_directories(corpus);
  const fs::path file = corpus / fs::path(bad.fixture).filename();
  fs::copy_file(test::source_dir() / "tests" / "data" / bad.fixture, file);
  // An AMC finds its skeleton by the CMU layout: 02_root_1e300.amc -> 02.asf.
  fs::copy_file(test::source_dir() / "data" / "cmu-asf-amc" / "02.asf", corpus / "02.asf");
  std::ofstream(dir / "run.yaml") << "version: 1\n"
                                     "inputs: {roots: [corpus]}\n"
                                     "retarget: {targets: [{preset: uniform-60}], methods: [limb-vector]}\n"
                                     "outputs: {dir: out}\n";

  struct Command {
    const char* name;
    std::string args;
  };
  const fs::path retargeted = dir / "retargeted.bvh";
  const std::vector<Command> commands = {
      {"run", "run " + quoted(dir / "run.yaml")},
      {"retarget", "retarget " + quoted(file) + " --target uniform-60 -o " + quoted(retargeted)},
      {"stats", "stats " + quoted(file)},
      {"stats --json", "stats --json " + quoted(file)},
      {"inspect", "inspect " + quoted(file)},
      {"inspect --json", "inspect --json " + quoted(file)},
  };
  const std::regex located("^" + std::regex_replace(file.string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                           ":[0-9]+:[0-9]+: error: .+ \\[[a-z_.]+\\]$");
  std::string first;
  for (const Command& c : commands) {
    SCOPED_TRACE(c.name);
    const Outcome o = footfall(c.args);
    EXPECT_EQ(o.code, 1) << o.output;
    const std::string line = error_line_about(o.output, file);
    ASSERT_FALSE(line.empty()) << o.output;
    EXPECT_TRUE(std::regex_match(line, located)) << line;
    EXPECT_EQ(line.rfind(file.string() + bad.location + ": error: ", 0), 0u) << line;
    if (first.empty()) first = line;
    EXPECT_EQ(line, first) << "commands disagree";
    // Nothing was measured from the file, so nothing infinite was printed.
    EXPECT_EQ(o.output.find(" inf "), std::string::npos) << o.output;
    EXPECT_EQ(o.output.find("nan mm"), std::string::npos) << o.output;
  }
  EXPECT_FALSE(fs::exists(retargeted)) << "retarget wrote a file it refused";
  EXPECT_FALSE(fs::exists(dir / "out" / file.stem())) << "run left outputs for a refused file";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BadFiles, EveryCommand, ::testing::ValuesIn(kBadFiles),
                         [](const ::testing::TestParamInfo<BadFile>& param_info) { return std::string(param_info.param.name); });

// A unit that scales sound numbers beyond any capture: here an ASF whose `:units length`
// makes one unit 2.5e288 m. Every command refuses the clip with the same message, naming
// the file and the unit, instead of printing infinities.
TEST(EveryCommand, RefusesAUnitThatMakesTheClipAbsurd) {
  if (footfall_exe().empty()) GTEST_SKIP() << "FOOTFALL_EXE is not set (run via ctest)";
  const fs::path dir = test::temp_dir("refuse-unit");
  const fs::path corpus = dir / "corpus";
  fs::create_directories(corpus);
  std::ifstream asf_in(test::source_dir() / "data" / "cmu-asf-amc" / "02.asf", std::ios::binary);
  std::string asf((std::istreambuf_iterator<char>(asf_in)), std::istreambuf_iterator<char>());
  const std::string unit = "length 0.45";
  ASSERT_NE(asf.find(unit), std::string::npos);
  asf.replace(asf.find(unit), unit.size(), "length 1e-290");
  std::ofstream(corpus / "02.asf", std::ios::binary) << asf;
  const fs::path file = corpus / "02_03.amc";
  fs::copy_file(test::source_dir() / "data" / "cmu-asf-amc" / "02_03.amc", file);
  std::ofstream(dir / "run.yaml") << "version: 1\n"
                                     "inputs: {roots: [corpus]}\n"
                                     "retarget: {targets: [{preset: uniform-60}], methods: [limb-vector]}\n"
                                     "outputs: {dir: out}\n";
  std::string first;
  for (const std::string& args :
       {"run " + quoted(dir / "run.yaml"), "retarget " + quoted(file) + " --target uniform-60 -o " +
                                              quoted(dir / "retargeted.bvh"),
        "stats " + quoted(file), "inspect " + quoted(file)}) {
    SCOPED_TRACE(args);
    const Outcome o = footfall(args);
    EXPECT_EQ(o.code, 1) << o.output;
    const std::string line = error_line_about(o.output, file);
    ASSERT_FALSE(line.empty()) << o.output;
    EXPECT_NE(line.find("2.54e+288 m per file unit (file)"), std::string::npos) << line;
    EXPECT_NE(line.find("[value_range]"), std::string::npos) << line;
    if (first.empty()) first = line;
    EXPECT_EQ(line, first) << "commands disagree";
    EXPECT_EQ(o.output.find("inf"), std::string::npos) << o.output;
  }
  EXPECT_FALSE(fs::exists(dir / "retargeted.bvh"));
  EXPECT_FALSE(fs::exists(dir / "out" / "02_03")) << "run left outputs for a refused file";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace footfall
