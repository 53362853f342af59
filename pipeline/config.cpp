#include "pipeline/config.h"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <span>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "core/ascii.h"
#include "io/file_bytes.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// The schema's key names: the one list both the validator (allowed keys) and
// known_key_paths() (the reference-config test) read, so they cannot disagree.

struct SchemaKey {
  std::string_view name;
  std::span<const SchemaKey> children = {};  // keys of the value's mapping form
  bool list = false;                         // the value is a list; children apply to items
};

constexpr SchemaKey kRoleSchema[] = {
    {"left.hip"},  {"left.knee"},  {"left.ankle"},  {"left.toe"},  {"left.toe_tip"},
    {"right.hip"}, {"right.knee"}, {"right.ankle"}, {"right.toe"}, {"right.toe_tip"},
};
#define FOOTFALL_CLIP_KEYS                                                          \
  {"units"}, {"up_axis"}, {"fps"}, {"joint_map", kRoleSchema},                      \
      {"trim_converter_frames"}, {"translation"}, { "asf_skeleton" }
constexpr SchemaKey kClipSchema[] = {FOOTFALL_CLIP_KEYS};
constexpr SchemaKey kRootSchema[] = {{"path"}, FOOTFALL_CLIP_KEYS};
constexpr SchemaKey kFileSchema[] = {{"match"}, FOOTFALL_CLIP_KEYS};
#undef FOOTFALL_CLIP_KEYS
constexpr SchemaKey kInputsSchema[] = {
    {"roots", kRootSchema, true}, {"globs"}, {"formats"}, {"clip", kClipSchema},
    {"files", kFileSchema, true},
};
constexpr SchemaKey kNormaliseSchema[] = {{"resample_fps"}};
constexpr SchemaKey kSegmentValueSchema[] = {{"factor"}, {"length_m"}};
// Order matches enum Segment, after "uniform".
constexpr SchemaKey kSegmentsSchema[] = {
    {"uniform"},
    {"thigh", kSegmentValueSchema},     {"shin", kSegmentValueSchema},
    {"foot", kSegmentValueSchema},      {"toe", kSegmentValueSchema},
    {"pelvis_width", kSegmentValueSchema}, {"spine", kSegmentValueSchema},
    {"neck_head", kSegmentValueSchema}, {"upper_arm", kSegmentValueSchema},
    {"forearm", kSegmentValueSchema},   {"hand", kSegmentValueSchema},
};
constexpr SchemaKey kSampleSchema[] = {
    {"count"},       {"seed"},          {"uniform_min"}, {"uniform_max"},
    {"segment_sigma"}, {"segment_min"}, {"segment_max"}, {"symmetric"},
};
constexpr SchemaKey kTargetSchema[] = {
    {"name"},    {"file"},   {"units"}, {"joint_map", kRoleSchema}, {"segments", kSegmentsSchema},
    {"preset"},  {"sample", kSampleSchema},
};
constexpr SchemaKey kRetargetSchema[] = {
    {"targets", kTargetSchema, true}, {"methods"}, {"ground_match"}, {"ground_height_m"},
    {"anchor_first_frame"},
};
constexpr SchemaKey kMetricsSchema[] = {
    {"contact_height_m"}, {"contact_speed_m_s"}, {"penetration_m"},
    {"floating_m"},       {"sliding_speed_m_s"}, {"drift_m"},
};
constexpr SchemaKey kExrSchema[] = {{"pixel_type"}, {"compression"}};
constexpr SchemaKey kOutputsSchema[] = {{"dir"}, {"artefacts"}, {"exr", kExrSchema}};
constexpr SchemaKey kRunSchema[] = {
    {"threads"}, {"max_clips_in_flight"}, {"fail_fast"}, {"incremental"}};
constexpr SchemaKey kTopSchema[] = {
    {"version"},
    {"inputs", kInputsSchema},
    {"normalise", kNormaliseSchema},
    {"retarget", kRetargetSchema},
    {"metrics", kMetricsSchema},
    {"outputs", kOutputsSchema},
    {"run", kRunSchema},
};

constexpr std::string_view kSegmentNames[kSegmentCount] = {
    "thigh", "shin", "foot", "toe", "pelvis_width", "spine", "neck_head", "upper_arm",
    "forearm", "hand"};

// Enum spellings, value order = enum order.
template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};
constexpr EnumName<InputFormat> kFormatNames[] = {{InputFormat::Bvh, "bvh"},
                                                  {InputFormat::AsfAmc, "asf-amc"}};
constexpr EnumName<core::UpAxis> kUpAxisNames[] = {
    {core::UpAxis::Y, "y"},     {core::UpAxis::Z, "z"}, {core::UpAxis::NegY, "-y"},
    {core::UpAxis::NegZ, "-z"}, {core::UpAxis::X, "x"}, {core::UpAxis::NegX, "-x"}};
constexpr EnumName<core::TranslationConvention> kTranslationNames[] = {
    {core::TranslationConvention::Auto, "auto"},
    {core::TranslationConvention::AddToOffset, "add"},
    {core::TranslationConvention::ReplaceOffset, "replace"}};
constexpr EnumName<RetargetMethod> kMethodNames[] = {{RetargetMethod::Copy, "copy"},
                                                     {RetargetMethod::RootScale, "root-scale"},
                                                     {RetargetMethod::LimbVector, "limb-vector"}};
constexpr EnumName<GroundMatch> kGroundMatchNames[] = {{GroundMatch::Paper, "paper"},
                                                       {GroundMatch::Robust, "robust"}};
constexpr EnumName<Artefact> kArtefactNames[] = {{Artefact::Tensor, "tensor"},
                                                 {Artefact::Trajectory, "trajectory"},
                                                 {Artefact::Bvh, "bvh"},
                                                 {Artefact::Stats, "stats"}};
constexpr EnumName<ExrPixelType> kPixelTypeNames[] = {{ExrPixelType::Float, "float"},
                                                      {ExrPixelType::Half, "half"}};
constexpr EnumName<ExrCompression> kCompressionNames[] = {
    {ExrCompression::None, "none"}, {ExrCompression::Zip, "zip"}, {ExrCompression::Zips, "zips"},
    {ExrCompression::Piz, "piz"},   {ExrCompression::Rle, "rle"}};

struct NamedUnit {
  std::string_view name;
  double metres;
};
// CMU ASF files say `length 0.45`: one unit is 1/0.45 inch.
constexpr NamedUnit kUnits[] = {{"m", 1.0},         {"cm", 0.01},       {"mm", 0.001},
                                {"inch", 0.0254},   {"ft", 0.3048},     {"cmu", 0.0254 / 0.45}};

template <typename E, std::size_t N>
std::string_view enum_name(const EnumName<E> (&table)[N], E v) {
  for (const auto& e : table)
    if (e.value == v) return e.name;
  return "?";
}

// ---------------------------------------------------------------------------------------
// Suggestions

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = core::ascii_lower(a[i - 1]) == core::ascii_lower(b[j - 1]);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The closest candidate when it is close enough to be a likely typo, else "".
std::string_view closest(std::string_view word, std::span<const std::string_view> candidates) {
  std::string_view best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (auto c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // A typo of a short word is a different word: "w" is not a misspelt "y".
  const std::size_t limit = std::max<std::size_t>(1, std::min(word.size(), best.size()) / 3);
  return best_d <= limit && best_d < word.size() ? best : std::string_view();
}

std::string join(std::span<const std::string_view> words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i) out += ", ";
    out += words[i];
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// The validator: walks the YAML tree, fills a RunConfig, collects every error.

SourceMark mark_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.is_null() || m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

struct Entry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};

