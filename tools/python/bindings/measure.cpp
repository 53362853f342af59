// footfall.measure(): the statistics record of one retargeting (core::RetargetStats) in
// its one JSON schema (io/report/stats_json.h): what stats.json and `footfall retarget
// --stats` hold.
#include <optional>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/leg_chain.h"
#include "core/metrics.h"
#include "core/retarget_invariants.h"
#include "io/report/stats_json.h"
#include "tools/python/bindings/bindings.h"

namespace footfall::python {
namespace {

// The result must have the source's topology and frame count: measuring against another
// clip compares frame by frame.
void check_retargeted_from(const ResultData& d, const pipeline::LoadedClip& source) {
  const core::Skeleton& s = source.clip.skeleton;
  const core::Skeleton& t = d.run.result.skeleton;
  bool same = s.num_joints() == t.num_joints() && source.clip.motion.num_frames == d.run.result.motion.num_frames;
  for (int j = 0; same && j < s.num_joints(); ++j) {
    same = s.joints[static_cast<std::size_t>(j)].parent == t.joints[static_cast<std::size_t>(j)].parent;
  }
  if (!same) {
    raise_invalid("measure(): the result (" + std::to_string(t.num_joints()) + " joints, " +
                      std::to_string(d.run.result.motion.num_frames) + " frames) was not retargeted from this source (" +
                      std::to_string(s.num_joints()) + " joints, " + std::to_string(source.clip.motion.num_frames) +
                      " frames)",
                  source.clip.info.source_path);
  }
}

py::object measure(const ResultHandle& result, const std::optional<ClipHandle>& source_arg) {
  ResultData& d = *result.data;
  const std::shared_ptr<const pipeline::LoadedClip> keep = source_arg ? source_arg->loaded : d.source;
  const pipeline::LoadedClip& source = *keep;
  check_retargeted_from(d, source);
  core::ClipMetrics source_metrics;
  core::ClipMetrics metrics;
  core::InvariantSummary invariants;
  {
    py::gil_scoped_release release;
    source_metrics = core::measure_source(source.poses, source.clip.motion.frame_time_s, source.legs,
                                          source.floor.height_m);
    const std::lock_guard<std::mutex> lock(d.measuring);
    pipeline::measure_run(source, source_metrics, d.options.ground_height_m, {}, &d.run);
    metrics = std::move(d.run.metrics);
    invariants = d.run.invariants.summary;
  }
  const core::RetargetStats stats = core::summarise_retarget(
      pipeline::single_clip_subject(source, source.clip.info.source_path, d.target), d.options, source.clip.skeleton,
      source.legs, d.run.result, source_metrics, metrics, invariants);
  // The record in its one schema (io/report/stats_json.h), as stats.json holds it.
  return py::module_::import("json").attr("loads")(io::format_stats_json(stats));
}

}  // namespace

void bind_measure(py::module_& m) {
  m.def("measure", &measure, py::arg("result"), py::arg("source") = py::none(), R"doc(
The statistics record of a retargeting as a dict: exactly what stats.json holds for it and
`footfall retarget --stats` writes (the schema is in docs/formats.md, "stats.json"): the
clip and target, method and ground match (None for methods without ground matching),
scale, ground delta, the source's own metrics, the result's metrics against the scaled
source, and the method's invariants.

source: the Clip the result was retargeted from (default: result.source); it must have the
result's joints and frame count. Runs without the GIL.
)doc");
}

}  // namespace footfall::python
