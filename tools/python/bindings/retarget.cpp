// footfall.retarget() and footfall.sample_targets(): target bodies in the one target-spec
// language of core/proportions.h, methods by the names of core/retarget.h.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "core/proportions.h"
#include "core/schema.h"
#include "tools/python/bindings/bindings.h"

namespace footfall::python {
namespace {

// "a, b, c" of a list of names.
template <typename Names>
std::string joined(const Names& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

// The type of a Python value, for messages.
std::string type_name(const py::handle& value) { return py::str(value.get_type().attr("__name__")); }

bool is_number(const py::handle& value) {
  return !py::isinstance<py::bool_>(value) && (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value));
}

core::Error prefixed(core::Error e, const std::string& prefix) {
  e.message = prefix + e.message;
  return e;
}

// The mapping forms of a segment value in a config's `segments:` ({factor: F}, {length_m: L}).
struct ValueForm {
  std::string_view key;
  core::SegmentValue::Kind kind;
};
constexpr ValueForm kValueForms[] = {{"factor", core::SegmentValue::Kind::Factor},
                                     {"length_m", core::SegmentValue::Kind::LengthM}};

// One value of a segments dict, as the config reads it: a number is a factor; a string is
// parse_segment_value's ("0.6", "0.195m", "leg-ratio"); {'factor': F} or {'length_m': L}.
core::SegmentValue segment_value(core::Segment segment, const py::handle& value, const std::string& where) {
  if (is_number(value)) return {core::SegmentValue::Kind::Factor, value.cast<double>()};
  if (py::isinstance<py::str>(value)) {
    auto parsed = core::parse_segment_value(segment, value.cast<std::string>());
    if (!parsed.ok()) raise(prefixed(parsed.error(), where + ": "));
    return *parsed;
  }
  if (py::isinstance<py::dict>(value)) {
    const auto form = value.cast<py::dict>();
    if (form.size() == 1) {
      const auto item = *form.begin();
      for (const ValueForm& f : kValueForms) {
        if (py::isinstance<py::str>(item.first) && item.first.cast<std::string>() == f.key && is_number(item.second)) {
          return {f.kind, item.second.cast<double>()};
        }
      }
    }
  }
  raise_invalid(where + ": expected a factor (0.6), a length ('0.195m'), {'factor': F} or {'length_m': L}, got " +
                std::string(py::repr(value)));
}

// A config's `segments:` mapping as a dict: {'thigh': 0.5, 'shin': '0.341m', 'uniform': 0.6}.
// As there, an empty mapping is the source's own body.
core::BodyProportions proportions_from_dict(const py::dict& segments) {
  core::BodyProportions p;
  for (auto item : segments) {
    core::Segment segment{};
    const bool named = py::isinstance<py::str>(item.first);
    if (!named || !core::parse_segment(item.first.cast<std::string>(), &segment)) {
      raise_invalid("target: unknown segment " + std::string(py::repr(item.first)) + "; expected one of " +
                    joined(core::kSegmentNames));
    }
    const std::string where = "target[" + std::string(py::repr(item.first)) + "]";
    const core::Status set = core::set_segment_value(segment, segment_value(segment, item.second, where), &p);
    if (!set.ok()) raise(prefixed(set.error(), where + ": "));
  }
  p.name = core::format_proportion_spec(p);
  return p;
}

// A target as given: a spec or skeleton file (str or path), or a segments dict.
struct Target {
  std::string text;  // the spec or path; for a dict, its canonical spec
  std::optional<core::BodyProportions> proportions;  // set for a dict
};

Target target_from_python(const py::object& target) {
  if (py::isinstance<py::str>(target)) return {target.cast<std::string>(), std::nullopt};
  if (py::isinstance<py::dict>(target)) {
    core::BodyProportions p = proportions_from_dict(target.cast<py::dict>());
    return {p.name, std::move(p)};
  }
  if (py::hasattr(target, "__fspath__")) {
    return {py::module_::import("os").attr("fsdecode")(target).cast<std::string>(), std::nullopt};
  }
  throw py::type_error("retarget(): target must be a spec string, a skeleton path or a segments dict, got " +
                       type_name(target));
}

template <typename E>
E enum_from_python(std::span<const core::EnumName<E>> names, const std::string& value, const char* what) {
  if (auto v = core::parse_enum<E>(names, value)) return *v;
  raise_invalid(std::string(what) + ": expected one of " + core::enum_names_text<E>(names) + ", got '" + value + "'");
}

ResultHandle retarget(const ClipHandle& clip, const py::object& target, const std::string& method,
                      const std::string& ground_match, double ground_height_m, bool anchor_first_frame) {
  core::RetargetOptions options;
  options.method = enum_from_python<core::RetargetMethod>(core::kRetargetMethodNames, method, "method");
  options.ground_match = enum_from_python<core::GroundMatch>(core::kGroundMatchNames, ground_match, "ground_match");
  options.ground_height_m = ground_height_m;
  options.anchor_first_frame = anchor_first_frame;
  Target t = target_from_python(target);

  auto data = std::make_shared<ResultData>();
  data->source = clip.loaded;
  data->options = options;
  data->target = t.text;
  {
    py::gil_scoped_release release;
    const pipeline::LoadedClip& source = *clip.loaded;
    core::Skeleton skeleton;
    if (t.proportions) {
      auto applied = core::apply_proportions(source.clip.skeleton, source.legs, *t.proportions);
      if (!applied.ok() && applied.error().file.empty()) applied.error().file = source.clip.info.source_path;
      skeleton = value_or_raise(std::move(applied));
    } else {
      auto made = pipeline::make_target_skeleton(source, t.text);
      if (!made.ok() && made.error().file.empty()) raise(prefixed(made.error(), "target: "));
      skeleton = value_or_raise(std::move(made));
    }
    data->run = value_or_raise(pipeline::retarget_only(source, skeleton, options));
  }
  return ResultHandle{std::move(data)};
}

// The one member of core::SampleSpec that is not a number.
constexpr std::string_view kSymmetricKey = "symmetric";

// The keyword arguments of sample_targets(): core::kSampleSpecNumbers, then symmetric.
std::vector<std::string_view> sample_keys() {
  std::vector<std::string_view> keys;
  for (const auto& f : core::kSampleSpecNumbers) keys.push_back(f.name);
  keys.push_back(kSymmetricKey);
  return keys;
}

std::vector<std::string> sample_targets(int count, std::uint64_t seed, const py::kwargs& ranges) {
  core::SampleSpec spec;
  spec.count = count;
  spec.seed = seed;
  for (auto item : ranges) {
    const std::string key = item.first.cast<std::string>();
    const py::handle value = item.second;
    if (key == kSymmetricKey) {
      if (!py::isinstance<py::bool_>(value)) raise_invalid("symmetric: expected True or False, got " + type_name(value));
      spec.symmetric = value.cast<bool>();
      continue;
    }
    const core::NumberField<core::SampleSpec>* field = nullptr;
    for (const auto& f : core::kSampleSpecNumbers) {
      if (f.name == key) field = &f;
    }
    if (field == nullptr) {
      throw py::type_error("sample_targets() got an unexpected keyword argument '" + key + "'; expected " +
                           joined(sample_keys()));
    }
    if (!is_number(value)) raise_invalid(key + ": expected a number, got " + type_name(value));
    spec.*(field->member) = value.cast<double>();
  }
  std::vector<core::BodyProportions> bodies;
  {
    py::gil_scoped_release release;
    bodies = value_or_raise(core::sample_bodies(spec, "sample"));
  }
  std::vector<std::string> specs;
  for (const core::BodyProportions& b : bodies) specs.push_back(core::format_proportion_spec(b));
  return specs;
}

template <typename E>
py::tuple names_tuple(std::span<const core::EnumName<E>> names) {
  py::list out;
  for (const auto& n : names) out.append(py::str(std::string(n.name)));
  return py::tuple(out);
}

}  // namespace

void bind_retarget(py::module_& m) {
  m.attr("METHODS") = names_tuple<core::RetargetMethod>(core::kRetargetMethodNames);
  m.attr("GROUND_MATCHES") = names_tuple<core::GroundMatch>(core::kGroundMatchNames);
  py::list segments;
  for (std::string_view s : core::kSegmentNames) segments.append(py::str(std::string(s)));
  m.attr("SEGMENTS") = py::tuple(segments);
  py::dict presets;
  for (const core::ProportionPreset& p : core::proportion_presets()) {
    presets[py::str(std::string(p.name))] = py::str(std::string(p.spec));
  }
  m.attr("PRESETS") = presets;

  static const std::string retarget_doc =
      "Retargets clip onto a target body and returns a Result.\n\n"
      "target: one of\n"
      "  - a spec string of the target-spec language (docs/method.md, 'Target bodies'): a preset (" +
      core::proportion_preset_list() +
      ") or SEGMENT=VALUE,... e.g. 'thigh=0.195m,shin=0.341m,uniform=0.6';\n"
      "  - the path of a .bvh or .asf skeleton whose segment lengths become the target's;\n"
      "  - a dict of a config's `segments:` mapping, e.g. {'thigh': 0.5, 'shin': '0.341m', 'uniform': 0.6}\n"
      "    (segments " +
      joined(core::kSegmentNames) +
      "; a value is a factor of the source's segment, a length '0.195m', {'factor': F} or {'length_m': L};\n"
      "    uniform also 'leg-ratio'). The same body as the spec string with the same values.\n"
      "method: " +
      core::enum_names_text<core::RetargetMethod>(core::kRetargetMethodNames) +
      ".\nground_match: step f's rule for limb-vector, " +
      core::enum_names_text<core::GroundMatch>(core::kGroundMatchNames) +
      ".\nground_height_m: the ground plane (y, metres) the root path is scaled about.\n"
      "anchor_first_frame: scale the root path horizontally about frame 0's root, not the origin.\n\n"
      "Runs without the GIL. Raises footfall.Error for a bad target, method or skeleton file.";
  m.def("retarget", &retarget, py::arg("clip"), py::arg("target"), py::arg("method") = "limb-vector",
        py::arg("ground_match") = "robust", py::kw_only(), py::arg("ground_height_m") = 0.0,
        py::arg("anchor_first_frame") = false, retarget_doc.c_str());

  static const std::string sample_doc =
      "count seeded random target bodies, as a config's `sample:` target draws them (core::SampleSpec):\n"
      "a list of spec strings, each accepted by retarget(). Body i depends only on (seed, i).\n\n"
      "ranges (keyword arguments, defaults as in configs): " +
      joined(sample_keys()) +
      ". The body size lies in [uniform_min, uniform_max]; every other segment's factor is the size\n"
      "times (1 + segment_sigma z); thigh and shin stay within [uniform_min * segment_min,\n"
      "uniform_max * segment_max]; symmetric: left and right share one draw.\n"
      "Raises footfall.Error for a count or range out of bounds.";
  m.def("sample_targets", &sample_targets, py::arg("count"), py::arg("seed"), sample_doc.c_str());
}

}  // namespace footfall::python
