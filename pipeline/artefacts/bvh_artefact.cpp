// `bvh`: retargeted.bvh, the result in metres, Y up, readable by any BVH reader
// (io/bvh/bvh_writer.h).
#include "io/bvh/bvh_writer.h"
#include "pipeline/artefacts.h"

namespace footfall::pipeline {
namespace {

class BvhArtefact final : public ArtefactWriter {
 public:
  std::string_view name() const override { return "bvh"; }
  core::Result<PreparedFile> prepare(const ArtefactInput& in, StageTimes* times) const override {
    const auto t0 = Clock::now();
    std::string text = io::format_bvh(in.result().skeleton, in.result().motion);
    times->bvh_s += seconds_since(t0);
    return PreparedFile{"retargeted.bvh", std::move(text)};
  }
};

}  // namespace

const ArtefactWriter& bvh_artefact() {
  static const BvhArtefact writer;
  return writer;
}

}  // namespace footfall::pipeline