class Validator {
 public:
  Validator(std::string dir, ConfigSource* source) : dir_(std::move(dir)), source_(source) {}

  std::vector<ConfigError> errors;

  // `at` is the node the error points to; fallback when that node has no position.
  void error(const std::string& path, const YAML::Node& at, std::string message,
             const YAML::Node& fallback = YAML::Node()) {
    SourceMark m = mark_of(at);
    if (m.line == 0 && fallback.IsDefined()) m = mark_of(fallback);
    if (m.line == 0) m = last_mark_;
    errors.push_back({path, m.line, m.column, std::move(message)});
  }

  void remember(const std::string& path, const YAML::Node& value, const YAML::Node& key) {
    SourceMark m = mark_of(value);
    if (m.line == 0) m = mark_of(key);
    if (m.line != 0) last_mark_ = m;
    if (source_) source_->key_marks[path] = m;
  }

  // The entries of a mapping whose keys are all in schema; reports a non-mapping, unknown,
  // duplicate and non-scalar keys. Returns nullopt when node is not a mapping.
  std::optional<std::vector<Entry>> mapping(const YAML::Node& node, const std::string& path,
                                            std::span<const SchemaKey> schema,
                                            const YAML::Node& key_node = YAML::Node()) {
    if (!node.IsMap()) {
      error(path, node, describe(path) + " must be a mapping of keys, found " + kind_of(node),
            key_node);
      return std::nullopt;
    }
    std::vector<std::string_view> names;
    for (const auto& k : schema) names.push_back(k.name);
    std::vector<Entry> out;
    for (auto it = node.begin(); it != node.end(); ++it) {
      // Copies: yaml-cpp's iterator hands out a temporary proxy pair.
      const YAML::Node k = it->first;
      const YAML::Node v = it->second;
      if (!k.IsScalar()) {
        error(path, k, "keys must be plain words, found " + kind_of(k), node);
        continue;
      }
      const std::string key = k.Scalar();
      const std::string child = join_path(path, key);
      if (std::find(names.begin(), names.end(), key) == names.end()) {
        std::string msg = "unknown key '" + key + "'";
        const auto guess = closest(key, names);
        if (!guess.empty()) msg += " (did you mean '" + std::string(guess) + "'?)";
        msg += "; " + describe(path) + " takes " + join(names);
        error(child, k, std::move(msg), node);
        continue;
      }
      if (std::any_of(out.begin(), out.end(), [&](const Entry& e) { return e.key == key; })) {
        error(child, k, "key '" + key + "' appears twice", node);
        continue;
      }
      remember(child, v, k);
      out.push_back({key, k, v});
    }
    return out;
  }

  // ----- scalars

  bool plain_scalar(const YAML::Node& n) const { return n.IsScalar() && n.Tag() != "!"; }

  std::optional<double> number(const Entry& e, const std::string& path, double min, double max,
                               bool min_open = false) {
    if (!plain_scalar(e.value)) {
      error(path, e.value, "expected a number, found " + kind_of(e.value), e.key_node);
      return std::nullopt;
    }
    const auto v = parse_double(e.value.Scalar());
    if (!v) {
      error(path, e.value, "expected a number, found " + kind_of(e.value), e.key_node);
      return std::nullopt;
    }
    if (!std::isfinite(*v)) {
      error(path, e.value, "must be a finite number, found '" + e.value.Scalar() + "'", e.key_node);
      return std::nullopt;
    }
    if (*v < min || *v > max || (min_open && *v == min)) {
      error(path, e.value,
            "must be " + range_text(min, max, min_open) + ", found " + e.value.Scalar(), e.key_node);
      return std::nullopt;
    }
    return v;
  }

  std::optional<std::int64_t> integer(const Entry& e, const std::string& path, std::int64_t min,
                                      std::int64_t max) {
    if (!plain_scalar(e.value)) {
      error(path, e.value, "expected an integer, found " + kind_of(e.value), e.key_node);
      return std::nullopt;
    }
    const std::string& s = e.value.Scalar();
    std::int64_t v = 0;
    const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
    const auto [p, ec] = std::from_chars(begin, s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range) {
      error(path, e.value, "must be from " + std::to_string(min) + " to " + std::to_string(max) +
                               ", found " + s, e.key_node);
      return std::nullopt;
    }
    if (ec != std::errc() || p != s.data() + s.size() || s.empty()) {
      error(path, e.value, "expected an integer, found " + kind_of(e.value), e.key_node);
      return std::nullopt;
    }
    if (v < min || v > max) {
      error(path, e.value, "must be from " + std::to_string(min) + " to " + std::to_string(max) +
                               ", found " + s, e.key_node);
      return std::nullopt;
    }
    return v;
  }

