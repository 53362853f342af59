// Private to pipeline/config*.cpp: the YAML reader and the schema-table machinery that the
// config's sections (config_schema*.cpp) are written in. The reader collects every problem
// as a ConfigError with the key path and the 1-based line and column, and never throws.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/schema.h"
#include "pipeline/config.h"

namespace footfall::pipeline::config_detail {

struct Entry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};

class Reader {
 public:
  Reader(std::string dir, ConfigSource* source) : dir_(std::move(dir)), source_(source) {}

  std::vector<ConfigError> errors;

  // `at` is the node the error points to; fallback when that node has no position.
  void error(const std::string& path, const YAML::Node& at, std::string message,
             const YAML::Node& fallback = YAML::Node());
  void remember(const std::string& path, const YAML::Node& value, const YAML::Node& key);

  // The entries of a mapping whose keys are all in `names`; reports a non-mapping, unknown
  // (with "did you mean"), duplicate and non-scalar keys. nullopt when node is no mapping.
  std::optional<std::vector<Entry>> mapping(const YAML::Node& node, const std::string& path,
                                            std::span<const std::string_view> names,
                                            const YAML::Node& key_node = YAML::Node());

  std::optional<double> number(const Entry& e, const std::string& path, double min, double max,
                               bool min_open = false);
  template <typename T>
  std::optional<double> number(const Entry& e, const std::string& path, const core::NumberField<T>& f) {
    return number(e, path, f.min, f.max, f.min_open);
  }
  std::optional<std::int64_t> integer(const Entry& e, const std::string& path, std::int64_t min,
                                      std::int64_t max);
  std::optional<bool> boolean(const Entry& e, const std::string& path);
  std::optional<std::string> string(const Entry& e, const std::string& path, bool allow_empty = false);
  // "auto" or a number in (min, max].
  std::optional<double> number_or_auto(const Entry& e, const std::string& path, double min, double max);
  std::optional<double> unit(const Entry& e, const std::string& path);
  std::optional<core::LegJointMap> joint_map(const Entry& e, const std::string& path);

  bool is_auto(const YAML::Node& n) const { return plain_scalar(n) && n.Scalar() == "auto"; }
  bool plain_scalar(const YAML::Node& n) const { return n.IsScalar() && n.Tag() != "!"; }

  template <typename E>
  std::optional<E> enumeration(const YAML::Node& n, const YAML::Node& key_node, const std::string& path,
                               std::span<const core::EnumName<E>> table, std::string_view extra = {}) {
    if (n.IsScalar())
      if (auto v = core::parse_enum(table, n.Scalar())) return v;
    std::vector<std::string_view> names;
    if (!extra.empty()) names.push_back(extra);
    for (const auto& t : table) names.push_back(t.name);
    unknown_value(n, key_node, path, names);
    return std::nullopt;
  }

