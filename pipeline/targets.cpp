#include "pipeline/targets.h"

#include <filesystem>
#include <set>

#include "core/ascii.h"
#include "core/clip_stats.h"
#include "pipeline/retarget_clip.h"

namespace footfall::pipeline {

namespace fs = std::filesystem;

std::vector<ResolvedTarget> resolve_targets(const RunConfig& cfg, std::vector<ConfigError>* errors) {
  std::vector<ResolvedTarget> out;
  std::set<std::string> names;
  const auto& targets = cfg.retarget.targets;
  for (size_t i = 0; i < targets.size(); ++i) {
    const TargetConfig& t = targets[i];
    const std::string key = "retarget.targets[" + std::to_string(i) + "]";
    auto mark = [&](const std::string& k) {
      auto it = cfg.source.key_marks.find(k);
      return it == cfg.source.key_marks.end() ? SourceMark{} : it->second;
    };
    auto fail = [&](const std::string& k, const std::string& message) {
      const SourceMark m = mark(k);
      errors->push_back({k, m.line, m.column, message});
    };
    const std::string name = target_name(t, i);
    switch (t.kind) {
      case TargetKind::Preset: {
        auto p = core::proportion_preset(t.preset);
        if (!p.ok()) {
          fail(key + ".preset", p.error().message);
          continue;
        }
        ResolvedTarget r;
        r.name = name;
        r.spec = "preset " + t.preset + ": " + core::format_proportion_spec(*p);
        r.proportions = std::move(*p);
        r.proportions->name = name;
        out.push_back(std::move(r));
        break;
      }
      case TargetKind::Segments: {
        ResolvedTarget r;
        r.name = name;
        r.proportions = t.segments;
        r.proportions->name = name;
        r.spec = core::format_proportion_spec(t.segments);
        out.push_back(std::move(r));
        break;
      }
      case TargetKind::Sample: {
        auto bodies = core::sample_bodies(t.sample, name);
        if (!bodies.ok()) {
          fail(key + ".sample", bodies.error().message);
          continue;
        }
        for (size_t k = 0; k < bodies->size(); ++k) {
          ResolvedTarget r;
          r.name = (*bodies)[k].name;
          r.spec = "sample seed=" + std::to_string(t.sample.seed) + " index=" + std::to_string(k) + ": " +
                   core::format_proportion_spec((*bodies)[k]);
          r.proportions = std::move((*bodies)[k]);
          out.push_back(std::move(r));
        }
        break;
      }
      case TargetKind::File: {
        const std::string ext = core::ascii_lowercase(fs::path(t.file).extension().string());
        if (ext != ".bvh" && ext != ".asf") {
          fail(key + ".file", "target skeleton files must be .bvh or .asf: " + t.file);
          continue;
        }
        LoadOptions options;
        options.normalise.unit_m = t.file_unit_m;
        options.joint_map = t.file_joint_map;
        options.trim_frames = 0;
        auto file = read_target_skeleton(t.file, options);
        if (!file.ok()) {
          fail(key + ".file", core::format_error(file.error()));
          continue;
        }
        ResolvedTarget r;
        r.name = name;
        r.spec = "file " + fs::path(t.file).filename().string() + " sha256=" + file->sha256;
        r.skeleton = std::move(file->skeleton);
        r.legs = file->legs;
        out.push_back(std::move(r));
        break;
      }
    }
  }
  for (const ResolvedTarget& r : out) {
    if (!names.insert(r.name).second) {
      errors->push_back({"retarget.targets", 0, 0, "two targets share the name '" + r.name + "'; give one a `name`"});
    }
  }
  return out;
}

std::vector<Variant> resolve_variants(const RetargetConfig& r) {
  std::vector<Variant> out;
  for (core::RetargetMethod m : r.methods) {
    if (core::solves_legs(m)) {
      for (core::GroundMatch g : r.ground_match) {
        out.push_back({m, g, core::method_label(m, g)});
      }
    } else {
      out.push_back({m, core::GroundMatch::Robust, core::method_label(m, std::nullopt)});
    }
  }
  return out;
}

}  // namespace footfall::pipeline