  std::optional<bool> boolean(const Entry& e, const std::string& path) {
    if (plain_scalar(e.value)) {
      const std::string& s = e.value.Scalar();
      if (s == "true" || s == "True" || s == "TRUE") return true;
      if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    error(path, e.value, "expected true or false, found " + found_text(e.value), e.key_node);
    return std::nullopt;
  }

  std::optional<std::string> string(const Entry& e, const std::string& path, bool allow_empty = false) {
    if (!e.value.IsScalar()) {
      error(path, e.value, "expected a string, found " + kind_of(e.value), e.key_node);
      return std::nullopt;
    }
    if (!allow_empty && e.value.Scalar().empty()) {
      error(path, e.value, "must not be empty", e.key_node);
      return std::nullopt;
    }
    return e.value.Scalar();
  }

  // "auto" (nullopt inside the optional) or whatever parse gives.
  bool is_auto(const YAML::Node& n) const { return plain_scalar(n) && n.Scalar() == "auto"; }

  template <typename E, std::size_t N>
  std::optional<E> enumeration(const YAML::Node& n, const YAML::Node& key_node,
                               const std::string& path, const EnumName<E> (&table)[N],
                               std::string_view extra = {}) {
    std::vector<std::string_view> names;
    if (!extra.empty()) names.push_back(extra);
    for (const auto& t : table) names.push_back(t.name);
    if (n.IsScalar()) {
      for (const auto& t : table)
        if (n.Scalar() == t.name) return t.value;
    }
    std::string msg = "unknown value " + found_text(n) + "; expected one of " + join(names);
    if (n.IsScalar()) {
      const auto guess = closest(n.Scalar(), names);
      if (!guess.empty()) msg += " (did you mean '" + std::string(guess) + "'?)";
    }
    error(path, n, std::move(msg), key_node);
    return std::nullopt;
  }

  // A list of distinct enum values, not empty.
  template <typename E, std::size_t N>
  std::optional<std::vector<E>> enum_list(const Entry& e, const std::string& path,
                                          const EnumName<E> (&table)[N]) {
    if (!e.value.IsSequence()) {
      error(path, e.value, "expected a list, e.g. [" + std::string(table[0].name) + "], found " +
                               kind_of(e.value), e.key_node);
      return std::nullopt;
    }
    if (e.value.size() == 0) {
      error(path, e.value, "must list at least one value", e.key_node);
      return std::nullopt;
    }
    std::vector<E> out;
    bool ok = true;
    for (std::size_t i = 0; i < e.value.size(); ++i) {
      const std::string item_path = path + "[" + std::to_string(i) + "]";
      const auto v = enumeration(e.value[i], e.value, item_path, table);
      if (!v) {
        ok = false;
      } else if (std::find(out.begin(), out.end(), *v) != out.end()) {
        error(item_path, e.value[i], "'" + e.value[i].Scalar() + "' is listed twice", e.value);
        ok = false;
      } else {
        out.push_back(*v);
      }
    }
    return ok ? std::optional<std::vector<E>>(std::move(out)) : std::nullopt;
  }

  std::string resolve(const std::string& p) const {
    const fs::path path(p);
    return (path.is_absolute() ? path : fs::path(dir_) / path).lexically_normal().string();
  }

  // ----- sections

  void clip_setting(const Entry& e, const std::string& path, ClipSettings& s) {
    if (e.key == "units") {
      if (is_auto(e.value)) {
        s.unit_m.reset();
      } else if (auto u = unit(e, path)) {
        s.unit_m = *u;
      }
    } else if (e.key == "up_axis") {
      if (is_auto(e.value)) {
        s.up_axis.reset();
      } else if (auto v = enumeration(e.value, e.key_node, path, kUpAxisNames, "auto")) {
        s.up_axis = *v;
      }
    } else if (e.key == "fps") {
      if (is_auto(e.value)) {
        s.fps.reset();
      } else if (auto v = number_or_auto(e, path, 0.0, 10000.0)) {
        s.fps = *v;
      }
    } else if (e.key == "joint_map") {
      if (auto m = joint_map(e, path)) s.joint_map = std::move(*m);
    } else if (e.key == "trim_converter_frames") {
      if (is_auto(e.value)) {
        s.trim_converter_frames.reset();
      } else if (plain_scalar(e.value) && !parse_integer_text(e.value.Scalar())) {
        error(path, e.value, "expected auto or a frame count, found " + found_text(e.value),
              e.key_node);
      } else if (auto v = integer(e, path, 0, 100000)) {
        s.trim_converter_frames = static_cast<int>(*v);
      }
    } else if (e.key == "translation") {
      if (auto v = enumeration(e.value, e.key_node, path, kTranslationNames)) s.translation = *v;
    } else if (e.key == "asf_skeleton") {
      if (is_auto(e.value)) {
        s.asf_skeleton.clear();
      } else if (auto p = string(e, path)) {
        if (!has_extension(*p, ".asf")) {
          error(path, e.value, "must be auto or an .asf file, found '" + *p + "'", e.key_node);
        } else {
          s.asf_skeleton = resolve(*p);
        }
      }
    } else {
      assert(false && "clip key in the schema without a parser");
    }
  }

  bool is_clip_key(std::string_view key) const {
    return std::any_of(std::begin(kClipSchema), std::end(kClipSchema),
                       [&](const SchemaKey& k) { return k.name == key; });
  }

  std::optional<double> unit(const Entry& e, const std::string& path) {
    if (plain_scalar(e.value)) {
      if (auto named = named_unit_m(e.value.Scalar())) return named;
      if (parse_double(e.value.Scalar())) return number(e, path, 0.0, 1000.0, true);
    }
    std::vector<std::string_view> names{"auto"};
    for (const auto& u : kUnits) names.push_back(u.name);
    std::string msg = "unknown unit " + found_text(e.value) + "; expected one of " + join(names) +
                      " or a number of metres per unit";
    if (e.value.IsScalar()) {
      const auto guess = closest(e.value.Scalar(), names);
      if (!guess.empty()) msg += " (did you mean '" + std::string(guess) + "'?)";
    }
    error(path, e.value, std::move(msg), e.key_node);
    return std::nullopt;
  }

  std::optional<double> number_or_auto(const Entry& e, const std::string& path, double min,
                                       double max) {
    if (plain_scalar(e.value) && !parse_double(e.value.Scalar())) {
      error(path, e.value, "expected auto or a number, found " + found_text(e.value), e.key_node);
      return std::nullopt;
    }
    return number(e, path, min, max, true);
  }

  std::optional<core::LegJointMap> joint_map(const Entry& e, const std::string& path) {
    auto entries = mapping(e.value, path, kRoleSchema, e.key_node);
    if (!entries) return std::nullopt;
    core::LegJointMap out;
    for (const auto& r : *entries) {
      if (is_auto(r.value)) continue;  // detected by name, as if absent
      if (auto name = string(r, join_path(path, r.key))) out[r.key] = *name;
    }
    return out;
  }

  void clip_settings(const Entry& e, const std::string& path, ClipSettings& s) {
    auto entries = mapping(e.value, path, kClipSchema, e.key_node);
    if (!entries) return;
    for (const auto& c : *entries) clip_setting(c, join_path(path, c.key), s);
  }

  void inputs(const Entry& section, InputsConfig& in) {
    const std::string path = "inputs";
    auto entries = mapping(section.value, path, kInputsSchema, section.key_node);
    if (!entries) return;
    for (const auto& e : *entries) {
      const std::string p = join_path(path, e.key);
      if (e.key == "roots") {
        roots(e, p, in.roots);
      } else if (e.key == "globs") {
        if (auto g = globs(e, p)) in.globs = std::move(*g);
      } else if (e.key == "formats") {
        if (auto f = enum_list(e, p, kFormatNames)) in.formats = std::move(*f);
      } else if (e.key == "clip") {
        clip_settings(e, p, in.clip);
      } else if (e.key == "files") {
        files(e, p, in.files);
      }
    }
  }

  void roots(const Entry& e, const std::string& path, std::vector<InputRoot>& out) {
    if (!e.value.IsSequence()) {
      error(path, e.value, "expected a list of folders, found " + kind_of(e.value), e.key_node);
      return;
    }
    out.clear();
    std::vector<std::size_t> index_of;  // YAML index of each entry of out
    for (std::size_t i = 0; i < e.value.size(); ++i) {
      const std::string ip = path + "[" + std::to_string(i) + "]";
      const YAML::Node item = e.value[i];
      remember(ip, item, e.value);
      InputRoot root;
      if (item.IsScalar()) {
        if (auto s = string({"", e.value, item}, ip)) root.path = resolve(*s);
        else continue;
      } else if (item.IsMap()) {
        auto entries = mapping(item, ip, kRootSchema);
        if (!entries) continue;
        bool has_path = false;
        for (const auto& c : *entries) {
          const std::string cp = join_path(ip, c.key);
          if (c.key == "path") {
            has_path = true;
            if (auto s = string(c, cp)) root.path = resolve(*s);
          } else {
            clip_setting(c, cp, root.settings);
          }
        }
        if (!has_path) {
          error(join_path(ip, "path"), item, "missing required key 'path' (the folder to scan)");
          continue;
        }
      } else {
        error(ip, item, "expected a folder, or a mapping with 'path', found " + kind_of(item),
              e.value);
        continue;
      }
      const auto same = std::find_if(out.begin(), out.end(),
                                     [&](const InputRoot& r) { return r.path == root.path; });
      if (same != out.end()) {
        error(ip, item, "folder '" + root.path + "' is already inputs.roots[" +
                            std::to_string(index_of[static_cast<std::size_t>(same - out.begin())]) +
                            "]; its clips would be read twice",
              e.value);
        continue;
      }
      index_of.push_back(i);
      out.push_back(std::move(root));
    }
  }

  std::optional<std::vector<std::string>> globs(const Entry& e, const std::string& path) {
    if (!e.value.IsSequence()) {
      error(path, e.value, "expected a list of globs, e.g. [\"**/*.bvh\"], found " + kind_of(e.value),
            e.key_node);
      return std::nullopt;
    }
    if (e.value.size() == 0) {
      error(path, e.value, "must list at least one glob", e.key_node);
      return std::nullopt;
    }
    std::vector<std::string> out;
    for (std::size_t i = 0; i < e.value.size(); ++i) {
      const std::string ip = path + "[" + std::to_string(i) + "]";
      auto s = string({"", e.value, e.value[i]}, ip);
      if (!s) return std::nullopt;
      if (!pattern_ok(*s, ip, e.value[i])) return std::nullopt;
      out.push_back(*s);
    }
    return out;
  }

  bool pattern_ok(const std::string& s, const std::string& path, const YAML::Node& at) {
    if (s.front() == '/') {
      error(path, at, "patterns match paths relative to an input root; drop the leading '/' in '" +
                          s + "'");
      return false;
    }
    if (s.find('\\') != std::string::npos) {
      error(path, at, "patterns use '/' between folders, found '\\' in '" + s + "'");
      return false;
    }
    return true;
  }

  void files(const Entry& e, const std::string& path, std::vector<FileOverride>& out) {
    if (!e.value.IsSequence()) {
      error(path, e.value, "expected a list of file overrides, found " + kind_of(e.value), e.key_node);
      return;
    }
    out.clear();
    for (std::size_t i = 0; i < e.value.size(); ++i) {
      const std::string ip = path + "[" + std::to_string(i) + "]";
      const YAML::Node item = e.value[i];
      remember(ip, item, e.value);
      auto entries = mapping(item, ip, kFileSchema, e.value);
      if (!entries) continue;
      FileOverride f;
      bool has_match = false, ok = true;
      for (const auto& c : *entries) {
        const std::string cp = join_path(ip, c.key);
        if (c.key == "match") {
          has_match = true;
          auto s = string(c, cp);
          if (s && pattern_ok(*s, cp, c.value)) f.match = *s;
          else ok = false;
        } else {
          clip_setting(c, cp, f.settings);
        }
      }
      if (!has_match) {
        error(join_path(ip, "match"), item,
              "missing required key 'match' (a glob such as \"75_*.bvh\")");
        continue;
      }
      if (ok) out.push_back(std::move(f));
    }
  }

  void normalise(const Entry& section, NormaliseConfig& n) {
    auto entries = mapping(section.value, "normalise", kNormaliseSchema, section.key_node);
    if (!entries) return;
    for (const auto& e : *entries) {
      const std::string p = join_path("normalise", e.key);
      if (e.key == "resample_fps") {
        if (plain_scalar(e.value) && e.value.Scalar() == "none") {
          n.resample_fps.reset();
        } else if (plain_scalar(e.value) && !parse_double(e.value.Scalar())) {
          error(p, e.value, "expected none or a frame rate, found " + found_text(e.value), e.key_node);
        } else if (auto v = number(e, p, 0.0, 1000.0, true)) {
          n.resample_fps = *v;
        }
      }
    }
  }

  void retarget(const Entry& section, RetargetConfig& r) {
    const std::string path = "retarget";
    auto entries = mapping(section.value, path, kRetargetSchema, section.key_node);
    if (!entries) return;
    bool has_targets = false;
    for (const auto& e : *entries) {
      const std::string p = join_path(path, e.key);
      if (e.key == "targets") {
        has_targets = true;
        targets(e, p, r.targets);
      } else if (e.key == "methods") {
        if (auto m = enum_list(e, p, kMethodNames)) r.methods = std::move(*m);
      } else if (e.key == "ground_match") {
        if (auto g = enum_list(e, p, kGroundMatchNames)) r.ground_match = std::move(*g);
      } else if (e.key == "ground_height_m") {
        if (is_auto(e.value)) {
          r.ground_height_m.reset();
        } else if (plain_scalar(e.value) && !parse_double(e.value.Scalar())) {
          error(p, e.value, "expected auto or a height in metres, found " + found_text(e.value),
                e.key_node);
        } else if (auto v = number(e, p, -1000.0, 1000.0)) {
          r.ground_height_m = *v;
        }
      } else if (e.key == "anchor_first_frame") {
        if (auto b = boolean(e, p)) r.anchor_first_frame = *b;
      }
    }
    if (!has_targets)
      error("retarget.targets", section.value,
            "missing required key 'targets' (a list of target skeletons)", section.key_node);
  }

  void targets(const Entry& e, const std::string& path, std::vector<TargetConfig>& out) {
    if (!e.value.IsSequence()) {
      error(path, e.value, "expected a list of targets, found " + kind_of(e.value), e.key_node);
      return;
    }
    if (e.value.size() == 0) {
      error(path, e.value, "must list at least one target", e.key_node);
      return;
    }
    out.clear();
    std::vector<std::pair<std::string, std::string>> names;  // name, key path
    for (std::size_t i = 0; i < e.value.size(); ++i) {
      const std::string ip = path + "[" + std::to_string(i) + "]";
      const YAML::Node item = e.value[i];
      remember(ip, item, e.value);
      TargetConfig t;
      if (target(item, e.value, ip, t)) {
        const std::string name = target_name(t, i);
        for (const auto& [other, other_path] : names) {
          if (other == name) {
            error(join_path(ip, "name"), item,
                  "target name '" + name + "' is already used by " + other_path +
                      "; give one of them a different name");
          }
        }
        names.emplace_back(name, ip);
        out.push_back(std::move(t));
      }
    }
  }

  bool target(const YAML::Node& item, const YAML::Node& list, const std::string& path,
              TargetConfig& t) {
    const std::size_t errors_before = errors.size();
    auto entries = mapping(item, path, kTargetSchema, list);
    if (!entries) return false;
    std::vector<std::string_view> kinds;
    const Entry* units = nullptr;
    const Entry* map = nullptr;
    for (const auto& c : *entries) {
      const std::string cp = join_path(path, c.key);
      if (c.key == "name") {
        if (auto s = string(c, cp)) {
          if (!name_ok(*s)) {
            error(cp, c.value, "target names may use only letters, digits, '.', '_' and '-', found '" +
                                   *s + "'", c.key_node);
          } else {
            t.name = *s;
          }
        }
      } else if (c.key == "file") {
        kinds.push_back("file");
        t.kind = TargetKind::File;
        if (auto s = string(c, cp)) {
          if (!has_extension(*s, ".bvh") && !has_extension(*s, ".asf")) {
            error(cp, c.value, "a target file must be a .bvh or .asf skeleton, found '" + *s + "'",
                  c.key_node);
          } else {
            t.file = resolve(*s);
          }
        }
      } else if (c.key == "units") {
        units = &c;
        if (is_auto(c.value)) {
          t.file_unit_m.reset();
        } else if (auto u = unit(c, cp)) {
          t.file_unit_m = *u;
        }
      } else if (c.key == "joint_map") {
        map = &c;
        if (auto m = joint_map(c, cp)) t.file_joint_map = std::move(*m);
      } else if (c.key == "segments") {
        kinds.push_back("segments");
        t.kind = TargetKind::Segments;
        segments(c, cp, t.segments);
      } else if (c.key == "preset") {
        kinds.push_back("preset");
        t.kind = TargetKind::Preset;
        if (auto s = string(c, cp)) {
          const auto& presets = known_presets();
          if (std::find(presets.begin(), presets.end(), *s) == presets.end()) {
            std::vector<std::string_view> names(presets.begin(), presets.end());
            std::string msg = "unknown preset '" + *s + "'; expected one of " + join(names);
            const auto guess = closest(*s, names);
            if (!guess.empty()) msg += " (did you mean '" + std::string(guess) + "'?)";
            error(cp, c.value, std::move(msg), c.key_node);
          } else {
            t.preset = *s;
          }
        }
      } else if (c.key == "sample") {
        kinds.push_back("sample");
        t.kind = TargetKind::Sample;
        sample(c, cp, t.sample);
      }
    }
    if (kinds.empty()) {
      error(path, item, "a target needs exactly one of file, segments, preset, sample; found none");
    } else if (kinds.size() > 1) {
      std::vector<std::string_view> k(kinds.begin(), kinds.end());
      error(path, item, "a target needs exactly one of file, segments, preset, sample; found " +
                            join(k));
    } else if (t.kind != TargetKind::File) {
      for (const Entry* only_file : {units, map}) {
        if (only_file)
          error(join_path(path, only_file->key), only_file->key_node,
                "'" + only_file->key + "' applies only to file targets, this is a " +
                    std::string(kinds[0]) + " target");
      }
    }
    return errors.size() == errors_before;
  }

  void segments(const Entry& e, const std::string& path, ProportionSpec& spec) {
    auto entries = mapping(e.value, path, kSegmentsSchema, e.key_node);
    if (!entries) return;
    for (const auto& c : *entries) {
      const std::string cp = join_path(path, c.key);
      if (c.key == "uniform") {
        if (c.value.IsMap()) {
          error(cp, c.value, "uniform is a factor for every segment, not a length: write a number",
                c.key_node);
        } else if (auto v = number(c, cp, 0.0, 10.0, true)) {
          spec.uniform = *v;
        }
        continue;
      }
      const auto it = std::find(std::begin(kSegmentNames), std::end(kSegmentNames), c.key);
      assert(it != std::end(kSegmentNames));
      SegmentValue& sv = spec.segments[static_cast<std::size_t>(it - std::begin(kSegmentNames))];
      if (c.value.IsMap()) {
        auto forms = mapping(c.value, cp, kSegmentValueSchema, c.key_node);
        if (!forms) continue;
        if (forms->size() != 1) {
          error(cp, c.value, "give either factor or length_m, found " +
                                 (forms->empty() ? std::string("neither") : std::string("both")),
                c.key_node);
          continue;
        }
        const Entry& f = forms->front();
        const std::string fp = join_path(cp, f.key);
        if (f.key == "factor") {
          if (auto v = number(f, fp, 0.0, 10.0, true)) sv = {SegmentValue::Kind::Factor, *v};
        } else if (auto v = number(f, fp, 0.0, 5.0, true)) {
          sv = {SegmentValue::Kind::LengthM, *v};
        }
      } else if (auto v = number(c, cp, 0.0, 10.0, true)) {
        sv = {SegmentValue::Kind::Factor, *v};
      }
    }
  }

  void sample(const Entry& e, const std::string& path, SampleSpec& s) {
    auto entries = mapping(e.value, path, kSampleSchema, e.key_node);
    if (!entries) return;
    bool has_count = false;
    const Entry* umax = nullptr;
    for (const auto& c : *entries) {
      const std::string cp = join_path(path, c.key);
      if (c.key == "count") {
        has_count = true;
        if (auto v = integer(c, cp, 1, 100000)) s.count = static_cast<int>(*v);
      } else if (c.key == "seed") {
        if (auto v = integer(c, cp, 0, std::numeric_limits<std::int64_t>::max()))
          s.seed = static_cast<std::uint64_t>(*v);
      } else if (c.key == "uniform_min") {
        if (auto v = number(c, cp, 0.0, 10.0, true)) s.uniform_min = *v;
      } else if (c.key == "uniform_max") {
        umax = &c;
        if (auto v = number(c, cp, 0.0, 10.0, true)) s.uniform_max = *v;
      } else if (c.key == "segment_sigma") {
        if (auto v = number(c, cp, 0.0, 1.0)) s.segment_sigma = *v;
      } else if (c.key == "segment_min") {
        if (auto v = number(c, cp, 0.0, 1.0, true)) s.segment_min = *v;
      } else if (c.key == "segment_max") {
        if (auto v = number(c, cp, 1.0, 10.0)) s.segment_max = *v;
      } else if (c.key == "symmetric") {
        if (auto b = boolean(c, cp)) s.symmetric = *b;
      }
    }
    if (!has_count)
      error(join_path(path, "count"), e.value, "missing required key 'count' (how many samples)",
            e.key_node);
    if (s.uniform_min > s.uniform_max) {
      const YAML::Node at = umax ? umax->value : e.value;
      error(join_path(path, "uniform_max"), at,
            "uniform_max must be at least uniform_min (" + number_text(s.uniform_min) + "), found " +
                number_text(s.uniform_max));
    }
  }

  void metrics(const Entry& section, MetricThresholdsConfig& m) {
    auto entries = mapping(section.value, "metrics", kMetricsSchema, section.key_node);
    if (!entries) return;
    for (const auto& e : *entries) {
      const std::string p = join_path("metrics", e.key);
      const auto v = number(e, p, 0.0, 100.0, true);
      if (!v) continue;
      if (e.key == "contact_height_m") m.contact_height_m = *v;
      else if (e.key == "contact_speed_m_s") m.contact_speed_m_s = *v;
      else if (e.key == "penetration_m") m.penetration_m = *v;
      else if (e.key == "floating_m") m.floating_m = *v;
      else if (e.key == "sliding_speed_m_s") m.sliding_speed_m_s = *v;
      else if (e.key == "drift_m") m.drift_m = *v;
    }
  }

  void outputs(const Entry& section, OutputsConfig& o) {
    auto entries = mapping(section.value, "outputs", kOutputsSchema, section.key_node);
    if (!entries) return;
    for (const auto& e : *entries) {
      const std::string p = join_path("outputs", e.key);
      if (e.key == "dir") {
        if (auto s = string(e, p)) o.dir = resolve(*s);
      } else if (e.key == "artefacts") {
        if (auto a = enum_list(e, p, kArtefactNames)) o.artefacts = std::move(*a);
      } else if (e.key == "exr") {
        auto exr = mapping(e.value, p, kExrSchema, e.key_node);
        if (!exr) continue;
        for (const auto& c : *exr) {
          const std::string cp = join_path(p, c.key);
          if (c.key == "pixel_type") {
            if (auto v = enumeration(c.value, c.key_node, cp, kPixelTypeNames)) o.exr_pixel_type = *v;
          } else if (auto v = enumeration(c.value, c.key_node, cp, kCompressionNames)) {
            o.exr_compression = *v;
          }
        }
      }
    }
  }

  void run(const Entry& section, RunOptions& r) {
    auto entries = mapping(section.value, "run", kRunSchema, section.key_node);
    if (!entries) return;
    for (const auto& e : *entries) {
      const std::string p = join_path("run", e.key);
      if (e.key == "threads") {
        if (auto v = integer(e, p, 0, 1024)) r.threads = static_cast<int>(*v);
      } else if (e.key == "max_clips_in_flight") {
        if (auto v = integer(e, p, 1, 4096)) r.max_clips_in_flight = static_cast<int>(*v);
      } else if (e.key == "fail_fast") {
        if (auto b = boolean(e, p)) r.fail_fast = *b;
      } else if (e.key == "incremental") {
        if (auto b = boolean(e, p)) r.incremental = *b;
      }
    }
  }

  void document(const YAML::Node& root, RunConfig& cfg) {
    if (!root.IsDefined() || root.IsNull()) {
      errors.push_back({"", 1, 1, "the config is empty; it needs at least retarget.targets"});
      return;
    }
    auto entries = mapping(root, "", kTopSchema);
    if (!entries) return;
    bool has_retarget = false;
    for (const auto& e : *entries) {
      if (e.key == "version") {
        if (auto v = integer(e, "version", 1, 1)) cfg.version = static_cast<int>(*v);
      } else if (e.key == "inputs") {
        inputs(e, cfg.inputs);
      } else if (e.key == "normalise") {
        normalise(e, cfg.normalise);
      } else if (e.key == "retarget") {
        has_retarget = true;
        retarget(e, cfg.retarget);
      } else if (e.key == "metrics") {
        metrics(e, cfg.metrics);
      } else if (e.key == "outputs") {
        outputs(e, cfg.outputs);
      } else if (e.key == "run") {
        run(e, cfg.run);
      }
    }
    if (!has_retarget)
      errors.push_back({"retarget.targets", 1, 1,
                        "missing required key 'retarget.targets' (a list of target skeletons)"});
  }

  // ----- text helpers

  static std::string join_path(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }

  static std::string describe(const std::string& path) {
    return path.empty() ? std::string("the config") : "'" + path + "'";
  }

  static std::string kind_of(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Null: return "nothing";
      case YAML::NodeType::Scalar:
        // A quoted scalar is a string even when it looks like a number or a boolean.
        return n.Tag() == "!" ? "the quoted string \"" + n.Scalar() + "\" (remove the quotes)"
                              : "'" + n.Scalar() + "'";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a mapping";
      case YAML::NodeType::Undefined: break;
    }
    return "nothing";
  }

