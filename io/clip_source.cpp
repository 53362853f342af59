#include "io/clip_source.h"

#include "core/ascii.h"
#include "io/asf_amc/amc_clip_source.h"
#include "io/bvh/bvh_clip_source.h"

namespace footfall::io {
namespace {

std::string lower_extension(std::string_view path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return "";
  return core::ascii_lowercase(path.substr(dot));
}

// The registry: one line per format.
const ClipSource* const kSources[] = {
    &bvh_clip_source(),
    &amc_clip_source(),
};

}  // namespace

std::span<const ClipSource* const> clip_sources() { return kSources; }

const ClipSource* clip_source_for(std::string_view path) {
  const std::string ext = lower_extension(path);
  if (ext.empty()) return nullptr;
  for (const ClipSource* source : kSources) {
    for (std::string_view e : source->extensions())
      if (e == ext) return source;
  }
  return nullptr;
}

}  // namespace footfall::io
