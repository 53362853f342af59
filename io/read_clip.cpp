#include "io/read_clip.h"

#include "io/clip_source.h"
#include "io/file_bytes.h"

namespace footfall::io {

bool is_motion_file(std::string_view path) { return clip_source_for(path) != nullptr; }

core::Result<core::RawClip> parse_clip(std::string_view bytes, const std::string& path,
                                       const std::string& skeleton_path) {
  const ClipSource* source = clip_source_for(path);
  if (source == nullptr) {
    std::string known;
    for (const ClipSource* s : clip_sources())
      for (std::string_view e : s->extensions()) known += (known.empty() ? "" : " or ") + std::string(e);
    return core::make_error(core::ErrorCode::Io, path, 0, 0, "unsupported file type (expected " + known + ")");
  }
  return source->parse(bytes, path, skeleton_path);
}

core::Result<core::RawClip> read_clip(const std::string& path, const std::string& skeleton_path) {
  auto bytes = read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  return parse_clip(*bytes, path, skeleton_path);
}

}  // namespace footfall::io
