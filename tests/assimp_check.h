// What assimp (the third-party reader used to check Footfall's BVH output) sees in a file.
//
// `assimp info` prints "Nodes: N" (joints and end sites) and "Animation Channels: N"
// (animated joints) but no frame count; `assimp dump` writes ASSXML, whose
// <PositionKeyList num="N"> and <RotationKeyList num="N"> hold one key per frame.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "tests/test_support.h"

namespace footfall::test {

inline bool have_assimp() { return std::system("command -v assimp >/dev/null 2>&1") == 0; }

struct AssimpCounts {
  int nodes = -1;               // joints and end sites
  int animation_channels = -1;  // animated joints
  int position_keys = -1;       // frames, from the first channel
  int rotation_keys = -1;
  std::string info;             // `assimp info` output, for failure messages
};

// Counts for bvh_path; the ASSXML dump goes next to scratch_stem (scratch_stem + ".assxml").
// -1 marks a figure assimp did not print.
inline AssimpCounts assimp_counts(const std::filesystem::path& bvh_path, const std::filesystem::path& scratch_stem) {
  auto first = [](const std::string& text, const char* pattern) {
    std::smatch m;
    return std::regex_search(text, m, std::regex(pattern)) ? std::stoi(m[1].str()) : -1;
  };
  AssimpCounts c;
  c.info = run_command("assimp info '" + bvh_path.string() + "' 2>&1");
  c.nodes = first(c.info, R"(Nodes:\s+(\d+))");
  c.animation_channels = first(c.info, R"(Animation Channels:\s+(\d+))");
  const std::string xml = scratch_stem.string() + ".assxml";
  run_command("assimp dump '" + bvh_path.string() + "' '" + xml + "' 2>&1");
  std::ifstream in(xml, std::ios::binary);
  const std::string dump((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  c.position_keys = first(dump, R"(<PositionKeyList num=\"(\d+)\")");
  c.rotation_keys = first(dump, R"(<RotationKeyList num=\"(\d+)\")");
  return c;
}

}  // namespace footfall::test
