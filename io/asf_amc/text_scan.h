// Line and token scanning shared by the ASF and AMC readers (internal to io/asf_amc).
//
// Both formats are line-oriented and whitespace-separated. Lines end in "\n" or "\r\n"
// (CMU files use CRLF); a '\r' anywhere else counts as whitespace. Lines and columns are
// 1-based byte positions, so errors can say path:line:column.
#pragma once

#include "core/ascii.h"
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace footfall::io::asf_amc_detail {

constexpr bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Yields the lines of a text one by one, without their line ending.
class LineReader {
 public:
  // A UTF-8 byte order mark at the start is skipped (columns on line 1 count after it).
  explicit LineReader(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }

  // The next line; false at the end of the text.
  bool next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    const size_t end = text_.find('\n', pos_);
    const size_t stop = end == std::string_view::npos ? text_.size() : end;
    *line = text_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_number_;
    return true;
  }
  // 1-based number of the line last returned by next(), 0 before the first.
  int line_number() const { return line_number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_number_ = 0;
};

struct Token {
  std::string_view text;
  int column = 0;  // 1-based byte column of the token's first character
};

// Cuts the next whitespace-separated token from line, starting at *pos; false when only
// whitespace is left. *pos moves past the token.
inline bool next_token(std::string_view line, size_t* pos, Token* out) {
  size_t i = *pos;
  while (i < line.size() && is_space(line[i])) ++i;
  if (i >= line.size()) {
    *pos = i;
    return false;
  }
  const size_t start = i;
  while (i < line.size() && !is_space(line[i])) ++i;
  out->text = line.substr(start, i - start);
  out->column = static_cast<int>(start) + 1;
  *pos = i;
  return true;
}

// True when the first non-space character of line is '#' (a comment line) or the line is
// blank.
inline bool is_blank_or_comment(std::string_view line) {
  for (char c : line) {
    if (is_space(c)) continue;
    return c == '#';
  }
  return true;
}

enum class NumberStatus { Ok, Bad, NonFinite };

// Parses a whole token as a decimal floating-point number (an optional leading '+' is
// accepted). Bad when any character is left over; NonFinite for inf/nan spellings, with
// *out set to the parsed value.
NumberStatus parse_double(std::string_view token, double* out);

// Parses a whole token as a decimal integer with optional sign. False on anything else,
// including values outside int64.
bool parse_int64(std::string_view token, std::int64_t* out);

// ASCII case-insensitive equality (core/ascii.h).
using core::equals_ignore_case;

}  // namespace footfall::io::asf_amc_detail
