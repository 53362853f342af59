// Private to io/report: the JSON forms of the report records, each written and read by one
// schema function (visit_*) that a writer and a reader both walk, so the two cannot drift.
// Not a public header: it exposes nlohmann::json, which io links privately.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/clip_stats.h"
#include "core/error.h"
#include "core/retarget.h"
#include "core/schema.h"

namespace footfall::io::report_json {

using json = nlohmann::json;

// What a reader found wrong: the key path ("retarget.flags.sliding.share") and why.
struct SchemaError {
  std::string key;
  std::string message;
};

// Builds a JSON object from a schema function.
class Writer {
 public:
  void field(const char* key, const double& v) { j_[key] = v; }
  void field(const char* key, const int& v) { j_[key] = v; }
  void field(const char* key, const std::int64_t& v) { j_[key] = v; }
  void field(const char* key, const std::uint64_t& v) { j_[key] = v; }
  void field(const char* key, const std::string& v) { j_[key] = v; }
  void field(const char* key, const std::vector<std::string>& v) { j_[key] = v; }
  void field(const char* key, const core::ErrorCode& v) { j_[key] = std::string(core::error_code_name(v)); }
  // A value derived from the others (written for readers of the file, never read back).
  template <class F>
  void computed(const char* key, F&& value) {
    j_[key] = value();
  }
  // null when unset.
  void nullable(const char* key, const std::optional<double>& v) { j_[key] = v ? json(*v) : json(nullptr); }
  // An enum by its name in names (core/schema.h), or null when unset.
  template <class E, std::size_t N>
  void enumeration(const char* key, const E& v, const core::EnumName<E> (&names)[N]) {
    j_[key] = std::string(core::enum_name<E>(names, v));
  }
  template <class E, std::size_t N>
  void nullable_enumeration(const char* key, const std::optional<E>& v, const core::EnumName<E> (&names)[N]) {
    j_[key] = v ? json(std::string(core::enum_name<E>(names, *v))) : json(nullptr);
  }
  template <class F>
  void object(const char* key, F&& f) {
    Writer w;
    f(w);
    j_[key] = std::move(w.j_);
  }
  // An object present only when o is set.
  template <class T, class F>
  void optional_object(const char* key, const std::optional<T>& o, F&& f) {
    if (o) object(key, [&](Writer& w) { f(w, *o); });
  }
  // Fields present only when o is set, in this object (marker: the key that says they are).
  template <class T, class F>
  void optional_group(const char* /*marker*/, const std::optional<T>& o, F&& f) {
    if (o) f(*this, *o);
  }
  template <class T, class F>
  void array(const char* key, const std::vector<T>& items, F&& f) {
    json a = json::array();
    for (const T& item : items) {
      Writer w;
      f(w, item);
      a.push_back(std::move(w.j_));
    }
    j_[key] = std::move(a);
  }
  // An array present only when it has items.
  template <class T, class F>
  void optional_array(const char* key, const std::vector<T>& items, F&& f) {
    if (!items.empty()) array(key, items, f);
  }
  json& result() { return j_; }

