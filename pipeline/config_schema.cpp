// The config schema's retarget and metrics sections and the top level, as
// tables of {key, parser, emitter} (pipeline/config_reader.h); validation, canonical YAML
// and the key list all read these tables.
#include <algorithm>
#include <cassert>
#include <exception>
#include <filesystem>
#include <limits>
#include <span>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "core/proportions.h"
#include "pipeline/artefacts.h"
#include "pipeline/config.h"
#include "pipeline/config_reader.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;
using namespace config_detail;

// ---------------------------------------------------------------------------------------
// Segments: the target-spec language of core/proportions.h as a mapping. A value is a
// factor (0.6), a length (0.195m, {length_m: L}), {factor: F}, or for uniform leg-ratio.

constexpr std::string_view kSegmentValueForms[] = {"factor", "length_m"};

template <core::Segment S>
void parse_segment(Reader& r, const Entry& e, const std::string& path, core::BodyProportions& p) {
  core::SegmentValue value;
  const YAML::Node* at = &e.value;
  Entry form = e;
  if (e.value.IsMap()) {
    auto forms = r.mapping(e.value, path, kSegmentValueForms, e.key_node);
    if (!forms) return;
    if (forms->size() != 1) {
      r.error(path, e.value, "give either factor or length_m, found " + std::string(forms->empty() ? "neither" : "both"),
              e.key_node);
      return;
    }
    form = forms->front();
    auto v = r.number(form, Reader::join_path(path, form.key), 0.0, std::numeric_limits<double>::max(), true);
    if (!v) return;
    value = {form.key == "factor" ? core::SegmentValue::Kind::Factor : core::SegmentValue::Kind::LengthM, *v};
    at = &form.value;
  } else if (!r.plain_scalar(e.value)) {
    r.error(path, e.value, "expected a factor (0.6) or a length (0.195m), found " + Reader::kind_of(e.value), e.key_node);
    return;
  } else {
    auto parsed = core::parse_segment_value(S, e.value.Scalar());
    if (!parsed.ok()) {
      r.error(path, e.value, parsed.error().message, e.key_node);
      return;
    }
    value = *parsed;
  }
  if (auto st = core::set_segment_value(S, value, &p); !st.ok()) r.error(path, *at, st.error().message, e.key_node);
}

template <core::Segment S>
void emit_segment(YAML::Emitter& out, const core::BodyProportions& p, const EmitOptions&) {
  const auto i = static_cast<std::size_t>(S);
  if (S == core::Segment::Uniform && p.uniform_from_leg_ratio) out << "leg-ratio";
  else if (p.length_m[i]) out << num(*p.length_m[i]) + "m";
  else emit_num(out, p.factor[i].value_or(1.0));
}

template <core::Segment S>
bool segment_given(const core::BodyProportions& p, const EmitOptions&) {
  const auto i = static_cast<std::size_t>(S);
  return p.length_m[i] || p.factor[i] || (S == core::Segment::Uniform && p.uniform_from_leg_ratio);
}

template <core::Segment S>
constexpr Field<core::BodyProportions> segment_field() {
  return {core::kSegmentNames[static_cast<std::size_t>(S)], parse_segment<S>, emit_segment<S>, segment_given<S>};
}

constexpr Field<core::BodyProportions> kSegmentFields[] = {
    segment_field<core::Segment::Uniform>(),   segment_field<core::Segment::Thigh>(),
    segment_field<core::Segment::Shin>(),      segment_field<core::Segment::Foot>(),
    segment_field<core::Segment::Toe>(),       segment_field<core::Segment::PelvisWidth>(),
    segment_field<core::Segment::Spine>(),     segment_field<core::Segment::NeckHead>(),
    segment_field<core::Segment::UpperArm>(),  segment_field<core::Segment::Forearm>(),
    segment_field<core::Segment::Hand>(),
};
static_assert(complete(kSegmentFields));
static_assert(std::size(kSegmentFields) == core::kSegmentCount);

// ---------------------------------------------------------------------------------------
// Sample specs: count, seed, core::kSampleSpecNumbers, symmetric.

template <std::size_t I>
constexpr Field<core::SampleSpec> sample_number_field() {
  return {core::kSampleSpecNumbers[I].name,
          [](Reader& r, const Entry& e, const std::string& p, core::SampleSpec& s) {
            if (auto v = r.number(e, p, core::kSampleSpecNumbers[I])) s.*core::kSampleSpecNumbers[I].member = *v;
          },
          [](YAML::Emitter& out, const core::SampleSpec& s, const EmitOptions&) {
            emit_num(out, s.*core::kSampleSpecNumbers[I].member);
          }};
}

