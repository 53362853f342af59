#include "core/schema.h"

#include <charconv>

namespace footfall::core {
namespace {

std::string shortest(double v) {
  char buf[32];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : std::string("?");
}

}  // namespace

std::string range_text(double min, double max, bool min_open) {
  return std::string(min_open ? "greater than " : "at least ") + shortest(min) + " and at most " + shortest(max);
}

}  // namespace footfall::core
