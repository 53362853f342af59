// footfall.humanml3d(), humanml3d_offsets(), humanml3d_stats(): HumanML3D's motion
// representation (core/humanml3d.h) on float32 numpy arrays.
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/humanml3d.h"
#include "tools/python/bindings/bindings.h"

namespace footfall::python {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
constexpr py::ssize_t kJ = core::kHumanMl3dJoints;
constexpr py::ssize_t kF = core::kHumanMl3dFeatures;

// Raises footfall.Error unless a has this shape (-1: any size).
void check_shape(const FloatArray& a, std::vector<py::ssize_t> shape, const char* what, const char* expected) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (py::ssize_t i = 0; ok && i < a.ndim(); ++i) ok = shape[static_cast<size_t>(i)] < 0 || a.shape(i) == shape[static_cast<size_t>(i)];
  if (!ok) {
    std::string got;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) got += (i ? " x " : "") + std::to_string(a.shape(i));
    raise_invalid(std::string(what) + " must be " + expected + ", got " + (got.empty() ? "a scalar" : got));
  }
}

FloatArray array_of(const std::vector<float>& values, std::vector<py::ssize_t> shape) {
  FloatArray out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

core::HumanMl3dOffsets offsets_of(const FloatArray& a) {
  check_shape(a, {kJ, 3}, "uniform_skeleton", "22 x 3");
  core::HumanMl3dOffsets out;
  for (py::ssize_t j = 0; j < kJ; ++j) out[static_cast<size_t>(j)] = {a.at(j, 0), a.at(j, 1), a.at(j, 2)};
  return out;
}

py::tuple humanml3d(const FloatArray& joints, const std::optional<FloatArray>& uniform_skeleton,
                    double feet_threshold_m2) {
  check_shape(joints, {-1, kJ, 3}, "joints", "frames x 22 x 3");
  core::HumanMl3dOptions options;
  options.feet_threshold_m2 = feet_threshold_m2;
  if (uniform_skeleton) options.uniform_skeleton = offsets_of(*uniform_skeleton);
  const std::span<const float> values(joints.data(), static_cast<size_t>(joints.size()));
  const int frames = static_cast<int>(joints.shape(0));
  core::Result<core::HumanMl3dMotion> motion = [&] {
    py::gil_scoped_release release;
    return core::compute_humanml3d(values, frames, options);
  }();
  core::HumanMl3dMotion m = value_or_raise(std::move(motion));
  const py::ssize_t rows = m.num_rows;
  return py::make_tuple(array_of(m.features, {rows, kF}), array_of(m.new_joints_m, {rows, kJ, 3}));
}

FloatArray humanml3d_offsets(const FloatArray& frame) {
  check_shape(frame, {kJ, 3}, "frame", "22 x 3");
  const core::HumanMl3dOffsets o =
      core::humanml3d_offsets(std::span<const float>(frame.data(), static_cast<size_t>(frame.size())));
  std::vector<float> flat;
  for (const Eigen::Vector3f& v : o) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  return array_of(flat, {kJ, 3});
}

py::tuple humanml3d_stats(const std::vector<FloatArray>& clips) {
  std::vector<std::span<const float>> spans;
  for (const FloatArray& c : clips) {
    check_shape(c, {-1, kF}, "each clip's features", "rows x 263");
    spans.emplace_back(c.data(), static_cast<size_t>(c.size()));
  }
  core::Result<core::HumanMl3dStats> stats = [&] {
    py::gil_scoped_release release;
    return core::compute_humanml3d_stats(spans);
  }();
  const core::HumanMl3dStats s = value_or_raise(std::move(stats));
  return py::make_tuple(array_of(s.mean, {kF}), array_of(s.std, {kF}));
}

}  // namespace

void bind_humanml3d(py::module_& m) {
  m.def("humanml3d", &humanml3d, py::arg("joints"), py::kw_only(), py::arg("uniform_skeleton") = py::none(),
        py::arg("feet_threshold_m2") = 0.002,
        "HumanML3D's process_file: joints (frames x 22 x 3, metres, Y up, 20 fps, HumanML3D's joint order) -> "
        "(new_joint_vecs (frames-1 x 263), new_joints (frames-1 x 22 x 3)), float32. uniform_skeleton: 22 x 3 "
        "offsets to put the clip on first (None: keep its proportions).");
  m.def("humanml3d_offsets", &humanml3d_offsets, py::arg("frame"),
        "The 22 x 3 skeleton offsets of one frame of joints, as HumanML3D computes its target skeleton.");
  m.def("humanml3d_stats", &humanml3d_stats, py::arg("clips"),
        "HumanML3D's Mean.npy and Std.npy (263 each, float32) over clips' new_joint_vecs.");
}

}  // namespace footfall::python