constexpr Field<core::SampleSpec> kSampleFields[] = {
    {"count",
     [](Reader& r, const Entry& e, const std::string& p, core::SampleSpec& s) {
       if (auto v = r.integer(e, p, 1, core::kMaxSampleCount)) s.count = static_cast<int>(*v);
     },
     [](YAML::Emitter& out, const core::SampleSpec& s, const EmitOptions&) { out << std::to_string(s.count); }},
    {"seed",
     [](Reader& r, const Entry& e, const std::string& p, core::SampleSpec& s) {
       if (auto v = r.integer(e, p, 0, std::numeric_limits<std::int64_t>::max())) s.seed = static_cast<std::uint64_t>(*v);
     },
     [](YAML::Emitter& out, const core::SampleSpec& s, const EmitOptions&) { out << std::to_string(s.seed); }},
    sample_number_field<0>(), sample_number_field<1>(), sample_number_field<2>(),
    sample_number_field<3>(), sample_number_field<4>(),
    {"symmetric",
     [](Reader& r, const Entry& e, const std::string& p, core::SampleSpec& s) {
       if (auto b = r.boolean(e, p)) s.symmetric = *b;
     },
     [](YAML::Emitter& out, const core::SampleSpec& s, const EmitOptions&) { emit_bool(out, s.symmetric); }},
};
static_assert(complete(kSampleFields));
static_assert(std::size(core::kSampleSpecNumbers) == 5);

void parse_sample(Reader& r, const Entry& e, const std::string& path, core::SampleSpec& s) {
  auto entries = read_fields<core::SampleSpec>(r, e.value, path, kSampleFields, s, e.key_node);
  if (!entries) return;
  if (!has(*entries, "count")) {
    r.error(Reader::join_path(path, "count"), e.value, "missing required key 'count' (how many samples)", e.key_node);
  }
  if (s.uniform_min > s.uniform_max) {
    const auto it = std::find_if(entries->begin(), entries->end(), [](const Entry& x) { return x.key == "uniform_max"; });
    r.error(Reader::join_path(path, "uniform_max"), it != entries->end() ? it->value : e.value,
            "uniform_max must be at least uniform_min (" + num(s.uniform_min) + "), found " + num(s.uniform_max));
  }
}

// ---------------------------------------------------------------------------------------
// Targets

bool name_ok(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](unsigned char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' ||
           ch == '-';
  });
}

bool is_file(const TargetConfig& t, const EmitOptions&) { return t.kind == TargetKind::File; }

