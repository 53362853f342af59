// The config schema's outputs, run and limits sections, as tables of {key, parser, emitter}
// (pipeline/config_reader.h); the top level (config_schema.cpp) reads them through
// outputs_fields(), run_fields() and limits_fields().
#include <cstdint>
#include <span>
#include <string>

#include <yaml-cpp/yaml.h>

#include "pipeline/artefacts.h"
#include "pipeline/config.h"
#include "pipeline/config_reader.h"

namespace footfall::pipeline::config_detail {
namespace {

constexpr Field<OutputsConfig> kExrFields[] = {
    {"pixel_type",
     [](Reader& r, const Entry& e, const std::string& p, OutputsConfig& o) {
       if (auto v = r.enumeration<io::ExrPixelType>(e.value, e.key_node, p, io::kExrPixelTypeNames)) o.exr_pixel_type = *v;
     },
     [](YAML::Emitter& out, const OutputsConfig& o, const EmitOptions&) {
       out << std::string(core::enum_name<io::ExrPixelType>(io::kExrPixelTypeNames, o.exr_pixel_type));
     }},
    {"compression",
     [](Reader& r, const Entry& e, const std::string& p, OutputsConfig& o) {
       if (auto v = r.enumeration<io::ExrCompression>(e.value, e.key_node, p, io::kExrCompressionNames)) o.exr_compression = *v;
     },
     [](YAML::Emitter& out, const OutputsConfig& o, const EmitOptions&) {
       out << std::string(core::enum_name<io::ExrCompression>(io::kExrCompressionNames, o.exr_compression));
     }},
    {"tensor_layout",
     [](Reader& r, const Entry& e, const std::string& p, OutputsConfig& o) {
       if (auto v = r.enumeration<io::TensorLayout>(e.value, e.key_node, p, io::kTensorLayoutNames)) o.tensor_layout = *v;
     },
     [](YAML::Emitter& out, const OutputsConfig& o, const EmitOptions&) {
       out << std::string(core::enum_name<io::TensorLayout>(io::kTensorLayoutNames, o.tensor_layout));
     }},
};
static_assert(complete(kExrFields));

// outputs.humanml3d. joint_map: auto, a preset of core::kHumanMl3dJointMapPresets, or a
// mapping of all 22 SMPL joint names to a joint or a list of two (their midpoint).
void parse_humanml3d_joint_map(Reader& r, const Entry& e, const std::string& p, HumanMl3dConfig& h) {
  if (e.value.IsMap()) {
    auto entries = r.mapping(e.value, p, core::kHumanMl3dJointNames, e.key_node);
    if (!entries) return;
    core::HumanMl3dJointMap map;
    bool ok = true;
    for (const Entry& j : *entries) {
      const std::string jp = Reader::join_path(p, j.key);
      const auto at = static_cast<std::size_t>(
          std::find(core::kHumanMl3dJointNames.begin(), core::kHumanMl3dJointNames.end(), j.key) -
          core::kHumanMl3dJointNames.begin());
      if (j.value.IsSequence() && j.value.size() == 2 && j.value[0].IsScalar() && j.value[1].IsScalar() &&
          !j.value[0].Scalar().empty() && !j.value[1].Scalar().empty()) {
        map[at] = {j.value[0].Scalar(), j.value[1].Scalar()};
      } else if (j.value.IsScalar() && !j.value.Scalar().empty()) {
        map[at] = {j.value.Scalar(), ""};
      } else {
        r.error(jp, j.value, "expected a joint name, or a list of two joint names (their midpoint), found " +
                                 Reader::kind_of(j.value), j.key_node);
        ok = false;
      }
    }
    std::vector<std::string_view> missing;
    for (std::size_t i = 0; i < map.size(); ++i)
      if (map[i].joint.empty() && !has(*entries, core::kHumanMl3dJointNames[i])) missing.push_back(core::kHumanMl3dJointNames[i]);
    if (!missing.empty()) {
      r.error(p, e.value, "a joint map names all 22 SMPL joints; missing " + join(missing), e.key_node);
      ok = false;
    }
    if (ok) h.joint_map = std::move(map);
    return;
  }
  auto s = r.string(e, p);
  if (!s) return;
  if (*s == "auto" || core::humanml3d_joint_map_preset(*s)) {
    h.joint_map_preset = *s;
    h.joint_map.reset();
    return;
  }
  std::vector<std::string_view> names{"auto"};
  for (const core::HumanMl3dJointMapPreset& preset : core::kHumanMl3dJointMapPresets) names.push_back(preset.name);
  std::string msg = "unknown joint map '" + *s + "'; expected " + join(names) + ", or a mapping of the 22 SMPL joints";
  const auto guess = closest(*s, names);
  if (!guess.empty()) msg += " (did you mean '" + std::string(guess) + "'?)";
  r.error(p, e.value, std::move(msg), e.key_node);
}

void emit_humanml3d_joint_map(YAML::Emitter& out, const HumanMl3dConfig& h, const EmitOptions&) {
  if (!h.joint_map) {
    out << h.joint_map_preset;
    return;
  }
  out << YAML::Flow << YAML::BeginMap;
  for (std::size_t i = 0; i < h.joint_map->size(); ++i) {
    const core::HumanMl3dJointPoint& j = (*h.joint_map)[i];
    out << YAML::Key << std::string(core::kHumanMl3dJointNames[i]) << YAML::Value;
    if (j.midpoint_with.empty()) {
      out << YAML::DoubleQuoted << j.joint;
    } else {
      out << YAML::Flow << YAML::BeginSeq << YAML::DoubleQuoted << j.joint << YAML::DoubleQuoted << j.midpoint_with
          << YAML::EndSeq;
    }
  }
  out << YAML::EndMap;
}

template <double HumanMl3dConfig::*M>
constexpr Field<HumanMl3dConfig> fraction_field(std::string_view name) {
  return {name,
          [](Reader& r, const Entry& e, const std::string& p, HumanMl3dConfig& h) {
            if (auto v = r.number(e, p, 0.0, 1.0)) h.*M = *v;
          },
          [](YAML::Emitter& out, const HumanMl3dConfig& h, const EmitOptions&) { emit_num(out, h.*M); }};
}

constexpr Field<HumanMl3dConfig> kHumanMl3dFields[] = {
    {"joint_map", parse_humanml3d_joint_map, emit_humanml3d_joint_map},
    {"proportions",
     [](Reader& r, const Entry& e, const std::string& p, HumanMl3dConfig& h) {
       if (auto v = r.enumeration<HumanMl3dProportions>(e.value, e.key_node, p, kHumanMl3dProportionsNames)) {
         h.proportions = *v;
       }
     },
     [](YAML::Emitter& out, const HumanMl3dConfig& h, const EmitOptions&) {
       out << std::string(core::enum_name<HumanMl3dProportions>(kHumanMl3dProportionsNames, h.proportions));
     }},
    {"skeleton",
     [](Reader& r, const Entry& e, const std::string& p, HumanMl3dConfig& h) {
       if (r.plain_scalar(e.value) && e.value.Scalar() == "none") {
         h.skeleton.clear();
         return;
       }
       auto s = r.string(e, p);
       if (!s) return;
       if (!Reader::has_extension(*s, ".bvh") && !Reader::has_extension(*s, ".asf") && !Reader::has_extension(*s, ".npy")) {
         r.error(p, e.value, "the uniform skeleton must be a .bvh or .asf skeleton or a .npy of joints, found '" + *s + "'",
                 e.key_node);
       } else {
         h.skeleton = r.resolve(*s);
       }
     },
     [](YAML::Emitter& out, const HumanMl3dConfig& h, const EmitOptions&) {
       if (h.skeleton.empty()) out << "none";
       else emit_str(out, h.skeleton);
     }},
    {"split_seed",
     [](Reader& r, const Entry& e, const std::string& p, HumanMl3dConfig& h) {
       if (auto v = r.integer(e, p, 0, std::numeric_limits<std::int64_t>::max())) h.split_seed = static_cast<std::uint64_t>(*v);
     },
     [](YAML::Emitter& out, const HumanMl3dConfig& h, const EmitOptions&) { out << std::to_string(h.split_seed); }},
    fraction_field<&HumanMl3dConfig::val_fraction>("val_fraction"),
    fraction_field<&HumanMl3dConfig::test_fraction>("test_fraction"),
};
static_assert(complete(kHumanMl3dFields));

void parse_humanml3d(Reader& r, const Entry& e, const std::string& p, OutputsConfig& o) {
  auto entries = read_fields<HumanMl3dConfig>(r, e.value, p, kHumanMl3dFields, o.humanml3d, e.key_node);
  if (!entries) return;
  const HumanMl3dConfig& h = o.humanml3d;
  const auto skeleton = std::find_if(entries->begin(), entries->end(), [](const Entry& x) { return x.key == "skeleton"; });
  const bool unset = skeleton == entries->end() || (skeleton->value.IsScalar() && skeleton->value.Scalar() == "none");
  if (h.proportions == HumanMl3dProportions::Uniform && unset) {
    r.error(Reader::join_path(p, "skeleton"), e.value, "proportions: uniform needs the skeleton to put every clip on",
            e.key_node);
  }
  if (h.proportions != HumanMl3dProportions::Uniform && !h.skeleton.empty()) {
    r.error(Reader::join_path(p, "skeleton"), e.value, "the skeleton applies only with proportions: uniform", e.key_node);
  }
  if (h.val_fraction + h.test_fraction > 1.0) {
    r.error(Reader::join_path(p, "test_fraction"), e.value,
            "val_fraction + test_fraction must be at most 1, found " + num(h.val_fraction + h.test_fraction), e.key_node);
  }
}

constexpr Field<OutputsConfig> kOutputsFields[] = {
    {"dir",
     [](Reader& r, const Entry& e, const std::string& p, OutputsConfig& o) {
       if (auto s = r.string(e, p)) o.dir = r.resolve(*s);
     },
     [](YAML::Emitter& out, const OutputsConfig& o, const EmitOptions&) { emit_str(out, o.dir); },
     [](const OutputsConfig&, const EmitOptions& opt) { return opt.with_paths; }},
    {"artefacts",
     [](Reader& r, const Entry& e, const std::string& p, OutputsConfig& o) {
       if (auto a = r.name_list(e, p, artefact_names())) o.artefacts = std::move(*a);
     },
     [](YAML::Emitter& out, const OutputsConfig& o, const EmitOptions&) {
       out << YAML::Flow << YAML::BeginSeq;
       for (const std::string& a : o.artefacts) out << a;
       out << YAML::EndSeq;
     }},
    {"layout",
     [](Reader& r, const Entry& e, const std::string& p, OutputsConfig& o) {
       if (auto v = r.enumeration<OutputLayout>(e.value, e.key_node, p, kOutputLayoutNames)) o.layout = *v;
     },
     [](YAML::Emitter& out, const OutputsConfig& o, const EmitOptions&) {
       out << std::string(core::enum_name<OutputLayout>(kOutputLayoutNames, o.layout));
     }},
    {"exr",
     [](Reader& r, const Entry& e, const std::string& p, OutputsConfig& o) {
       read_fields<OutputsConfig>(r, e.value, p, kExrFields, o, e.key_node);
     },
     [](YAML::Emitter& out, const OutputsConfig& o, const EmitOptions& opt) {
       emit_fields<OutputsConfig>(out, kExrFields, o, opt);
     },
     nullptr,
     [](const std::string& p, std::vector<std::string>& out) { list_fields<OutputsConfig>(kExrFields, p, out); }},
    // Written when the artefact is listed or a setting differs from its default, so that
    // configs without it keep their canonical YAML and fingerprint.
    {"humanml3d", parse_humanml3d,
     [](YAML::Emitter& out, const OutputsConfig& o, const EmitOptions& opt) {
       emit_fields<HumanMl3dConfig>(out, kHumanMl3dFields, o.humanml3d, opt);
     },
     [](const OutputsConfig& o, const EmitOptions&) {
       return o.humanml3d != HumanMl3dConfig{} ||
              std::find(o.artefacts.begin(), o.artefacts.end(), "humanml3d") != o.artefacts.end();
     },
     [](const std::string& p, std::vector<std::string>& out) { list_fields<HumanMl3dConfig>(kHumanMl3dFields, p, out); }},
};
static_assert(complete(kOutputsFields));

template <int RunOptions::*M, std::int64_t Min, std::int64_t Max>
constexpr Field<RunOptions> run_int(std::string_view name) {
  return {name,
          [](Reader& r, const Entry& e, const std::string& p, RunOptions& o) {
            if (auto v = r.integer(e, p, Min, Max)) o.*M = static_cast<int>(*v);
          },
          [](YAML::Emitter& out, const RunOptions& o, const EmitOptions&) { out << std::to_string(o.*M); }};
}

template <bool RunOptions::*M>
constexpr Field<RunOptions> run_flag(std::string_view name) {
  return {name,
          [](Reader& r, const Entry& e, const std::string& p, RunOptions& o) {
            if (auto b = r.boolean(e, p)) o.*M = *b;
          },
          [](YAML::Emitter& out, const RunOptions& o, const EmitOptions&) { emit_bool(out, o.*M); }};
}

constexpr Field<RunOptions> kRunFields[] = {
    run_int<&RunOptions::threads, 0, 1024>("threads"),
    run_int<&RunOptions::max_clips_in_flight, 1, 4096>("max_clips_in_flight"),
    run_flag<&RunOptions::fail_fast>("fail_fast"),
    run_flag<&RunOptions::incremental>("incremental"),
};
static_assert(complete(kRunFields));

constexpr Field<LimitsConfig> kLimitsFields[] = {
    {"frames_per_clip",
     [](Reader& r, const Entry& e, const std::string& p, LimitsConfig& o) {
       if (auto v = r.integer(e, p, 0, std::int64_t{1} << 40)) o.frames_per_clip = *v;
     },
     [](YAML::Emitter& out, const LimitsConfig& o, const EmitOptions&) { out << std::to_string(o.frames_per_clip); }},
    {"seconds_per_clip",
     [](Reader& r, const Entry& e, const std::string& p, LimitsConfig& o) {
       if (auto v = r.number(e, p, 0.0, 1e9)) o.seconds_per_clip = *v;
     },
     [](YAML::Emitter& out, const LimitsConfig& o, const EmitOptions&) { out << num(o.seconds_per_clip); }},
};
static_assert(complete(kLimitsFields));
}  // namespace

std::span<const Field<OutputsConfig>> outputs_fields() { return kOutputsFields; }
std::span<const Field<RunOptions>> run_fields() { return kRunFields; }
std::span<const Field<LimitsConfig>> limits_fields() { return kLimitsFields; }

}  // namespace footfall::pipeline::config_detail
