// `stats`: the statistics records in their one schema (io/report/stats_json.h,
// docs/formats.md): stats.json per target x method, or one OUT/<id>/stats.json with every
// target x method of the clip (per-clip layout).
#include "io/report/stats_json.h"
#include "pipeline/artefacts.h"

namespace footfall::pipeline {
namespace {

class StatsArtefact final : public ArtefactWriter {
 public:
  std::string_view name() const override { return "stats"; }
  core::Result<PreparedFile> prepare(const ArtefactInput& in, StageTimes* times) const override {
    if (in.ctx.cfg->outputs.layout == OutputLayout::PerClip) return PreparedFile{"stats.json", {}};  // combine() writes
    const auto t0 = Clock::now();
    std::string text = io::format_stats_json(in.stats);
    times->stats_s += seconds_since(t0);
    return PreparedFile{"stats.json", std::move(text)};
  }
  std::string_view clip_file() const override { return "stats.json"; }
  core::Result<std::string> combine(const RunContext&, const ParsedClip&, std::span<const ItemFile> items,
                                    StageTimes* times) const override {
    const auto t0 = Clock::now();
    std::vector<core::RetargetStats> records;
    records.reserve(items.size());
    for (const ItemFile& item : items) records.push_back(*item.stats);
    std::string text = io::format_stats_records_json(records);
    times->stats_s += seconds_since(t0);
    return text;
  }
};

}  // namespace

const ArtefactWriter& stats_artefact() {
  static const StatsArtefact writer;
  return writer;
}

}  // namespace footfall::pipeline