  static std::string found_text(const YAML::Node& n) { return kind_of(n); }

  static std::string number_text(double v) {
    char buf[32];
    const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, p) : std::string("?");
  }

  static std::string range_text(double min, double max, bool min_open) {
    return std::string(min_open ? "greater than " : "at least ") + number_text(min) +
           " and at most " + number_text(max);
  }

  static std::optional<double> parse_double(const std::string& s) {
    if (s.empty()) return std::nullopt;
    const char* begin = s.data() + (s[0] == '+' ? 1 : 0);
    const char* end = s.data() + s.size();
    double v = 0.0;
    const auto [p, ec] = std::from_chars(begin, end, v);
    if (ec == std::errc::result_out_of_range) return std::numeric_limits<double>::infinity();
    if (ec != std::errc() || p != end) {
      if (s == ".inf" || s == "+.inf" || s == ".Inf") return std::numeric_limits<double>::infinity();
      if (s == "-.inf" || s == "-.Inf") return -std::numeric_limits<double>::infinity();
      if (s == ".nan" || s == ".NaN") return std::numeric_limits<double>::quiet_NaN();
      return std::nullopt;
    }
    return v;
  }

  static bool parse_integer_text(const std::string& s) {
    std::int64_t v = 0;
    const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
    const auto [p, ec] = std::from_chars(begin, s.data() + s.size(), v);
    return !s.empty() && p == s.data() + s.size() &&
           (ec == std::errc() || ec == std::errc::result_out_of_range);
  }

  static bool has_extension(const std::string& p, std::string_view ext) {
    return core::ascii_lowercase(fs::path(p).extension().string()) == ext;
  }

  static bool name_ok(const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](unsigned char ch) {
      return std::isalnum(ch) || ch == '.' || ch == '_' || ch == '-';
    });
  }

 private:
  std::string dir_;
  ConfigSource* source_;
  SourceMark last_mark_{};
};

