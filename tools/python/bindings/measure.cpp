// footfall.measure(): the statistics of one retargeting, as `footfall retarget --stats`
// writes them (stats.json's fields, without the output file).
//
// Until the statistics record has one home (a core record with an io JSON form), this
// builds the dict from core::ClipMetrics and core::InvariantSummary with the keys of
// tools/footfall/report.cpp's metrics_json / invariants_json; it is to become json.loads
// of that io writer's output.
#include <optional>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/leg_chain.h"
#include "core/metrics.h"
#include "core/retarget_invariants.h"
#include "tools/python/bindings/bindings.h"

namespace footfall::python {
namespace {

py::dict flag_dict(const core::FlagStats& f) {
  py::dict d;
  d["frames"] = f.frames;
  d["share"] = f.share;
  return d;
}

py::dict quantity_dict(const core::QuantityStats& q) {
  py::dict d;
  d["samples"] = q.samples;
  d["mean"] = q.mean;
  d["p99"] = q.p99;
  d["max"] = q.max;
  return d;
}

py::object optional_number(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::none(); }

py::dict metrics_dict(const core::ClipMetrics& m) {
  py::dict d;
  d["frames"] = m.num_frames;
  d["frame_time_s"] = m.frame_time_s;
  d["scale"] = m.scale;
  py::dict flags;
  flags["penetration"] = flag_dict(m.penetration);
  flags["floating"] = flag_dict(m.floating);
  flags["sliding"] = flag_dict(m.sliding);
  flags["drift"] = flag_dict(m.drift);
  flags["distorted"] = flag_dict(m.distorted);
  d["flags"] = flags;
  py::dict quantities;
  quantities["penetration_m"] = quantity_dict(m.penetration_m);
  quantities["floating_m"] = quantity_dict(m.floating_m);
  quantities["sliding_m_s"] = quantity_dict(m.sliding_m_s);
  quantities["drift_m"] = quantity_dict(m.drift_m);
  d["quantities"] = quantities;
  py::dict published;
  published["foot_skating_ratio"] = m.published.foot_skating_ratio;
  published["penetrate_mm"] = m.published.penetrate_mm;
  published["float_mm"] = m.published.float_mm;
  published["skate_mm"] = m.published.skate_mm;
  published["phys_err_mm"] = m.published.phys_err_mm;
  d["published"] = published;
  d["root_path_ratio"] = optional_number(m.root_path_ratio);
  d["foot_path_ratio"] = optional_number(m.foot_path_ratio);
  py::dict contacts;
  contacts["left"] = m.contacts.num_frames > 0 ? m.contacts.foot_frames(0) : 0;
  contacts["right"] = m.contacts.num_frames > 0 ? m.contacts.foot_frames(1) : 0;
  d["contact_frames"] = contacts;
  return d;
}

py::dict invariants_dict(const core::InvariantSummary& s) {
  py::dict d;
  d["frames"] = s.frames;
  d["unreachable_frames"] = s.unreachable_frames;
  d["unreachable_leg_frames"] = s.unreachable_leg_frames;
  d["max_direction_error_deg"] = s.max_direction_error_deg;
  d["mean_direction_error_deg"] = s.mean_direction_error_deg;
  d["max_direction_error_all_deg"] = s.max_direction_error_all_deg;
  d["max_length_ratio_error"] = s.max_length_ratio_error;
  d["max_foot_orientation_error_deg"] = s.max_foot_orientation_error_deg;
  d["mean_foot_orientation_error_deg"] = s.mean_foot_orientation_error_deg;
  d["source_min_toe_height_m"] = s.source_min_toe_height_m;
  d["target_min_toe_height_m"] = s.target_min_toe_height_m;
  return d;
}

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

py::dict measure(const ResultHandle& result, const std::optional<ClipHandle>& source_arg) {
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
  py::dict out;
  out["input"] = text(source.clip.info.source_path);
  out["target"] = text(d.target);
  out["method"] = text(core::method_name(d.options.method));
  out["ground_match"] = d.options.method == core::RetargetMethod::LimbVector
                            ? py::object(text(core::ground_match_name(d.options.ground_match)))
                            : py::none();
  out["ground_height_m"] = d.options.ground_height_m;
  out["scale"] = d.run.result.scale;
  out["ground_delta_m"] = d.run.result.ground_delta_m;
  out["unreachable_frames"] = d.run.result.unreachable_frames;
  out["source_leg_m"] = core::mean_leg_length(source.clip.skeleton, source.legs);
  out["target_leg_m"] = core::mean_leg_length(d.run.result.skeleton, source.legs);
  out["source"] = metrics_dict(source_metrics);
  out["retarget"] = metrics_dict(metrics);
  out["invariants"] = invariants_dict(invariants);
  return out;
}

}  // namespace

void bind_measure(py::module_& m) {
  m.def("measure", &measure, py::arg("result"), py::arg("source") = py::none(), R"doc(
The statistics of a retargeting as a dict: the fields of `footfall retarget --stats`
(docs/metrics.md): input, target, method, ground_match (None for methods without ground
matching), ground_height_m, scale, ground_delta_m, unreachable_frames, source_leg_m,
target_leg_m, 'source' (the source's own distortion against its floor), 'retarget' (the
result against the scaled source) and 'invariants' (the method's checks).

source: the Clip the result was retargeted from (default: result.source); it must have the
result's joints and frame count. Runs without the GIL.
)doc");
}

}  // namespace footfall::python
