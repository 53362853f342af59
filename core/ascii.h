// ASCII case folding for the names and keywords of file formats, configs and command lines.
//
// Locale-independent on purpose: std::tolower follows the C locale, and a reader must not
// parse a file differently because a user's program set another one. Bytes outside A-Z
// (UTF-8 included) are left as they are.
#pragma once

#include <string>
#include <string_view>

namespace footfall::core {

constexpr char ascii_lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

constexpr bool equals_ignore_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (ascii_lower(a[i]) != ascii_lower(b[i])) return false;
  }
  return true;
}

inline std::string ascii_lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = ascii_lower(c);
  return out;
}

}  // namespace footfall::core
