// Input formats plug in here: one ClipSource per format, each in its own io folder, and
// one registration line in io/clip_source.cpp. The scan, the loader and every command
// find a file's reader through clip_source_for(); nothing else names a format.
//
// A source only reads: it turns a file's bytes into a RawClip (what the file said).
// Validation (core::build_clip), normalisation and everything after are shared.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/raw_clip.h"

namespace footfall::io {

class ClipSource {
 public:
  virtual ~ClipSource() = default;

  // The format (configs' `inputs.formats` names it through core::kSourceFormatNames).
  virtual core::SourceFormat format() const = 0;
  // Lower-case file extensions with the dot, e.g. ".bvh". Matched case-insensitively.
  virtual std::span<const std::string_view> extensions() const = 0;
  // Other files a clip at path is read with (an AMC's ASF skeleton), given the
  // skeleton_path override ("" = find it); they belong to the clip's inputs (hashes,
  // incremental runs). Empty when there are none or none was found.
  virtual std::vector<std::string> companion_files(const std::string& path, const std::string& skeleton_path) const = 0;
  // Parses bytes read from path. Errors: the format's, with path, line and column.
  virtual core::Result<core::RawClip> parse(std::string_view bytes, const std::string& path,
                                            const std::string& skeleton_path) const = 0;
};

// Every registered source, in registration order.
std::span<const ClipSource* const> clip_sources();

// The source whose extension path has (case-insensitive), or nullptr.
const ClipSource* clip_source_for(std::string_view path);

}  // namespace footfall::io
