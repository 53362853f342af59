#include "io/asf_amc/text_scan.h"

#include <charconv>
#include <cmath>

#include <fast_float/fast_float.h>

namespace footfall::io::asf_amc_detail {

NumberStatus parse_double(std::string_view token, double* out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  // fast_float follows std::from_chars, which rejects a leading '+'; files do write it.
  if (first != last && *first == '+') ++first;
  if (first == last) return NumberStatus::Bad;
  const fast_float::from_chars_result r = fast_float::from_chars(first, last, *out);
  if (r.ec != std::errc() || r.ptr != last) {
    // Out-of-range literals ("1e999") come back as errc::result_out_of_range: not finite.
    if (r.ec == std::errc::result_out_of_range && r.ptr == last) return NumberStatus::NonFinite;
    return NumberStatus::Bad;
  }
  return std::isfinite(*out) ? NumberStatus::Ok : NumberStatus::NonFinite;
}

bool parse_int64(std::string_view token, std::int64_t* out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  const std::from_chars_result r = std::from_chars(first, last, *out);
  return r.ec == std::errc() && r.ptr == last;
}

}  // namespace footfall::io::asf_amc_detail
