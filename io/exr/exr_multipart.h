// One multi-part OpenEXR file from several encoded EXR files, without re-encoding.
//
// Generic over EXR content: each input is a complete OpenEXR file in memory, single-part or
// multi-part, whose parts are scanline or tiled images (motion tensors, trajectory images,
// any flat image; deep parts are refused). Every input part becomes one output part named
// "<prefix>/<the part's name>" ("<prefix>" alone for an unnamed single-part input), with
// its header copied unchanged (compression, channels, data window, every attribute) except:
//   - name, as above, and type, set where a single-part input had none;
//   - displayWindow: OpenEXR requires one display window for all parts of a file, so the
//     output's is the union of the inputs' (inputs that agree keep theirs exactly; the data
//     windows, which hold the pixels, never change).
// Other shared attributes (pixelAspectRatio, timeCode, chromaticities) must agree already.
// The compressed chunks are copied as they are (Imf::OutputPart::copyPixels), so the cost
// is a memory copy, not an encode: encode the items in parallel, then assemble serially.
//
// io keeps no threads: the caller parallelises the encoding; these functions run on the
// calling thread, keep no global state, and may run on several threads for different files.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace footfall::io {

struct NamedExr {
  // Non-empty, printable ASCII (0x20-0x7e), unique within one assembly; e.g.
  // "body-03/limb-vector-robust".
  std::string prefix;
  // A complete OpenEXR file (e.g. from encode_motion_tensor). Not owned: must outlive the call.
  std::string_view bytes;
};

// The assembled file's bytes, parts in input order (each input's parts in its own order).
// Errors (file is empty; the message names the prefix of the input at fault):
// InvalidArgument for no inputs, an empty, non-printable or repeated prefix, or two parts
// that would get the same name; Io when an input is not a readable OpenEXR file or has a
// deep part, or when the inputs' shared attributes disagree (OpenEXR's message). Never
// throws. Deterministic: the same inputs give the same bytes.
core::Result<std::string> assemble_multipart_exr(std::span<const NamedExr> parts);

// assemble_multipart_exr, written to path via a temporary name in the same folder and a
// rename (io/file_bytes.h write_file_atomic). Errors as above with file = path, or Io when
// the file cannot be written.
core::Status write_multipart_exr(const std::string& path, std::span<const NamedExr> parts);

// The part names of an OpenEXR file (single-part files: its name, or "" when it has none),
// in file order. Reads only the headers. Errors: Io.
core::Result<std::vector<std::string>> list_exr_parts(const std::string& path);

}  // namespace footfall::io
