// Reading whole files, and the one safe way Footfall writes a file: every writer (BVH, EXR,
// JSON, CSV, Markdown) goes through write_file_via_temp or write_file_atomic.
//
// A write never replaces something that is not a regular file. At the path: nothing or a
// regular file is written (a regular file is replaced, keeping its permission bits); a
// symbolic link is written through (the link stays, the regular file it finally names is
// replaced, or created when the link dangles); a directory, character or block device,
// FIFO or socket is refused with an Io error, and left as it was. The bytes go to a fresh
// temporary file beside the destination ("<name>.tmp-<digits>", created exclusively) that
// is renamed over it when complete, so a reader never sees a half-written file under the
// final name. Every error names the path and keeps the failing call's errno text.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "core/error.h"

namespace footfall::io {

// The file's bytes. Errors: Io (cannot open or read), TooLarge (over max_bytes).
core::Result<std::string> read_file_bytes(const std::string& path,
                                          std::uint64_t max_bytes = std::uint64_t{4} << 30);

// A fresh temporary name beside path ("<name>.tmp-<digits>", 1 to 9 digits), creating
// path's folder. Only a name: write_file_via_temp is the way to write through it.
std::string temp_path_beside(const std::string& path);

// If filename (a bare file name, no folder) has the form temp_path_beside gives, the name
// of the file it was to become ("motion.exr" for "motion.exr.tmp-123"); else nullopt.
std::optional<std::string> temp_file_target(std::string_view filename);

// Where a write to path lands, by the rules above: path itself, or the end of its symbolic
// link chain. Errors (Io, file = path): a directory, device, FIFO or socket there, a link
// loop, or a path that cannot be examined.
core::Result<std::string> resolve_output_path(const std::string& path);

// Writes path by the rules above. fill(temp) writes the complete file at temp, a new empty
// file beside the destination; an error it returns aborts the write (the temporary file is
// removed, the destination untouched) and is returned as is. path's folder is created when
// missing (not a symbolic link's target's folder). Errors: Io, or fill's.
core::Status write_file_via_temp(const std::string& path,
                                 const std::function<core::Status(const std::string& temp)>& fill);

// write_file_via_temp with bytes as the content. Errors: Io.
core::Status write_file_atomic(const std::string& path, const std::string& bytes);

// Writes bytes to standard output ("-" as an output path) and flushes it. Errors: Io with
// file "-" (a closed pipe, a full disk behind a redirection).
core::Status write_standard_output(const std::string& bytes);

}  // namespace footfall::io
