// footfall inspect FILE...: what a mocap file holds and how Footfall reads it.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/rotation.h"
#include "pipeline/load_clip.h"
#include "tools/footfall/command.h"

namespace footfall::cli {
namespace {

struct InspectArgs {
  std::vector<std::string> files;
  bool json = false;
  std::string skeleton;
  double unit_m = 0.0;
  std::string up;
  double fps = 0.0;
  int trim = -1;
  std::vector<std::string> map;
};

void print_tree(const core::Skeleton& s) {
  for (int j = 0; j < s.num_joints(); ++j) {
    const core::Joint& joint = s.joints[static_cast<size_t>(j)];
    std::string channels;
    for (core::ChannelType c : joint.channels) {
      channels += ' ';
      channels += core::channel_name(c);
    }
    std::cout << fmt::format("  {}{}{}{}\n", std::string(2 * static_cast<size_t>(s.depth(j)), ' '),
                             joint.end_site ? "(end) " : "", joint.name,
                             joint.channels.empty() ? "" : "  [" + channels.substr(1) + "]");
  }
}

const char* side_name(int side) { return side == 0 ? "left" : "right"; }

nlohmann::json to_json(const pipeline::LoadedClip& c, const std::string& path) {
  const core::Skeleton& s = c.clip.skeleton;
  nlohmann::json j;
  j["file"] = path;
  j["sha256"] = c.sha256;
  nlohmann::json joints = nlohmann::json::array();
  for (const core::Joint& joint : s.joints) {
    nlohmann::json jj;
    jj["name"] = joint.name;
    jj["parent"] = joint.parent;
    jj["end_site"] = joint.end_site;
    std::vector<std::string> ch;
    for (core::ChannelType t : joint.channels) ch.emplace_back(core::channel_name(t));
    jj["channels"] = ch;
    jj["offset_m"] = {joint.offset.x(), joint.offset.y(), joint.offset.z()};
    joints.push_back(jj);
  }
  j["joints"] = joints;
  j["declared_frames"] = c.declared_frames;
  j["converter_frames"] = {{"count", c.converter.count},
                           {"from_options", c.trim_from_options},
                           {"reasons", c.converter.reasons}};
  j["frames"] = c.clip.motion.num_frames;
  j["frame_rate"] = {{"fps", c.clip.motion.fps()},
                     {"declared_fps", c.clip.info.declared_frame_time_s > 0 ? 1.0 / c.clip.info.declared_frame_time_s : 0.0},
                     {"source", core::frame_rate_source_name(c.frame_rate.source)},
                     {"reason", c.frame_rate.reason}};
  j["duration_s"] = c.clip.motion.duration_s();
  j["units"] = {{"metres_per_unit", c.normalise.unit.unit_m},
                {"name", c.normalise.unit.unit_name},
                {"source", core::value_source_name(c.normalise.unit.source)},
                {"plausible", c.normalise.unit.plausible}};
  j["up_axis"] = {{"axis", core::up_axis_name(c.normalise.up.axis)},
                  {"source", core::value_source_name(c.normalise.up.source)},
                  {"agreement", c.normalise.up.agreement}};
  j["translation_convention"] =
      core::enum_name<core::TranslationConvention>(core::kTranslationConventionNames, c.clip.info.translation_convention);
  nlohmann::json legs;
  for (int side = 0; side < 2; ++side) {
    const core::LegChain& leg = c.legs.legs[static_cast<size_t>(side)];
    const core::LegLengths len = core::leg_lengths(s, leg);
    auto name = [&](int idx) { return idx >= 0 ? s.joints[static_cast<size_t>(idx)].name : std::string(); };
    legs[side_name(side)] = {{"hip", name(leg.hip)},       {"knee", name(leg.knee)},
                             {"ankle", name(leg.ankle)},   {"toe", name(leg.toe)},
                             {"toe_tip", name(leg.toe_tip)}, {"thigh_m", len.thigh},
                             {"shin_m", len.shin},         {"foot_m", len.foot}};
  }
  j["legs"] = legs;
  j["floor_height_m"] = c.floor.height_m;
  j["lowest_foot_point_m"] = c.floor.minimum_m;
  return j;
}

void print_text(const pipeline::LoadedClip& c, const std::string& path) {
  const core::Skeleton& s = c.clip.skeleton;
  std::cout << path << "\n";
  std::cout << fmt::format("  joints: {} ({} end sites), channels per frame: {}\n", s.num_animated_joints(),
                           s.num_joints() - s.num_animated_joints(), s.num_channels());
  print_tree(s);
  std::cout << fmt::format("  frames: {} declared", c.declared_frames);
  if (c.converter.count > 0) {
    std::cout << fmt::format(", {} converter frame{} trimmed ({}), {} of motion", c.converter.count,
                             c.converter.count == 1 ? "" : "s", c.trim_from_options ? "by option" : "detected",
                             c.clip.motion.num_frames);
  }
  std::cout << "\n";
  for (size_t k = 0; k < c.converter.reasons.size(); ++k) {
    std::cout << fmt::format("    frame {}: {}\n", k + 1, c.converter.reasons[k]);
  }
  const double declared_fps = c.clip.info.declared_frame_time_s > 0 ? 1.0 / c.clip.info.declared_frame_time_s : 0.0;
  std::cout << fmt::format("  frame rate: {:.6g} fps ({}", c.clip.motion.fps(),
                           core::frame_rate_source_name(c.frame_rate.source));
  if (c.frame_rate.source != core::FrameRateSource::Header) {
    std::cout << fmt::format("; header says {:.6g} fps: {}", declared_fps, c.frame_rate.reason);
  }
  std::cout << fmt::format("), duration {:.3f} s\n", c.clip.motion.duration_s());
  std::cout << fmt::format("  units: {} = {:.6g} m per unit ({}){}\n", c.normalise.unit.unit_name,
                           c.normalise.unit.unit_m, core::value_source_name(c.normalise.unit.source),
                           c.normalise.unit.plausible ? "" : "  WARNING: leg length implausible, override the unit");
  std::cout << fmt::format("  up axis: {} ({}, agreement {:.3f})\n", core::up_axis_name(c.normalise.up.axis),
                           core::value_source_name(c.normalise.up.source), c.normalise.up.agreement);
  std::cout << fmt::format("  translation channels: {} the OFFSET\n",
                           c.clip.info.translation_convention == core::TranslationConvention::ReplaceOffset
                               ? "replace"
                               : "add to");
  for (int side = 0; side < 2; ++side) {
    const core::LegChain& leg = c.legs.legs[static_cast<size_t>(side)];
    const core::LegLengths len = core::leg_lengths(s, leg);
    auto name = [&](int idx) { return idx >= 0 ? s.joints[static_cast<size_t>(idx)].name : std::string("-"); };
    std::cout << fmt::format("  {} leg: {} > {} > {} > {} > {}; thigh {:.3f} m, shin {:.3f} m, foot {:.3f} m\n",
                             side_name(side), name(leg.hip), name(leg.knee), name(leg.ankle), name(leg.toe),
                             name(leg.toe_tip), len.thigh, len.shin, len.foot);
  }
  std::cout << fmt::format("  floor: {:.4f} m (lowest foot point {:.4f} m)\n", c.floor.height_m, c.floor.minimum_m);
}

}  // namespace

static const Registrar kInspect{
    "inspect", "Describe mocap files: joint tree, frames, frame rate, units, up axis, legs, floor",
    [](CLI::App& sub) -> RunFn {
      auto args = std::make_shared<InspectArgs>();
      sub.add_option("files", args->files, "BVH or AMC files")->required();
      sub.add_flag("--json", args->json, "Print one JSON document (an array, one object per file)");
      sub.add_option("--skeleton", args->skeleton, "ASF skeleton for AMC files (default: CMU layout)");
      sub.add_option("--unit-m", args->unit_m, "Metres per file length unit (overrides detection)");
      sub.add_option("--up", args->up, "Up axis of the files: y, z, -y, -z, x, -x (overrides detection)");
      sub.add_option("--fps", args->fps, "Frame rate (overrides the header)");
      sub.add_option("--trim", args->trim, "Leading converter frames to trim (overrides detection)");
      sub.add_option("--map", args->map, "Leg joint override ROLE=JOINT, e.g. left.hip=LeftUpLeg");
      return [args]() -> int {
        pipeline::LoadOptions options;
        options.skeleton_path = args->skeleton;
        if (args->unit_m > 0) options.normalise.unit_m = args->unit_m;
        if (!args->up.empty()) {
          const auto axis = core::parse_enum<core::UpAxis>(core::kUpAxisNames, args->up);
          if (!axis) {
            std::cerr << "footfall inspect: --up must be one of "
                      << core::enum_names_text<core::UpAxis>(core::kUpAxisNames) << "\n";
            return 2;
          }
          options.normalise.up_axis = *axis;
        }
        if (args->fps > 0) options.fps = args->fps;
        if (args->trim >= 0) options.trim_frames = args->trim;
        for (const std::string& m : args->map) {
          const size_t eq = m.find('=');
          if (eq == std::string::npos) {
            std::cerr << "footfall inspect: --map takes ROLE=JOINT, got '" << m << "'\n";
            return 2;
          }
          options.joint_map[m.substr(0, eq)] = m.substr(eq + 1);
        }
        int failures = 0;
        nlohmann::json all = nlohmann::json::array();
        for (const std::string& file : args->files) {
          auto loaded = pipeline::load_clip_report(file, options, /*with_sha256=*/args->json);
          if (!loaded.ok()) {
            ++failures;
            std::cerr << core::format_error(loaded.error()) << "\n";
            if (args->json) all.push_back({{"file", file}, {"error", core::format_error(loaded.error())}});
            continue;
          }
          if (args->json) {
            all.push_back(to_json(*loaded, file));
          } else {
            print_text(*loaded, file);
          }
        }
        if (args->json) std::cout << all.dump(2) << "\n";
        return failures == 0 ? 0 : 1;
      };
    }};

}  // namespace footfall::cli