void list_keys(std::span<const SchemaKey> schema, const std::string& prefix,
               std::vector<std::string>& out) {
  for (const auto& k : schema) {
    const std::string path = prefix.empty() ? std::string(k.name) : prefix + "." + std::string(k.name);
    out.push_back(path);
    if (k.children.data() == std::data(kSegmentValueSchema)) {
      // The two forms of a segment value are the same for every segment: list them once.
      list_keys(k.children, prefix + ".<segment>", out);
    } else if (!k.children.empty()) {
      list_keys(k.children, k.list ? path + "[]" : path, out);
    }
  }
}

// Glob matching on '/'-separated paths (see glob_match in the header).
bool match_segment(std::string_view pat, std::string_view text) {
  // Classic wildcard match with backtracking on the last '*'.
  std::size_t p = 0, t = 0, star = std::string_view::npos, mark = 0;
  while (t < text.size()) {
    if (p < pat.size() && (pat[p] == '?' || pat[p] == text[t])) {
      ++p;
      ++t;
    } else if (p < pat.size() && pat[p] == '*') {
      star = p++;
      mark = t;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pat.size() && pat[p] == '*') ++p;
  return p == pat.size();
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t slash = s.find('/', start);
    const std::size_t end = slash == std::string_view::npos ? s.size() : slash;
    if (end > start) out.push_back(s.substr(start, end - start));
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return out;
}

bool match_segments(std::span<const std::string_view> pat, std::span<const std::string_view> text) {
  if (pat.empty()) return text.empty();
  if (pat[0] == "**") {
    for (std::size_t skip = 0; skip <= text.size(); ++skip)
      if (match_segments(pat.subspan(1), text.subspan(skip))) return true;
    return false;
  }
  if (text.empty() || !match_segment(pat[0], text[0])) return false;
  return match_segments(pat.subspan(1), text.subspan(1));
}

void overlay(ClipSettings& base, const ClipSettings& over) {
  if (over.unit_m) base.unit_m = over.unit_m;
  if (over.up_axis) base.up_axis = over.up_axis;
  if (over.fps) base.fps = over.fps;
  for (const auto& [role, joint] : over.joint_map) base.joint_map[role] = joint;
  if (over.trim_converter_frames) base.trim_converter_frames = over.trim_converter_frames;
  if (over.translation != core::TranslationConvention::Auto) base.translation = over.translation;
  if (!over.asf_skeleton.empty()) base.asf_skeleton = over.asf_skeleton;
}

std::string absolute_dir_of(const std::string& path) {
  std::error_code ec;
  const fs::path base = path.empty() ? fs::path(".") : fs::path(path).parent_path();
  fs::path abs = fs::absolute(base.empty() ? fs::path(".") : base, ec);
  if (ec) abs = base;
  return abs.lexically_normal().string();
}

std::string absolute_path(const std::string& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(fs::path(p), ec);
  if (ec) abs = fs::path(p);
  return abs.lexically_normal().string();
}

// ----- canonical YAML

std::string yaml_quoted(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string num(double v) {
  char buf[32];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : std::string("0");
}

std::string opt_num(const std::optional<double>& v, std::string_view unset) {
  return v ? num(*v) : std::string(unset);
}

template <typename E, std::size_t N>
std::string enum_list_text(const EnumName<E> (&table)[N], const std::vector<E>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + std::string(enum_name(table, values[i]));
  return out + "]";
}

std::string joint_map_text(const core::LegJointMap& map) {
  std::string out = "{";
  bool first = true;
  for (const auto& [role, joint] : map) {
    out += (first ? "" : ", ") + role + ": " + yaml_quoted(joint);
    first = false;
  }
  return out + "}";
}

void clip_yaml(std::string& out, const ClipSettings& s, const std::string& indent) {
  out += indent + "units: " + opt_num(s.unit_m, "auto") + "\n";
  out += indent + "up_axis: " +
         (s.up_axis ? std::string(enum_name(kUpAxisNames, *s.up_axis)) : std::string("auto")) + "\n";
  out += indent + "fps: " + opt_num(s.fps, "auto") + "\n";
  out += indent + "joint_map: " + joint_map_text(s.joint_map) + "\n";
  out += indent + "trim_converter_frames: " +
         (s.trim_converter_frames ? std::to_string(*s.trim_converter_frames) : std::string("auto")) +
         "\n";
  out += indent + "translation: " + std::string(enum_name(kTranslationNames, s.translation)) + "\n";
  out += indent + "asf_skeleton: " + (s.asf_skeleton.empty() ? std::string("auto") : yaml_quoted(s.asf_skeleton)) +
         "\n";
}

// with_root_paths = false writes "." for every root path (for the fingerprint).
std::string canonical_yaml(const RunConfig& c, bool with_paths) {
  std::string o;
  o += "version: " + std::to_string(c.version) + "\n";
  o += "inputs:\n  clip:\n";
  clip_yaml(o, c.inputs.clip, "    ");
  o += "  roots:";
  o += c.inputs.roots.empty() ? " []\n" : "\n";
  for (const auto& r : c.inputs.roots) {
    o += "    - path: " + yaml_quoted(with_paths ? r.path : std::string(".")) + "\n";
    clip_yaml(o, r.settings, "      ");
  }
  o += "  globs: [";
  for (std::size_t i = 0; i < c.inputs.globs.size(); ++i) o += (i ? ", " : "") + yaml_quoted(c.inputs.globs[i]);
  o += "]\n";
  o += "  formats: " + enum_list_text(kFormatNames, c.inputs.formats) + "\n";
  o += "  files:";
  o += c.inputs.files.empty() ? " []\n" : "\n";
  for (const auto& f : c.inputs.files) {
    o += "    - match: " + yaml_quoted(f.match) + "\n";
    clip_yaml(o, f.settings, "      ");
  }
  o += "normalise:\n  resample_fps: " + opt_num(c.normalise.resample_fps, "none") + "\n";
  o += c.retarget.targets.empty() ? "retarget:\n  targets: []\n" : "retarget:\n  targets:\n";
  for (const auto& t : c.retarget.targets) {
    std::string item;  // every line indented by 6; the first becomes "    - "
    if (!t.name.empty()) item += "      name: " + yaml_quoted(t.name) + "\n";
    switch (t.kind) {
      case TargetKind::File:
        item += "      file: " + yaml_quoted(t.file) + "\n";
        item += "      units: " + opt_num(t.file_unit_m, "auto") + "\n";
        item += "      joint_map: " + joint_map_text(t.file_joint_map) + "\n";
        break;
      case TargetKind::Segments:
        item += "      segments:\n        uniform: " + num(t.segments.uniform) + "\n";
        for (int i = 0; i < kSegmentCount; ++i) {
          const SegmentValue& v = t.segments.segments[static_cast<std::size_t>(i)];
          item += "        " + std::string(kSegmentNames[i]) + ": {" +
               (v.kind == SegmentValue::Kind::Factor ? "factor: " : "length_m: ") + num(v.value) + "}\n";
        }
        break;
      case TargetKind::Preset:
        item += "      preset: " + yaml_quoted(t.preset) + "\n";
        break;
      case TargetKind::Sample: {
        const SampleSpec& s = t.sample;
        item += "      sample:\n";
        item += "        count: " + std::to_string(s.count) + "\n";
        item += "        seed: " + std::to_string(s.seed) + "\n";
        item += "        uniform_min: " + num(s.uniform_min) + "\n";
        item += "        uniform_max: " + num(s.uniform_max) + "\n";
        item += "        segment_sigma: " + num(s.segment_sigma) + "\n";
        item += "        segment_min: " + num(s.segment_min) + "\n";
        item += "        segment_max: " + num(s.segment_max) + "\n";
        item += std::string("        symmetric: ") + (s.symmetric ? "true" : "false") + "\n";
        break;
      }
    }
    item.replace(4, 2, "- ");
    o += item;
  }
  o += "  methods: " + enum_list_text(kMethodNames, c.retarget.methods) + "\n";
  o += "  ground_match: " + enum_list_text(kGroundMatchNames, c.retarget.ground_match) + "\n";
  o += "  ground_height_m: " + opt_num(c.retarget.ground_height_m, "auto") + "\n";
  o += std::string("  anchor_first_frame: ") + (c.retarget.anchor_first_frame ? "true" : "false") + "\n";
  const MetricThresholdsConfig& m = c.metrics;
  o += "metrics:\n";
  o += "  contact_height_m: " + num(m.contact_height_m) + "\n";
  o += "  contact_speed_m_s: " + num(m.contact_speed_m_s) + "\n";
  o += "  penetration_m: " + num(m.penetration_m) + "\n";
  o += "  floating_m: " + num(m.floating_m) + "\n";
  o += "  sliding_speed_m_s: " + num(m.sliding_speed_m_s) + "\n";
  o += "  drift_m: " + num(m.drift_m) + "\n";
  o += "outputs:\n";
  if (with_paths) o += "  dir: " + yaml_quoted(c.outputs.dir) + "\n";
  o += "  artefacts: " + enum_list_text(kArtefactNames, c.outputs.artefacts) + "\n";
  o += "  exr:\n    pixel_type: " + std::string(enum_name(kPixelTypeNames, c.outputs.exr_pixel_type)) +
       "\n    compression: " + std::string(enum_name(kCompressionNames, c.outputs.exr_compression)) + "\n";
  if (with_paths) {
    o += "run:\n";
    o += "  threads: " + std::to_string(c.run.threads) + "\n";
    o += "  max_clips_in_flight: " + std::to_string(c.run.max_clips_in_flight) + "\n";
    o += std::string("  fail_fast: ") + (c.run.fail_fast ? "true" : "false") + "\n";
    o += std::string("  incremental: ") + (c.run.incremental ? "true" : "false") + "\n";
  }
  return o;
}

}  // namespace

// -----------------------------------------------------------------------------------------

std::string to_yaml(const RunConfig& config) { return canonical_yaml(config, true); }

std::string config_fingerprint(const RunConfig& config) {
  const std::string text = canonical_yaml(config, false);
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ull;
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = kHex[h & 15];
  return out;
}


std::vector<ConfigError> validate_config_text(std::string_view yaml, const std::string& path,
                                              RunConfig* out) {
  RunConfig cfg;
  cfg.source.path = path;
  cfg.source.dir = absolute_dir_of(path);
  cfg.outputs.dir = (fs::path(cfg.source.dir) / cfg.outputs.dir).lexically_normal().string();
  Validator v(cfg.source.dir, &cfg.source);
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(std::string(yaml));
    if (docs.size() > 1) {
      v.error("", docs[1], "a config is one YAML document; found " + std::to_string(docs.size()) +
                               " (remove the '---' separators)");
    }
    v.document(docs.empty() ? YAML::Node() : docs[0], cfg);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    v.errors.push_back({"", line, column, "YAML syntax: " + e.msg});
  } catch (const std::exception& e) {
    v.errors.push_back({"", 0, 0, std::string("internal error while reading the config: ") + e.what()});
  }
  std::stable_sort(v.errors.begin(), v.errors.end(), [](const ConfigError& a, const ConfigError& b) {
    return std::pair(a.line, a.column) < std::pair(b.line, b.column);
  });
  if (out) *out = std::move(cfg);
  return std::move(v.errors);
}