 private:
  json j_ = json::object();
};

// Reads a JSON object through the same schema function. Every key it names must be
// present with the right type, and the object may hold no other key; the first problem
// throws SchemaError.
class Reader {
 public:
  Reader(const json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (!j_.is_object()) fail("", "expected an object");
  }
  void field(const char* key, double& v) {
    const json& x = get(key);
    if (!x.is_number()) fail(key, "expected a number");
    v = x.get<double>();
  }
  void field(const char* key, int& v) {
    const std::int64_t x = integer(key);
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) fail(key, "out of range");
    v = static_cast<int>(x);
  }
  void field(const char* key, std::int64_t& v) { v = integer(key); }
  void field(const char* key, std::uint64_t& v) {
    const json& x = get(key);
    if (!x.is_number_unsigned()) fail(key, "expected a non-negative integer");
    v = x.get<std::uint64_t>();
  }
  void field(const char* key, std::string& v) {
    const json& x = get(key);
    if (!x.is_string()) fail(key, "expected a string");
    v = x.get<std::string>();
  }
  void field(const char* key, std::vector<std::string>& v) {
    const json& x = get(key);
    if (!x.is_array()) fail(key, "expected an array of strings");
    v.clear();
    for (const json& item : x) {
      if (!item.is_string()) fail(key, "expected an array of strings");
      v.push_back(item.get<std::string>());
    }
  }
  void field(const char* key, core::ErrorCode& v) {
    const json& x = get(key);
    // ErrorCode runs from 0 to Internal, its last value (core/error.h).
    for (int c = 0; x.is_string() && c <= static_cast<int>(core::ErrorCode::Internal); ++c) {
      if (core::error_code_name(static_cast<core::ErrorCode>(c)) == x.get_ref<const std::string&>()) {
        v = static_cast<core::ErrorCode>(c);
        return;
      }
    }
    fail(key, "expected an error code core names");
  }
  template <class F>
  void computed(const char* key, F&&) {
    if (!get(key).is_string()) fail(key, "expected a string");
  }
  void nullable(const char* key, std::optional<double>& v) {
    const json& x = get(key);
    if (x.is_null()) {
      v.reset();
    } else if (x.is_number()) {
      v = x.get<double>();
    } else {
      fail(key, "expected a number or null");
    }
  }
  template <class E, std::size_t N>
  void enumeration(const char* key, E& v, const core::EnumName<E> (&names)[N]) {
    v = named<E>(key, get(key), names);
  }
  template <class E, std::size_t N>
  void nullable_enumeration(const char* key, std::optional<E>& v, const core::EnumName<E> (&names)[N]) {
    const json& x = get(key);
    v.reset();
    if (!x.is_null()) v = named<E>(key, x, names);
  }
  template <class F>
  void object(const char* key, F&& f) {
    Reader r(get(key), path(key) + ".");
    f(r);
    r.finish();
  }
  template <class T, class F>
  void optional_object(const char* key, std::optional<T>& o, F&& f) {
    o.reset();
    if (!j_.contains(key)) return;
    o.emplace();
    object(key, [&](Reader& r) { f(r, *o); });
  }
  template <class T, class F>
  void optional_group(const char* marker, std::optional<T>& o, F&& f) {
    o.reset();
    if (!j_.contains(marker)) return;
    o.emplace();
    f(*this, *o);
  }
  template <class T, class F>
  void array(const char* key, std::vector<T>& items, F&& f) {
    const json& a = get(key);
    if (!a.is_array()) fail(key, "expected an array");
    items.clear();
    items.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      Reader r(a[i], path(key) + "[" + std::to_string(i) + "].");
      f(r, items.emplace_back());
      r.finish();
    }
  }
  template <class T, class F>
  void optional_array(const char* key, std::vector<T>& items, F&& f) {
    items.clear();
    if (j_.contains(key)) array(key, items, f);
  }
  // Every key of the object was read.
  void finish() const {
    if (read_ == j_.size()) return;
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (std::find(keys_.begin(), keys_.end(), it.key()) == keys_.end()) fail(it.key().c_str(), "unknown key");
    }
  }

 private:
  const json& get(const char* key) {
    auto it = j_.find(key);
    if (it == j_.end()) fail(key, "missing");
    ++read_;
    keys_.emplace_back(key);
    return *it;
  }
  std::int64_t integer(const char* key) {
    const json& x = get(key);
    if (!x.is_number_integer()) fail(key, "expected an integer");
    if (x.is_number_unsigned() && x.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      fail(key, "out of range");
    }
    return x.get<std::int64_t>();
  }
  template <class E, std::size_t N>
  E named(const char* key, const json& x, const core::EnumName<E> (&names)[N]) const {
    const auto v = x.is_string() ? core::parse_enum<E>(names, x.get_ref<const std::string&>()) : std::nullopt;
    if (!v) fail(key, "expected one of " + core::enum_names_text<E>(names));
    return *v;
  }
  std::string path(const char* key) const { return where_ + key; }
  [[noreturn]] void fail(const char* key, const std::string& message) const {
    std::string k = path(key);
    if (!k.empty() && k.back() == '.') k.pop_back();
    throw SchemaError{k, message};
  }

  const json& j_;
  std::string where_;
  std::size_t read_ = 0;
  std::vector<std::string> keys_;
};

// ---------------------------------------------------------------------------------------
// The stats record (docs/formats.md, "stats.json"). S is T or const T.

template <class V, class S>
void visit_flag(V& v, S& f) {
  v.field("frames", f.frames);
  v.field("share", f.share);
}

template <class V, class S>
void visit_quantity(V& v, S& q) {
  v.field("samples", q.samples);
  v.field("mean", q.mean);
  v.field("p99", q.p99);
  v.field("max", q.max);
}

template <class V, class S>
void visit_metrics(V& v, S& m) {
  v.field("frames", m.num_frames);
  v.field("frame_time_s", m.frame_time_s);
  v.field("scale", m.scale);
  v.object("flags", [&](V& w) {
    w.object("penetration", [&](V& x) { visit_flag(x, m.penetration); });
    w.object("floating", [&](V& x) { visit_flag(x, m.floating); });
    w.object("sliding", [&](V& x) { visit_flag(x, m.sliding); });
    w.object("drift", [&](V& x) { visit_flag(x, m.drift); });
    w.object("distorted", [&](V& x) { visit_flag(x, m.distorted); });
  });
  v.object("quantities", [&](V& w) {
    w.object("penetration_m", [&](V& x) { visit_quantity(x, m.penetration_m); });
    w.object("floating_m", [&](V& x) { visit_quantity(x, m.floating_m); });
    w.object("sliding_m_s", [&](V& x) { visit_quantity(x, m.sliding_m_s); });
    w.object("drift_m", [&](V& x) { visit_quantity(x, m.drift_m); });
  });
  v.object("published", [&](V& w) {
    w.field("foot_skating_ratio", m.published.foot_skating_ratio);
    w.field("penetrate_mm", m.published.penetrate_mm);
    w.field("float_mm", m.published.float_mm);
    w.field("skate_mm", m.published.skate_mm);
    w.field("phys_err_mm", m.published.phys_err_mm);
    w.field("foot_skating_ratio_leg_scaled", m.published.foot_skating_ratio_leg_scaled);
    w.field("skate_leg_scaled_mm", m.published.skate_leg_scaled_mm);
    w.field("skate_planted_leg_scaled_mm", m.published.skate_planted_leg_scaled_mm);
  });
  v.nullable("root_path_ratio", m.root_path_ratio);
  v.nullable("foot_path_ratio", m.foot_path_ratio);
  v.object("contact_frames", [&](V& w) {
    w.field("left", m.contact_frames[0]);
    w.field("right", m.contact_frames[1]);
  });
}