  // A list of distinct enum values, not empty.
  template <typename E>
  std::optional<std::vector<E>> enum_list(const Entry& e, const std::string& path,
                                          std::span<const core::EnumName<E>> table) {
    if (!list_ok(e, path, "[" + std::string(table[0].name) + "]")) return std::nullopt;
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

  // A list of distinct names, each one of known, not empty.
  std::optional<std::vector<std::string>> name_list(const Entry& e, const std::string& path,
                                                    const std::vector<std::string>& known);

  // An absolute, lexically normal path: p against the config's folder.
  std::string resolve(const std::string& p) const;

  static std::string join_path(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }
  static std::string describe(const std::string& path);
  static std::string kind_of(const YAML::Node& n);
  static std::string number_text(double v);
  static std::optional<double> parse_double(const std::string& s);
  static bool is_integer_text(const std::string& s);
  static bool has_extension(const std::string& p, std::string_view ext);

 private:
  void unknown_value(const YAML::Node& n, const YAML::Node& key_node, const std::string& path,
                     const std::vector<std::string_view>& names);
  bool list_ok(const Entry& e, const std::string& path, const std::string& example);

  std::string dir_;
  ConfigSource* source_;
  SourceMark last_mark_{};
};

// ---------------------------------------------------------------------------------------
// Schema tables: one row per key, with its parser and its emitter.

struct EmitOptions {
  bool with_paths = true;  // false: the fingerprint's form (no root paths, dir or run)
};

template <typename T>
struct Field {
  std::string_view name;
  void (*parse)(Reader&, const Entry&, const std::string& path, T&);
  void (*emit)(YAML::Emitter&, const T&, const EmitOptions&);
  // Whether the key is written (nullptr: always).
  bool (*emitted)(const T&, const EmitOptions&) = nullptr;
  // Key paths below this key, for known_key_paths (nullptr: a leaf).
  void (*keys)(const std::string& path, std::vector<std::string>& out) = nullptr;
};

template <typename T, std::size_t N>
constexpr bool complete(const Field<T> (&table)[N]) {
  for (const Field<T>& f : table)
    if (f.name.empty() || f.parse == nullptr || f.emit == nullptr) return false;
  return true;
}

template <typename T>
std::vector<std::string_view> names_of(std::span<const Field<T>> table, std::vector<std::string_view> names = {}) {
  for (const Field<T>& f : table) names.push_back(f.name);
  return names;
}

template <typename T>
bool parse_entry(Reader& r, const Entry& e, const std::string& path, std::span<const Field<T>> table, T& dest) {
  for (const Field<T>& f : table) {
    if (f.name == e.key) {
      f.parse(r, e, path, dest);
      return true;
    }
  }
  return false;
}

// Reads a mapping of the table's keys into dest; returns its entries (nullopt: no mapping).
template <typename T>
std::optional<std::vector<Entry>> read_fields(Reader& r, const YAML::Node& node, const std::string& path,
                                              std::span<const Field<T>> table, T& dest,
                                              const YAML::Node& key_node = YAML::Node()) {
  auto entries = r.mapping(node, path, names_of(table), key_node);
  if (!entries) return std::nullopt;
  for (const Entry& e : *entries) parse_entry(r, e, Reader::join_path(path, e.key), table, dest);
  return entries;
}

template <typename T>
void emit_entries(YAML::Emitter& out, std::span<const Field<T>> table, const T& v, const EmitOptions& o) {
  for (const Field<T>& f : table) {
    if (f.emitted && !f.emitted(v, o)) continue;
    out << YAML::Key << std::string(f.name) << YAML::Value;
    f.emit(out, v, o);
  }
}

template <typename T>
void emit_fields(YAML::Emitter& out, std::span<const Field<T>> table, const T& v, const EmitOptions& o) {
  out << YAML::BeginMap;
  emit_entries(out, table, v, o);
  out << YAML::EndMap;
}

template <typename T>
void list_fields(std::span<const Field<T>> table, const std::string& prefix, std::vector<std::string>& out) {
  for (const Field<T>& f : table) {
    const std::string path = Reader::join_path(prefix, f.name);
    out.push_back(path);
    if (f.keys) f.keys(path, out);
  }
}

inline bool has(const std::vector<Entry>& entries, std::string_view key) {
  return std::any_of(entries.begin(), entries.end(), [&](const Entry& e) { return e.key == key; });
}

// ----- scalar emitters

inline std::string num(double v) { return Reader::number_text(v); }
inline void emit_num(YAML::Emitter& out, double v) { out << num(v); }
inline void emit_opt(YAML::Emitter& out, const std::optional<double>& v, const char* unset) {
  if (v) emit_num(out, *v);
  else out << unset;
}
inline void emit_str(YAML::Emitter& out, const std::string& s) { out << YAML::DoubleQuoted << s; }
inline void emit_bool(YAML::Emitter& out, bool b) { out << (b ? "true" : "false"); }
template <typename E>
void emit_enum_list(YAML::Emitter& out, std::span<const core::EnumName<E>> table, const std::vector<E>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (E v : values) out << std::string(core::enum_name(table, v));
  out << YAML::EndSeq;
}
inline void emit_joint_map(YAML::Emitter& out, const core::LegJointMap& map) {
  out << YAML::Flow << YAML::BeginMap;
  for (const auto& [role, joint] : map) out << YAML::Key << role << YAML::Value << YAML::DoubleQuoted << joint;
  out << YAML::EndMap;
}
inline void list_roles(const std::string& path, std::vector<std::string>& out) {
  for (std::string_view role : core::kLegJointRoles) out.push_back(path + "." + std::string(role));
}


// The input sections' tables (config_schema_inputs.cpp).
std::span<const Field<InputsConfig>> inputs_fields();
std::span<const Field<NormaliseConfig>> normalise_fields();
// The outputs, run and limits tables (config_schema_outputs.cpp).
std::span<const Field<OutputsConfig>> outputs_fields();
std::span<const Field<RunOptions>> run_fields();
std::span<const Field<LimitsConfig>> limits_fields();

// The config as YAML through yaml-cpp's emitter; with_paths = false is the fingerprint's
// form (root paths ".", no outputs.dir, no run section).
std::string canonical_yaml(const RunConfig& config, bool with_paths);

// Suggestion for an unknown word: the closest candidate within a small edit distance, or "".
std::string_view closest(std::string_view word, std::span<const std::string_view> candidates);
std::string join(std::span<const std::string_view> words);

}  // namespace footfall::pipeline::config_detail