LoadedConfig load_config_file(const std::string& path) {
  LoadedConfig loaded;
  auto bytes = io::read_file_bytes(path, std::uint64_t{16} << 20);
  if (!bytes) {
    loaded.config.source.path = path;
    loaded.errors.push_back({"", 0, 0, bytes.error().message});
    return loaded;
  }
  loaded.errors = validate_config_text(*bytes, path, &loaded.config);
  return loaded;
}

core::Result<RunConfig> load_config(const std::string& path) {
  LoadedConfig loaded = load_config_file(path);
  if (loaded.errors.empty()) return std::move(loaded.config);
  std::string message;
  for (const auto& e : loaded.errors) {
    if (!message.empty()) message += "; ";
    message += e.key_path.empty() ? std::string("config") : e.key_path;
    if (e.line > 0) message += " (" + std::to_string(e.line) + ":" + std::to_string(e.column) + ")";
    message += ": " + e.message;
  }
  const auto& first = loaded.errors.front();
  return core::make_error(core::ErrorCode::Config, path, first.line, first.column, std::move(message));
}

std::string format_config_errors(const std::string& path, const std::vector<ConfigError>& errors) {
  std::string out;
  for (const auto& e : errors) {
    core::Error err{core::ErrorCode::Config, path, e.line, e.column,
                    e.key_path.empty() ? e.message : e.key_path + ": " + e.message};
    out += core::format_error(err);
    out += '\n';
  }
  return out;
}

