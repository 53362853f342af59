// A small .npy writer rather than xtensor's xnpy.hpp: xnpy writes numeric dtypes only
// (its map_type() has no unicode 'U' type), and the npz artefact's names, paths and hashes
// are text that numpy should give back as str without pickling. One writer for every dtype
// keeps the header rules in one place.
#include "io/npz/npy.h"

#include <bit>
#include <cassert>
#include <cstring>
#include <functional>
#include <numeric>

#include <fmt/format.h>

namespace footfall::io {
namespace {

static_assert(std::endian::native == std::endian::little, "the .npy data is written as the host's bytes");

constexpr std::string_view kMagic{"\x93NUMPY", 6};

[[maybe_unused]] std::int64_t element_count(const std::vector<std::int64_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::int64_t{1}, std::multiplies<>());
}

template <typename T>
NpyArray numeric(std::string name, std::string descr, std::vector<std::int64_t> shape, std::span<const T> values) {
  assert(element_count(shape) == static_cast<std::int64_t>(values.size()));
  NpyArray a{std::move(name), std::move(descr), std::move(shape), {}};
  a.data.resize(values.size_bytes());
  if (!values.empty()) std::memcpy(a.data.data(), values.data(), values.size_bytes());
  return a;
}

// UTF-8 -> code points; an invalid or truncated sequence gives U+FFFD for its first byte.
std::u32string decode_utf8(std::string_view s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    char32_t cp = n == 1 ? b : n == 2 ? (b & 0x1Fu) : n == 3 ? (b & 0x0Fu) : (b & 0x07u);
    bool ok = n > 0 && i + static_cast<std::size_t>(n) <= s.size();
    for (int k = 1; ok && k < n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      ok = (c >> 6) == 0x2;
      cp = (cp << 6) | (c & 0x3Fu);
    }
    // Overlong forms, surrogates and values past U+10FFFF are not characters.
    constexpr char32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    ok = ok && cp >= kMin[n] && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    out.push_back(ok ? cp : U'\uFFFD');
    i += ok ? static_cast<std::size_t>(n) : 1;
  }
  return out;
}

std::string header_text(const NpyArray& a) {
  std::string shape = "(";
  for (std::size_t i = 0; i < a.shape.size(); ++i) shape += fmt::format("{}{}", i ? ", " : "", a.shape[i]);
  if (a.shape.size() == 1) shape += ",";
  shape += ")";
  std::string dict = "{'descr': '" + a.descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  // magic (6) + version (2) + length (2) + dict + padding + '\n' = a multiple of 64.
  const std::size_t unpadded = kMagic.size() + 4 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  return dict;
}

core::Error bad(const std::string& path, std::string what) {
  return core::make_error(core::ErrorCode::Syntax, path, 0, 0, "not a float32 .npy file Footfall writes: " + what);
}

}  // namespace

NpyArray npy_float32(std::string name, std::vector<std::int64_t> shape, std::span<const float> values) {
  return numeric<float>(std::move(name), "<f4", std::move(shape), values);
}
NpyArray npy_float64(std::string name, std::vector<std::int64_t> shape, std::span<const double> values) {
  return numeric<double>(std::move(name), "<f8", std::move(shape), values);
}
NpyArray npy_int32(std::string name, std::vector<std::int64_t> shape, std::span<const std::int32_t> values) {
  return numeric<std::int32_t>(std::move(name), "<i4", std::move(shape), values);
}
NpyArray npy_bool(std::string name, std::vector<std::int64_t> shape, std::span<const std::uint8_t> values) {
  NpyArray a = numeric<std::uint8_t>(std::move(name), "|b1", std::move(shape), values);
  for (char& c : a.data) c = c ? 1 : 0;
  return a;
}
NpyArray npy_scalar_float64(std::string name, double value) {
  return npy_float64(std::move(name), {}, std::span<const double>(&value, 1));
}

NpyArray npy_strings(std::string name, std::span<const std::string> values) {
  std::vector<std::u32string> text;
  std::size_t width = 1;
  for (const std::string& v : values) {
    text.push_back(decode_utf8(v));
    width = std::max(width, text.back().size());
  }
  NpyArray a{std::move(name), fmt::format("<U{}", width), {static_cast<std::int64_t>(values.size())}, {}};
  a.data.assign(values.size() * width * sizeof(char32_t), '\0');  // shorter strings: NUL-padded
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (!text[i].empty()) std::memcpy(&a.data[i * width * sizeof(char32_t)], text[i].data(), text[i].size() * sizeof(char32_t));
  }
  return a;
}

NpyArray npy_string(std::string name, std::string_view value) {
  const std::string one(value);
  NpyArray a = npy_strings(std::move(name), std::span<const std::string>(&one, 1));
  a.shape.clear();
  return a;
}

std::string encode_npy(const NpyArray& a) {
  const std::string header = header_text(a);
  assert(header.size() <= 0xFFFF);  // shapes and dtypes Footfall writes are far shorter
  std::string out;
  out.reserve(kMagic.size() + 4 + header.size() + a.data.size());
  out += kMagic;
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xFF);
  out += static_cast<char>((header.size() >> 8) & 0xFF);
  out += header;
  out += a.data;
  return out;
}

core::Result<NpyFloat32> decode_npy_float32(std::string_view bytes, const std::string& path) {
  if (bytes.size() < kMagic.size() + 4 || bytes.substr(0, kMagic.size()) != kMagic) return bad(path, "no .npy magic");
  if (bytes[6] != '\x01' || bytes[7] != '\x00') return bad(path, "format version is not 1.0");
  const std::size_t len = static_cast<unsigned char>(bytes[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
  if (bytes.size() < 10 + len) return bad(path, "the header runs past the end");
  const std::string_view header = bytes.substr(10, len);
  constexpr std::string_view kStart = "{'descr': '<f4', 'fortran_order': False, 'shape': (";
  if (header.substr(0, kStart.size()) != kStart) return bad(path, "header '" + std::string(header.substr(0, 60)) + "'");
  NpyFloat32 out;
  const std::string_view data = bytes.substr(10 + len);
  const std::uint64_t max_values = data.size() / sizeof(float);
  std::uint64_t n = 1;  // the product of the shape so far, kept at most max_values + 1
  std::size_t i = kStart.size();
  while (i < header.size() && header[i] != ')') {
    std::int64_t v = 0;
    std::size_t digits = 0;
    for (; i < header.size() && header[i] >= '0' && header[i] <= '9' && digits < 12; ++i, ++digits) v = v * 10 + (header[i] - '0');
    if (digits == 0 || digits == 12) return bad(path, "a shape entry is not a count");
    out.shape.push_back(v);
    n = v == 0 ? 0 : (n > max_values / static_cast<std::uint64_t>(v) ? max_values + 1 : n * static_cast<std::uint64_t>(v));
    if (i < header.size() && header[i] == ',') ++i;
    if (i < header.size() && header[i] == ' ') ++i;
  }
  if (header.substr(i, 4) != "), }") return bad(path, "the header's shape does not close");
  if (n > max_values || data.size() != n * sizeof(float)) {
    return bad(path, fmt::format("{} data bytes for a shape of {} dimensions", data.size(), out.shape.size()));
  }
  out.values.resize(static_cast<std::size_t>(n));
  if (n > 0) std::memcpy(out.values.data(), data.data(), data.size());
  return out;
}

}  // namespace footfall::io
