#include "io/asf_amc/amc_clip_source.h"

#include "io/asf_amc/amc_reader.h"
#include "io/asf_amc/asf_reader.h"

namespace footfall::io {
namespace {

class AmcClipSource final : public ClipSource {
 public:
  core::SourceFormat format() const override { return core::SourceFormat::AsfAmc; }
  std::span<const std::string_view> extensions() const override { return kExtensions; }

  std::vector<std::string> companion_files(const std::string& path, const std::string& skeleton_path) const override {
    const std::string asf = skeleton_path.empty() ? find_asf_for_amc(path) : skeleton_path;
    if (asf.empty()) return {};
    return {asf};
  }

  core::Result<core::RawClip> parse(std::string_view bytes, const std::string& path,
                                    const std::string& skeleton_path) const override {
    const std::string asf_path = skeleton_path.empty() ? find_asf_for_amc(path) : skeleton_path;
    if (asf_path.empty()) {
      return core::make_error(core::ErrorCode::SkeletonNotFound, path, 0, 0,
                              "no ASF skeleton found for this AMC file (expected the CMU layout, "
                              "e.g. 02_01.amc -> 02.asf in the same folder); name one explicitly");
    }
    auto skeleton = read_asf(asf_path);
    if (!skeleton.ok()) return skeleton.error();
    return parse_amc(bytes, path, *skeleton);
  }

 private:
  static constexpr std::string_view kExtensions[] = {".amc"};
};

}  // namespace

const ClipSource& amc_clip_source() {
  static const AmcClipSource source;
  return source;
}

}  // namespace footfall::io