constexpr Field<TargetConfig> kTargetFields[] = {
    {"name",
     [](Reader& r, const Entry& e, const std::string& p, TargetConfig& t) {
       auto s = r.string(e, p);
       if (!s) return;
       if (!name_ok(*s) || *s == "." || *s == "..") {
         r.error(p, e.value, "target names may use only letters, digits, '.', '_' and '-', found '" + *s + "'", e.key_node);
       } else {
         t.name = *s;
       }
     },
     [](YAML::Emitter& out, const TargetConfig& t, const EmitOptions&) { emit_str(out, t.name); },
     [](const TargetConfig& t, const EmitOptions&) { return !t.name.empty(); }},
    {"file",
     [](Reader& r, const Entry& e, const std::string& p, TargetConfig& t) {
       t.kind = TargetKind::File;
       auto s = r.string(e, p);
       if (!s) return;
       if (!Reader::has_extension(*s, ".bvh") && !Reader::has_extension(*s, ".asf")) {
         r.error(p, e.value, "a target file must be a .bvh or .asf skeleton, found '" + *s + "'", e.key_node);
       } else {
         t.file = r.resolve(*s);
       }
     },
     [](YAML::Emitter& out, const TargetConfig& t, const EmitOptions&) { emit_str(out, t.file); }, is_file},
    {"units",
     [](Reader& r, const Entry& e, const std::string& p, TargetConfig& t) {
       if (r.is_auto(e.value)) t.file_unit_m.reset();
       else if (auto u = r.unit(e, p)) t.file_unit_m = *u;
     },
     [](YAML::Emitter& out, const TargetConfig& t, const EmitOptions&) { emit_opt(out, t.file_unit_m, "auto"); }, is_file},
    {"joint_map",
     [](Reader& r, const Entry& e, const std::string& p, TargetConfig& t) {
       if (auto m = r.joint_map(e, p)) t.file_joint_map = std::move(*m);
     },
     [](YAML::Emitter& out, const TargetConfig& t, const EmitOptions&) { emit_joint_map(out, t.file_joint_map); }, is_file,
     list_roles},
    {"segments",
     [](Reader& r, const Entry& e, const std::string& p, TargetConfig& t) {
       t.kind = TargetKind::Segments;
       read_fields<core::BodyProportions>(r, e.value, p, kSegmentFields, t.segments, e.key_node);
     },
     [](YAML::Emitter& out, const TargetConfig& t, const EmitOptions& o) {
       emit_fields<core::BodyProportions>(out, kSegmentFields, t.segments, o);
     },
     [](const TargetConfig& t, const EmitOptions&) { return t.kind == TargetKind::Segments; },
     [](const std::string& p, std::vector<std::string>& out) {
       list_fields<core::BodyProportions>(kSegmentFields, p, out);
       // The two mapping forms of a value are the same for every segment: listed once.
       for (std::string_view form : kSegmentValueForms) out.push_back(p + ".<segment>." + std::string(form));
     }},
    {"preset",
     [](Reader& r, const Entry& e, const std::string& p, TargetConfig& t) {
       t.kind = TargetKind::Preset;
       auto s = r.string(e, p);
       if (!s) return;
       if (core::proportion_preset(*s).ok()) {
         t.preset = *s;
         return;
       }
       std::vector<std::string_view> names;
       for (const core::ProportionPreset& preset : core::proportion_presets()) names.push_back(preset.name);
       std::string msg = "unknown preset '" + *s + "'; expected one of " + join(names);
       const auto guess = closest(*s, names);
       if (!guess.empty()) msg += " (did you mean '" + std::string(guess) + "'?)";
       r.error(p, e.value, std::move(msg), e.key_node);
     },
     [](YAML::Emitter& out, const TargetConfig& t, const EmitOptions&) { emit_str(out, t.preset); },
     [](const TargetConfig& t, const EmitOptions&) { return t.kind == TargetKind::Preset; }},
    {"sample",
     [](Reader& r, const Entry& e, const std::string& p, TargetConfig& t) {
       t.kind = TargetKind::Sample;
       parse_sample(r, e, p, t.sample);
     },
     [](YAML::Emitter& out, const TargetConfig& t, const EmitOptions& o) {
       emit_fields<core::SampleSpec>(out, kSampleFields, t.sample, o);
     },
     [](const TargetConfig& t, const EmitOptions&) { return t.kind == TargetKind::Sample; },
     [](const std::string& p, std::vector<std::string>& out) { list_fields<core::SampleSpec>(kSampleFields, p, out); }},
};
static_assert(complete(kTargetFields));

constexpr std::string_view kTargetKinds[] = {"file", "segments", "preset", "sample"};

bool parse_target(Reader& r, const YAML::Node& item, const YAML::Node& list, const std::string& path, TargetConfig& t) {
  const std::size_t errors_before = r.errors.size();
  auto entries = read_fields<TargetConfig>(r, item, path, kTargetFields, t, list);
  if (!entries) return false;
  std::vector<std::string_view> kinds;  // in document order
  for (const Entry& e : *entries)
    if (std::find(std::begin(kTargetKinds), std::end(kTargetKinds), e.key) != std::end(kTargetKinds)) kinds.push_back(e.key);
  if (kinds.size() != 1) {
    r.error(path, item, "a target needs exactly one of file, segments, preset, sample; found " +
                            (kinds.empty() ? std::string("none") : join(kinds)));
  } else if (t.kind != TargetKind::File) {
    for (const Entry& e : *entries) {
      if (e.key == "units" || e.key == "joint_map") {
        r.error(Reader::join_path(path, e.key), e.key_node,
                "'" + e.key + "' applies only to file targets, this is a " + std::string(kinds[0]) + " target");
      }
    }
  }
  return r.errors.size() == errors_before;
}

void parse_targets(Reader& r, const Entry& e, const std::string& path, RetargetConfig& rc) {
  if (!e.value.IsSequence() || e.value.size() == 0) {
    r.error(path, e.value,
            e.value.IsSequence() ? "must list at least one target" : "expected a list of targets, found " + Reader::kind_of(e.value),
            e.key_node);
    return;
  }
  rc.targets.clear();
  std::vector<std::pair<std::string, std::string>> names;  // name, key path
  for (std::size_t i = 0; i < e.value.size(); ++i) {
    const std::string ip = path + "[" + std::to_string(i) + "]";
    const YAML::Node item = e.value[i];
    r.remember(ip, item, e.value);
    TargetConfig t;
    if (!parse_target(r, item, e.value, ip, t)) continue;
    const std::string name = target_name(t, i);
    for (const auto& [other, other_path] : names) {
      if (other == name) {
        r.error(Reader::join_path(ip, "name"), item,
                "target name '" + name + "' is already used by " + other_path + "; give one of them a different name");
      }
    }
    names.emplace_back(name, ip);
    rc.targets.push_back(std::move(t));
  }
}

