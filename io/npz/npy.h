// NumPy's .npy array format (version 1.0, the format numpy.save writes), and the arrays the
// .npz archives of io/npz/npz.h hold. https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html
//
// A file is the magic "\x93NUMPY", the version (1, 0), a little-endian uint16 header length,
// the header: an ASCII Python dict literal {'descr': ..., 'fortran_order': False, 'shape':
// (...), } padded with spaces and ended by '\n' so that the data starts at a multiple of 64
// bytes, then the data in C order. Footfall writes only little-endian, C-order arrays of
// the dtypes below; numpy.load reads them with allow_pickle=False.
//
// Deterministic: the same array gives the same bytes on every run and thread count.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace footfall::io {

// One named array ready for a .npy file or an .npz member: its dtype, shape and the raw
// little-endian bytes of its elements in C order.
struct NpyArray {
  std::string name;                 // the .npz member's name without ".npy"
  std::string descr;                // numpy dtype string: "<f4", "<f8", "<i4", "|b1", "<U12"
  std::vector<std::int64_t> shape;  // empty = a 0-d array (a scalar)
  std::string data;                 // product(shape) elements
};

// Arrays of each dtype Footfall writes. The size of values must equal the product of
// shape (asserted).
NpyArray npy_float32(std::string name, std::vector<std::int64_t> shape, std::span<const float> values);
NpyArray npy_float64(std::string name, std::vector<std::int64_t> shape, std::span<const double> values);
NpyArray npy_int32(std::string name, std::vector<std::int64_t> shape, std::span<const std::int32_t> values);
NpyArray npy_bool(std::string name, std::vector<std::int64_t> shape, std::span<const std::uint8_t> values);
// Text as numpy's fixed-width unicode dtype "<U<n>" (UTF-32 code units, n = the longest
// string's length in code points, at least 1): numpy gives back str, no pickling needed.
// The input is UTF-8; a byte that does not decode becomes U+FFFD. A 1-d array of the
// strings, or (npy_string) a 0-d array of one.
NpyArray npy_strings(std::string name, std::span<const std::string> values);
NpyArray npy_string(std::string name, std::string_view value);
NpyArray npy_scalar_float64(std::string name, double value);

// The whole .npy file of an array.
std::string encode_npy(const NpyArray& array);

// A float32 array read back from a .npy file's bytes: shape and values. Only what
// encode_npy writes for float32 is accepted: version 1.0, descr '<f4', fortran_order
// False, a shape of non-negative integers whose product matches the data. Errors (Syntax,
// file = path): anything else, with what was found.
struct NpyFloat32 {
  std::vector<std::int64_t> shape;
  std::vector<float> values;
};
core::Result<NpyFloat32> decode_npy_float32(std::string_view bytes, const std::string& path);

}  // namespace footfall::io
