#include "io/bvh/bvh_clip_source.h"

#include "io/bvh/bvh_reader.h"

namespace footfall::io {
namespace {

class BvhClipSource final : public ClipSource {
 public:
  core::SourceFormat format() const override { return core::SourceFormat::Bvh; }
  std::span<const std::string_view> extensions() const override { return kExtensions; }
  std::vector<std::string> companion_files(const std::string&, const std::string&) const override { return {}; }
  core::Result<core::RawClip> parse(std::string_view bytes, const std::string& path,
                                    const std::string&) const override {
    return parse_bvh(bytes, path);
  }

 private:
  static constexpr std::string_view kExtensions[] = {".bvh"};
};

}  // namespace

const ClipSource& bvh_clip_source() {
  static const BvhClipSource source;
  return source;
}

}  // namespace footfall::io