void apply_cli_overrides(RunConfig& config, const std::vector<std::string>& inputs,
                         const std::string& out_dir, std::optional<int> threads) {
  if (!inputs.empty()) {
    config.inputs.roots.clear();
    for (const auto& in : inputs) config.inputs.roots.push_back({absolute_path(in), {}});
    std::erase_if(config.source.key_marks,
                  [](const auto& kv) { return kv.first.starts_with("inputs.roots"); });
  }
  if (!out_dir.empty()) {
    config.outputs.dir = absolute_path(out_dir);
    config.source.key_marks.erase("outputs.dir");
  }
  if (threads && *threads >= 0) config.run.threads = *threads;
}

std::vector<ConfigError> check_paths(const RunConfig& config) {
  std::vector<ConfigError> errors;
  auto at = [&](const std::string& key) {
    const auto it = config.source.key_marks.find(key);
    return it == config.source.key_marks.end() ? SourceMark{} : it->second;
  };
  auto add = [&](const std::string& key, std::string message) {
    const SourceMark m = at(key);
    errors.push_back({key, m.line, m.column, std::move(message)});
  };
  std::error_code ec;
  if (config.inputs.roots.empty())
    add("inputs.roots", "no input folders: set inputs.roots or pass --input");
  for (std::size_t i = 0; i < config.inputs.roots.size(); ++i) {
    const auto& root = config.inputs.roots[i];
    const std::string key = "inputs.roots[" + std::to_string(i) + "]";
    if (!fs::is_directory(root.path, ec)) add(key, "input folder '" + root.path + "' does not exist");
    if (!root.settings.asf_skeleton.empty() && !fs::is_regular_file(root.settings.asf_skeleton, ec))
      add(key + ".asf_skeleton", "ASF skeleton '" + root.settings.asf_skeleton + "' does not exist");
  }
  if (!config.inputs.clip.asf_skeleton.empty() &&
      !fs::is_regular_file(config.inputs.clip.asf_skeleton, ec))
    add("inputs.clip.asf_skeleton",
        "ASF skeleton '" + config.inputs.clip.asf_skeleton + "' does not exist");
  for (std::size_t i = 0; i < config.inputs.files.size(); ++i) {
    const auto& s = config.inputs.files[i].settings;
    if (!s.asf_skeleton.empty() && !fs::is_regular_file(s.asf_skeleton, ec))
      add("inputs.files[" + std::to_string(i) + "].asf_skeleton",
          "ASF skeleton '" + s.asf_skeleton + "' does not exist");
  }
  for (std::size_t i = 0; i < config.retarget.targets.size(); ++i) {
    const auto& t = config.retarget.targets[i];
    if (t.kind == TargetKind::File && !fs::is_regular_file(t.file, ec))
      add("retarget.targets[" + std::to_string(i) + "].file",
          "target skeleton '" + t.file + "' does not exist");
  }
  return errors;
}