void emit_targets(YAML::Emitter& out, const RetargetConfig& rc, const EmitOptions& o) {
  out << YAML::BeginSeq;
  for (const TargetConfig& t : rc.targets) emit_fields<TargetConfig>(out, kTargetFields, t, o);
  out << YAML::EndSeq;
}

constexpr Field<RetargetConfig> kRetargetFields[] = {
    {"targets", parse_targets, emit_targets, nullptr,
     [](const std::string& p, std::vector<std::string>& out) { list_fields<TargetConfig>(kTargetFields, p + "[]", out); }},
    {"methods",
     [](Reader& r, const Entry& e, const std::string& p, RetargetConfig& rc) {
       if (auto m = r.enum_list<core::RetargetMethod>(e, p, core::kRetargetMethodNames)) rc.methods = std::move(*m);
     },
     [](YAML::Emitter& out, const RetargetConfig& rc, const EmitOptions&) {
       emit_enum_list<core::RetargetMethod>(out, core::kRetargetMethodNames, rc.methods);
     }},
    {"ground_match",
     [](Reader& r, const Entry& e, const std::string& p, RetargetConfig& rc) {
       if (auto g = r.enum_list<core::GroundMatch>(e, p, core::kGroundMatchNames)) rc.ground_match = std::move(*g);
     },
     [](YAML::Emitter& out, const RetargetConfig& rc, const EmitOptions&) {
       emit_enum_list<core::GroundMatch>(out, core::kGroundMatchNames, rc.ground_match);
     }},
    {"ground_height_m",
     [](Reader& r, const Entry& e, const std::string& p, RetargetConfig& rc) {
       if (r.is_auto(e.value)) {
         rc.ground_height_m.reset();
       } else if (r.plain_scalar(e.value) && !Reader::parse_double(e.value.Scalar())) {
         r.error(p, e.value, "expected auto or a height in metres, found " + Reader::kind_of(e.value), e.key_node);
       } else if (auto v = r.number(e, p, -1000.0, 1000.0)) {
         rc.ground_height_m = *v;
       }
     },
     [](YAML::Emitter& out, const RetargetConfig& rc, const EmitOptions&) { emit_opt(out, rc.ground_height_m, "auto"); }},
    {"anchor_first_frame",
     [](Reader& r, const Entry& e, const std::string& p, RetargetConfig& rc) {
       if (auto b = r.boolean(e, p)) rc.anchor_first_frame = *b;
     },
     [](YAML::Emitter& out, const RetargetConfig& rc, const EmitOptions&) { emit_bool(out, rc.anchor_first_frame); }},
};
static_assert(complete(kRetargetFields));

// ---------------------------------------------------------------------------------------
// Metrics: core::kMetricThresholdFields.

template <std::size_t I>
constexpr Field<core::MetricThresholds> threshold_field() {
  return {core::kMetricThresholdFields[I].name,
          [](Reader& r, const Entry& e, const std::string& p, core::MetricThresholds& m) {
            if (auto v = r.number(e, p, core::kMetricThresholdFields[I])) m.*core::kMetricThresholdFields[I].member = *v;
          },
          [](YAML::Emitter& out, const core::MetricThresholds& m, const EmitOptions&) {
            emit_num(out, m.*core::kMetricThresholdFields[I].member);
          }};
}

constexpr Field<core::MetricThresholds> kMetricsFields[] = {
    threshold_field<0>(), threshold_field<1>(), threshold_field<2>(),
    threshold_field<3>(), threshold_field<4>(), threshold_field<5>(),
};
static_assert(complete(kMetricsFields));
static_assert(std::size(kMetricsFields) == std::size(core::kMetricThresholdFields));


// ---------------------------------------------------------------------------------------
// The top level

std::span<const Field<core::MetricThresholds>> metrics_fields() { return kMetricsFields; }
bool with_paths_only(const RunConfig&, const EmitOptions& o) { return o.with_paths; }

// A top-level key whose value is a section read and written by its own table.
template <typename Section, Section RunConfig::*M, std::span<const Field<Section>> (*Table)()>
Field<RunConfig> section(std::string_view name, bool (*emitted)(const RunConfig&, const EmitOptions&) = nullptr) {
  return {name,
          [](Reader& r, const Entry& e, const std::string& p, RunConfig& c) {
            read_fields<Section>(r, e.value, p, Table(), c.*M, e.key_node);
          },
          [](YAML::Emitter& out, const RunConfig& c, const EmitOptions& o) { emit_fields<Section>(out, Table(), c.*M, o); },
          emitted, [](const std::string& p, std::vector<std::string>& out) { list_fields<Section>(Table(), p, out); }};
}