template <class V, class S>
void visit_invariants(V& v, S& s) {
  v.field("frames", s.frames);
  v.field("unreachable_frames", s.unreachable_frames);
  v.field("unreachable_leg_frames", s.unreachable_leg_frames);
  v.field("max_direction_error_deg", s.max_direction_error_deg);
  v.field("mean_direction_error_deg", s.mean_direction_error_deg);
  v.field("max_direction_error_all_deg", s.max_direction_error_all_deg);
  v.field("max_length_ratio_error", s.max_length_ratio_error);
  v.field("max_foot_orientation_error_deg", s.max_foot_orientation_error_deg);
  v.field("mean_foot_orientation_error_deg", s.mean_foot_orientation_error_deg);
  v.field("source_min_toe_height_m", s.source_min_toe_height_m);
  v.field("target_min_toe_height_m", s.target_min_toe_height_m);
  v.field("source_knee_peak_acceleration_deg_s2", s.source_knee_peak_acceleration_deg_s2);
  v.field("source_knee_p99_acceleration_deg_s2", s.source_knee_p99_acceleration_deg_s2);
  v.field("target_knee_peak_acceleration_deg_s2", s.target_knee_peak_acceleration_deg_s2);
  v.field("target_knee_p99_acceleration_deg_s2", s.target_knee_p99_acceleration_deg_s2);
}

template <class V, class S>
void visit_lock(V& v, S& s) {
  v.field("leg_frames", s.leg_frames);
  v.field("held_leg_frames", s.held_leg_frames);
  v.field("released_frames", s.released_frames);
  v.field("released_leg_frames", s.released_leg_frames);
  v.field("max_turn_deg", s.max_turn_deg);
  v.field("p99_turn_deg", s.p99_turn_deg);
}

// The record without its schema_version (a stats.json document starts with it; the rows of
// a clip.json share the entry's).
template <class V, class S>
void visit_stats(V& v, S& s) {
  v.field("clip", s.subject.clip);
  v.field("input", s.subject.input);
  v.field("input_sha256", s.subject.input_sha256);
  v.object("target", [&](V& w) {
    w.field("name", s.subject.target_name);
    w.field("spec", s.subject.target_spec);
  });
  v.enumeration("method", s.method, core::kRetargetMethodNames);
  v.nullable_enumeration("ground_match", s.ground_match, core::kGroundMatchNames);
  v.field("ground_height_m", s.ground_height_m);
  v.field("scale", s.scale);
  v.field("ground_delta_m", s.ground_delta_m);
  v.field("unreachable_frames", s.unreachable_frames);
  v.field("source_leg_m", s.source_leg_m);
  v.field("target_leg_m", s.target_leg_m);
  v.object("source", [&](V& w) { visit_metrics(w, s.source); });
  v.object("retarget", [&](V& w) { visit_metrics(w, s.retarget); });
  v.object("invariants", [&](V& w) { visit_invariants(w, s.invariants); });
  v.optional_object("lock", s.lock, [](V& w, auto& l) { visit_lock(w, l); });
}

// Reads and checks the document's schema_version (kSchemaVersion; throws SchemaError).
void read_schema_version(Reader& r);
void write_schema_version(Writer& w);
// Syntax errors (file = path): a parse failure at its line and column in text; a schema
// failure naming its key.
core::Error parse_error(const std::string& path, std::string_view text, const json::parse_error& e);
core::Error schema_error(const std::string& path, const std::string& what, const SchemaError& e);

// A document: schema_version, then what write adds; one-space indent, "\n" at the end.
template <class F>
std::string format_document(F&& write) {
  Writer w;
  write_schema_version(w);
  write(w);
  return w.result().dump(1) + "\n";
}

// Reads a document through read(Reader&, T&) after its schema_version; what: the
// record's name in messages ("stats record").
template <class T, class F>
core::Result<T> parse_document(std::string_view text, const std::string& path, const char* what, F&& read) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    return parse_error(path, text, e);
  }
  try {
    T out;
    Reader r(j, "");
    read_schema_version(r);
    read(r, out);
    r.finish();
    return out;
  } catch (const SchemaError& e) {
    return schema_error(path, what, e);
  }
}

}  // namespace footfall::io::report_json