ClipSettings resolve_clip_settings(const InputsConfig& inputs, std::size_t root_index,
                                   std::string_view path_in_root) {
  assert(root_index < inputs.roots.size());
  ClipSettings s = inputs.clip;
  overlay(s, inputs.roots[root_index].settings);
  for (const auto& f : inputs.files)
    if (glob_match(f.match, path_in_root)) overlay(s, f.settings);
  return s;
}

bool glob_match(std::string_view pattern, std::string_view path) {
  const auto pat = split(pattern);
  const auto text = split(path);
  return match_segments(pat, text);
}

std::string target_name(const TargetConfig& target, std::size_t index) {
  if (!target.name.empty()) return target.name;
  switch (target.kind) {
    case TargetKind::File: return fs::path(target.file).stem().string();
    case TargetKind::Preset: return target.preset;
    case TargetKind::Segments: return "segments-" + std::to_string(index);
    case TargetKind::Sample: return "sample-" + std::to_string(index);
  }
  return "target-" + std::to_string(index);
}

std::vector<std::string> known_key_paths() {
  std::vector<std::string> out;
  list_keys(kTopSchema, "", out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

const std::vector<std::string>& known_presets() {
  static const std::vector<std::string> presets{"identity",   "paper-table1", "uniform-60", "uniform-80", "uniform-120",
                                                "long-legs",  "short-legs",   "long-shins", "child"};
  return presets;
}

std::string_view to_string(InputFormat v) { return enum_name(kFormatNames, v); }
std::string_view to_string(Segment v) { return kSegmentNames[static_cast<int>(v)]; }
std::string_view to_string(RetargetMethod v) { return enum_name(kMethodNames, v); }
std::string_view to_string(GroundMatch v) { return enum_name(kGroundMatchNames, v); }
std::string_view to_string(Artefact v) { return enum_name(kArtefactNames, v); }
std::string_view to_string(ExrPixelType v) { return enum_name(kPixelTypeNames, v); }
std::string_view to_string(ExrCompression v) { return enum_name(kCompressionNames, v); }
std::string_view to_string(TargetKind v) {
  switch (v) {
    case TargetKind::File: return "file";
    case TargetKind::Segments: return "segments";
    case TargetKind::Preset: return "preset";
    case TargetKind::Sample: return "sample";
  }
  return "?";
}

std::optional<double> named_unit_m(std::string_view name) {
  for (const auto& u : kUnits)
    if (u.name == name) return u.metres;
  return std::nullopt;
}

}  // namespace footfall::pipeline
