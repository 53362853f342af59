// What users type, defined once: the spellings of core's enums and the names and ranges of
// the numbers a config or a command line may set.
//
// Each enum that users type has one table {value, name} next to its declaration, and each
// settable group of numbers (metric thresholds, a sample spec) one table of NumberField;
// every command, the config and the Python bindings read them through these helpers.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace footfall::core {

template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

// The name of v in table; "?" when v is not listed (a bug: every value has a name).
template <typename E>
constexpr std::string_view enum_name(std::span<const EnumName<E>> table, E v) {
  for (const EnumName<E>& e : table)
    if (e.value == v) return e.name;
  return "?";
}

// The value named text (exact, case-sensitive), or nullopt.
template <typename E>
constexpr std::optional<E> parse_enum(std::span<const EnumName<E>> table, std::string_view text) {
  for (const EnumName<E>& e : table)
    if (e.name == text) return e.value;
  return std::nullopt;
}

// "a, b, c" (for messages and --help).
template <typename E>
std::string enum_names_text(std::span<const EnumName<E>> table, std::string_view separator = ", ") {
  std::string out;
  for (const EnumName<E>& e : table) {
    if (!out.empty()) out += separator;
    out += e.name;
  }
  return out;
}

// A settable double member of T: its name (as configs spell it), the member, and its
// valid range (min < value when min_open, else min <= value; value <= max).
template <typename T>
struct NumberField {
  std::string_view name;
  double T::*member;
  double min;
  double max;
  bool min_open = false;
};

template <typename T>
constexpr bool in_range(const NumberField<T>& f, double v) {
  return v == v && (f.min_open ? v > f.min : v >= f.min) && v <= f.max;
}

// "greater than 0 and at most 10" / "at least 0 and at most 1".
std::string range_text(double min, double max, bool min_open);

}  // namespace footfall::core
