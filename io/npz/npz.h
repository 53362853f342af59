// NumPy's .npz archive: a zip file of .npy members, one per array (numpy.savez), written
// in memory through libzip. numpy.load(path) gives a mapping from each array's name to it.
//
// Deterministic bytes: members in the order given, every member's modification time fixed
// at 1980-01-01 00:00 (the zip format's earliest), no extra fields, no archive comment.
#pragma once

#include <span>
#include <string>

#include "core/error.h"
#include "io/npz/npy.h"

namespace footfall::io {

enum class NpzCompression {
  Stored,   // numpy.savez
  Deflate,  // numpy.savez_compressed (zlib's default level)
};

// The archive's bytes: member "<name>.npy" = encode_npy(array) for each array, in order.
// Errors (Internal, file empty: the caller names it): two arrays with one name, an empty
// name, or libzip failing (the message is libzip's).
core::Result<std::string> encode_npz(std::span<const NpyArray> arrays, NpzCompression compression);

}  // namespace footfall::io