const Field<RunConfig> kTopFields[] = {
    {"version",
     [](Reader& r, const Entry& e, const std::string& p, RunConfig& c) {
       if (auto v = r.integer(e, p, 1, 1)) c.version = static_cast<int>(*v);
     },
     [](YAML::Emitter& out, const RunConfig& c, const EmitOptions&) { out << std::to_string(c.version); }},
    section<InputsConfig, &RunConfig::inputs, inputs_fields>("inputs"),
    section<NormaliseConfig, &RunConfig::normalise, normalise_fields>("normalise"),
    {"retarget",
     [](Reader& r, const Entry& e, const std::string& p, RunConfig& c) {
       auto entries = read_fields<RetargetConfig>(r, e.value, p, kRetargetFields, c.retarget, e.key_node);
       if (entries && !has(*entries, "targets")) {
         r.error("retarget.targets", e.value, "missing required key 'targets' (a list of target skeletons)", e.key_node);
       }
     },
     [](YAML::Emitter& out, const RunConfig& c, const EmitOptions& o) {
       emit_fields<RetargetConfig>(out, kRetargetFields, c.retarget, o);
     },
     nullptr,
     [](const std::string& p, std::vector<std::string>& out) { list_fields<RetargetConfig>(kRetargetFields, p, out); }},
    section<core::MetricThresholds, &RunConfig::metrics, metrics_fields>("metrics"),
    section<OutputsConfig, &RunConfig::outputs, outputs_fields>("outputs"),
    section<RunOptions, &RunConfig::run, run_fields>("run", with_paths_only),
    section<LimitsConfig, &RunConfig::limits, limits_fields>("limits", with_paths_only),
};

void read_document(Reader& r, const YAML::Node& root, RunConfig& cfg) {
  if (!root.IsDefined() || root.IsNull()) {
    r.errors.push_back({"", 1, 1, "the config is empty; it needs at least retarget.targets"});
    return;
  }
  auto entries = read_fields<RunConfig>(r, root, "", kTopFields, cfg);
  if (entries && !has(*entries, "retarget")) {
    r.errors.push_back({"retarget.targets", 1, 1, "missing required key 'retarget.targets' (a list of target skeletons)"});
  }
}

std::string absolute_dir_of(const std::string& path) {
  std::error_code ec;
  const fs::path base = path.empty() ? fs::path(".") : fs::path(path).parent_path();
  fs::path abs = fs::absolute(base.empty() ? fs::path(".") : base, ec);
  if (ec) abs = base;
  return abs.lexically_normal().string();
}

}  // namespace

std::string config_detail::canonical_yaml(const RunConfig& config, bool with_paths) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit_fields<RunConfig>(out, kTopFields, config, EmitOptions{with_paths});
  assert(out.good());
  return std::string(out.c_str()) + "\n";
}

std::string to_yaml(const RunConfig& config) { return config_detail::canonical_yaml(config, true); }

std::vector<ConfigError> validate_config_text(std::string_view yaml, const std::string& path, RunConfig* out) {
  RunConfig cfg;
  cfg.source.path = path;
  cfg.source.dir = absolute_dir_of(path);
  cfg.outputs.dir = (fs::path(cfg.source.dir) / cfg.outputs.dir).lexically_normal().string();
  Reader r(cfg.source.dir, &cfg.source);
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(std::string(yaml));
    if (docs.size() > 1) {
      r.error("", docs[1], "a config is one YAML document; found " + std::to_string(docs.size()) +
                               " (remove the '---' separators)");
    }
    read_document(r, docs.empty() ? YAML::Node() : docs[0], cfg);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    r.errors.push_back({"", line, column, "YAML syntax: " + e.msg});
  } catch (const std::exception& e) {
    r.errors.push_back({"", 0, 0, std::string("internal error while reading the config: ") + e.what()});
  }
  std::stable_sort(r.errors.begin(), r.errors.end(), [](const ConfigError& a, const ConfigError& b) {
    return std::pair(a.line, a.column) < std::pair(b.line, b.column);
  });
  if (out) *out = std::move(cfg);
  return std::move(r.errors);
}

std::vector<std::string> known_key_paths() {
  std::vector<std::string> out;
  list_fields<RunConfig>(kTopFields, "", out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace footfall::pipeline
