// Reads any supported motion file into a RawClip through its format's ClipSource
// (io/clip_source.h: .bvh, .amc with its ASF skeleton), chosen by file extension.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/raw_clip.h"

namespace footfall::io {

// True for file names a ClipSource reads (".bvh", ".amc"; case-insensitive).
bool is_motion_file(std::string_view path);

// Parses bytes already read from path. skeleton_path names the ASF for an AMC file ("" =
// find it by the CMU layout, 02_01.amc -> 02.asf). Errors: Io (unknown extension) and
// whatever the format's reader reports.
core::Result<core::RawClip> parse_clip(std::string_view bytes, const std::string& path,
                                       const std::string& skeleton_path = "");

// Reads and parses path.
core::Result<core::RawClip> read_clip(const std::string& path, const std::string& skeleton_path = "");

}  // namespace footfall::io
