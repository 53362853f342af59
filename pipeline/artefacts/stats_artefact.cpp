// `stats`: stats.json, the item's statistics record in its one schema
// (io/report/stats_json.h, docs/formats.md).
#include "io/report/stats_json.h"
#include "pipeline/artefacts.h"

namespace footfall::pipeline {
namespace {

class StatsArtefact final : public ArtefactWriter {
 public:
  std::string_view name() const override { return "stats"; }
  core::Result<PreparedFile> prepare(const ArtefactInput& in, StageTimes* times) const override {
    const auto t0 = Clock::now();
    std::string text = io::format_stats_json(in.stats);
    times->stats_s += seconds_since(t0);
    return PreparedFile{"stats.json", std::move(text), {}};
  }
};

}  // namespace

const ArtefactWriter& stats_artefact() {
  static const StatsArtefact writer;
  return writer;
}

}  // namespace footfall::pipeline
