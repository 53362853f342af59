#include "pipeline/config_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/ascii.h"
#include "core/normalise.h"

namespace footfall::pipeline::config_detail {
namespace {

namespace fs = std::filesystem;

SourceMark mark_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.is_null() || m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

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

}  // namespace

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

void Reader::error(const std::string& path, const YAML::Node& at, std::string message, const YAML::Node& fallback) {
  SourceMark m = mark_of(at);
  if (m.line == 0 && fallback.IsDefined()) m = mark_of(fallback);
  if (m.line == 0) m = last_mark_;
  errors.push_back({path, m.line, m.column, std::move(message)});
}

void Reader::remember(const std::string& path, const YAML::Node& value, const YAML::Node& key) {
  SourceMark m = mark_of(value);
  if (m.line == 0) m = mark_of(key);
  if (m.line != 0) last_mark_ = m;
  if (source_) source_->key_marks[path] = m;
}

std::optional<std::vector<Entry>> Reader::mapping(const YAML::Node& node, const std::string& path,
                                                  std::span<const std::string_view> names,
                                                  const YAML::Node& key_node) {
  if (!node.IsMap()) {
    error(path, node, describe(path) + " must be a mapping of keys, found " + kind_of(node), key_node);
    return std::nullopt;
  }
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

std::optional<double> Reader::number(const Entry& e, const std::string& path, double min, double max, bool min_open) {
  const auto v = plain_scalar(e.value) ? parse_double(e.value.Scalar()) : std::nullopt;
  if (!v) {
    error(path, e.value, "expected a number, found " + kind_of(e.value), e.key_node);
    return std::nullopt;
  }
  if (!std::isfinite(*v)) {
    error(path, e.value, "must be a finite number, found '" + e.value.Scalar() + "'", e.key_node);
    return std::nullopt;
  }
  if (*v < min || *v > max || (min_open && *v == min)) {
    error(path, e.value, "must be " + core::range_text(min, max, min_open) + ", found " + e.value.Scalar(),
          e.key_node);
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> Reader::integer(const Entry& e, const std::string& path, std::int64_t min,
                                            std::int64_t max) {
  if (!plain_scalar(e.value)) {
    error(path, e.value, "expected an integer, found " + kind_of(e.value), e.key_node);
    return std::nullopt;
  }
  const std::string& s = e.value.Scalar();
  std::int64_t v = 0;
  const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const auto [p, ec] = std::from_chars(begin, s.data() + s.size(), v);
  const std::string range = "must be from " + std::to_string(min) + " to " + std::to_string(max) + ", found " + s;
  if (ec == std::errc::result_out_of_range) {
    error(path, e.value, range, e.key_node);
    return std::nullopt;
  }
  if (ec != std::errc() || p != s.data() + s.size() || s.empty()) {
    error(path, e.value, "expected an integer, found " + kind_of(e.value), e.key_node);
    return std::nullopt;
  }
  if (v < min || v > max) {
    error(path, e.value, range, e.key_node);
    return std::nullopt;
  }
  return v;
}

std::optional<bool> Reader::boolean(const Entry& e, const std::string& path) {
  if (plain_scalar(e.value)) {
    const std::string& s = e.value.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  error(path, e.value, "expected true or false, found " + kind_of(e.value), e.key_node);
  return std::nullopt;
}

std::optional<std::string> Reader::string(const Entry& e, const std::string& path, bool allow_empty) {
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

std::optional<double> Reader::number_or_auto(const Entry& e, const std::string& path, double min, double max) {
  if (plain_scalar(e.value) && !parse_double(e.value.Scalar())) {
    error(path, e.value, "expected auto or a number, found " + kind_of(e.value), e.key_node);
    return std::nullopt;
  }
  return number(e, path, min, max, true);
}

std::optional<double> Reader::unit(const Entry& e, const std::string& path) {
  if (plain_scalar(e.value)) {
    if (auto named = core::named_unit_m(e.value.Scalar())) return named;
    if (parse_double(e.value.Scalar())) return number(e, path, 0.0, 1000.0, true);
  }
  std::vector<std::string_view> names{"auto"};
  for (const auto& u : core::kNamedUnits) names.push_back(u.name);
  std::string msg = "unknown unit " + kind_of(e.value) + "; expected one of " + join(names) +
                    " or a number of metres per unit";
  if (e.value.IsScalar()) {
    const auto guess = closest(e.value.Scalar(), names);
    if (!guess.empty()) msg += " (did you mean '" + std::string(guess) + "'?)";
  }
  error(path, e.value, std::move(msg), e.key_node);
  return std::nullopt;
}

std::optional<core::LegJointMap> Reader::joint_map(const Entry& e, const std::string& path) {
  std::vector<std::string_view> roles(core::kLegJointRoles.begin(), core::kLegJointRoles.end());
  auto entries = mapping(e.value, path, roles, e.key_node);
  if (!entries) return std::nullopt;
  core::LegJointMap out;
  for (const auto& r : *entries) {
    if (is_auto(r.value)) continue;  // detected by name, as if absent
    if (auto name = string(r, join_path(path, r.key))) out[r.key] = *name;
  }
  return out;
}

void Reader::unknown_value(const YAML::Node& n, const YAML::Node& key_node, const std::string& path,
                           const std::vector<std::string_view>& names) {
  std::string msg = "unknown value " + kind_of(n) + "; expected one of " + join(names);
  if (n.IsScalar()) {
    const auto guess = closest(n.Scalar(), names);
    if (!guess.empty()) msg += " (did you mean '" + std::string(guess) + "'?)";
  }
  error(path, n, std::move(msg), key_node);
}

bool Reader::list_ok(const Entry& e, const std::string& path, const std::string& example) {
  if (!e.value.IsSequence()) {
    error(path, e.value, "expected a list, e.g. " + example + ", found " + kind_of(e.value), e.key_node);
    return false;
  }
  if (e.value.size() == 0) {
    error(path, e.value, "must list at least one value", e.key_node);
    return false;
  }
  return true;
}

std::optional<std::vector<std::string>> Reader::name_list(const Entry& e, const std::string& path,
                                                          const std::vector<std::string>& known) {
  if (!list_ok(e, path, "[" + (known.empty() ? std::string() : known[0]) + "]")) return std::nullopt;
  const std::vector<std::string_view> names(known.begin(), known.end());
  std::vector<std::string> out;
  bool ok = true;
  for (std::size_t i = 0; i < e.value.size(); ++i) {
    const std::string item_path = path + "[" + std::to_string(i) + "]";
    const YAML::Node n = e.value[i];
    if (!n.IsScalar() || std::find(known.begin(), known.end(), n.Scalar()) == known.end()) {
      unknown_value(n, e.value, item_path, names);
      ok = false;
    } else if (std::find(out.begin(), out.end(), n.Scalar()) != out.end()) {
      error(item_path, n, "'" + n.Scalar() + "' is listed twice", e.value);
      ok = false;
    } else {
      out.push_back(n.Scalar());
    }
  }
  return ok ? std::optional<std::vector<std::string>>(std::move(out)) : std::nullopt;
}

std::string Reader::resolve(const std::string& p) const {
  const fs::path path(p);
  return (path.is_absolute() ? path : fs::path(dir_) / path).lexically_normal().string();
}

std::string Reader::describe(const std::string& path) {
  return path.empty() ? std::string("the config") : "'" + path + "'";
}

std::string Reader::kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar:
      // A quoted scalar is a string even when it looks like a number or a boolean.
      return n.Tag() == "!" ? "the quoted string \"" + n.Scalar() + "\" (remove the quotes)" : "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

std::string Reader::number_text(double v) {
  char buf[32];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : std::string("?");
}

std::optional<double> Reader::parse_double(const std::string& s) {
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

bool Reader::is_integer_text(const std::string& s) {
  std::int64_t v = 0;
  const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const auto [p, ec] = std::from_chars(begin, s.data() + s.size(), v);
  return !s.empty() && p == s.data() + s.size() && (ec == std::errc() || ec == std::errc::result_out_of_range);
}

bool Reader::has_extension(const std::string& p, std::string_view ext) {
  return core::ascii_lowercase(fs::path(p).extension().string()) == ext;
}

}  // namespace footfall::pipeline::config_detail
