// footfall.Clip, footfall.Result and footfall.read(): clips as numpy arrays.
#include <cassert>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/leg_chain.h"
#include "core/normalise.h"
#include "core/raw_clip.h"
#include "core/schema.h"
#include "tools/python/bindings/bindings.h"

namespace footfall::python {
namespace {

// The arrays below are views of core's frame-major vectors (element [frame * joints +
// joint]); each Eigen value is its coefficients and nothing else.
static_assert(sizeof(Eigen::Quaterniond) == 4 * sizeof(double));
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));

// Eigen::Quaterniond keeps its coefficients in x, y, z, w order.
const double* coefficients(const Eigen::Quaterniond& q) { return q.coeffs().data(); }
const double* coefficients(const Eigen::Vector3d& v) { return v.data(); }

void make_read_only(py::array& a) { a.attr("setflags")(py::arg("write") = false); }

// A read-only frames x joints x width array of doubles viewing values, kept alive by owner.
template <typename T>
py::array frame_joint_view(const std::vector<T>& values, int frames, int joints, py::handle owner) {
  assert(values.size() == static_cast<std::size_t>(frames) * static_cast<std::size_t>(joints));
  constexpr auto width = static_cast<py::ssize_t>(sizeof(T) / sizeof(double));
  const std::vector<py::ssize_t> shape{frames, joints, width};
  py::array out;
  if (values.empty()) {
    out = py::array_t<double>(shape);
  } else {
    const auto item = static_cast<py::ssize_t>(sizeof(T));
    const std::vector<py::ssize_t> strides{joints * item, item, static_cast<py::ssize_t>(sizeof(double))};
    out = py::array_t<double>(shape, strides, coefficients(values.front()), owner);
  }
  make_read_only(out);
  return out;
}

// What the motion attributes read, for a Clip and a Result alike.
struct MotionParts {
  const core::Skeleton& skeleton;
  const core::Motion& motion;
  const core::GlobalPoses& poses;
  const core::LegChains& legs;
};
MotionParts parts(const ClipHandle& c) {
  const pipeline::LoadedClip& l = *c.loaded;
  return {l.clip.skeleton, l.clip.motion, l.poses, l.legs};
}
MotionParts parts(const ResultHandle& r) {
  const ResultData& d = *r.data;
  return {d.run.result.skeleton, d.run.result.motion, d.run.poses, d.source->legs};
}

// LegChain's members in the order core::kLegJointRoles names them for each side.
constexpr int core::LegChain::*kLegMembers[] = {&core::LegChain::hip, &core::LegChain::knee, &core::LegChain::ankle,
                                               &core::LegChain::toe, &core::LegChain::toe_tip};
constexpr std::size_t kLegParts = std::size(kLegMembers);
static_assert(std::size(core::kLegJointRoles) == 2 * kLegParts);
static_assert(core::kLegJointRoles[0] == "left.hip" && core::kLegJointRoles[3] == "left.toe" &&
              core::kLegJointRoles[kLegParts + 4] == "right.toe_tip");

// {"left": {"hip": i, ...}, "right": {...}}: role names from core::kLegJointRoles; a joint
// a leg does not have (a toe) is None.
py::dict legs_dict(const core::LegChains& legs) {
  py::dict out;
  for (std::size_t side = 0; side < 2; ++side) {
    py::dict leg;
    std::string_view side_name;
    for (std::size_t k = 0; k < kLegParts; ++k) {
      const std::string_view role = core::kLegJointRoles[side * kLegParts + k];
      const std::size_t dot = role.find('.');
      side_name = role.substr(0, dot);
      const int joint = legs.legs[side].*kLegMembers[k];
      leg[py::str(std::string(role.substr(dot + 1)))] = joint >= 0 ? py::object(py::int_(joint)) : py::none();
    }
    out[py::str(std::string(side_name))] = leg;
  }
  return out;
}

// A read-only view attribute: get(parts) names one of the frame-major vectors.
template <typename Handle, typename Get>
void def_view(py::class_<Handle>& cls, const char* name, Get get, const char* doc) {
  cls.def_property_readonly(
      name,
      [get](py::object self) {
        const MotionParts p = parts(self.cast<const Handle&>());
        return frame_joint_view(get(p), p.motion.num_frames, p.motion.num_joints, self);
      },
      doc);
}

// A per-joint attribute copied into a new 1-d array: get(joint) of every joint.
template <typename Handle, typename T, typename Get>
void def_joint_array(py::class_<Handle>& cls, const char* name, Get get, const char* doc) {
  cls.def_property_readonly(
      name,
      [get](const Handle& h) {
        const core::Skeleton& s = parts(h).skeleton;
        py::array_t<T> out(s.num_joints());
        auto w = out.template mutable_unchecked<1>();
        for (int j = 0; j < s.num_joints(); ++j) w(j) = get(s.joints[static_cast<std::size_t>(j)]);
        return out;
      },
      doc);
}

template <typename Handle>
void def_motion_attributes(py::class_<Handle>& cls) {
  def_view(
      cls, "rotations", [](const MotionParts& p) -> const auto& { return p.motion.rotations; },
      "Local joint rotations, frames x joints x 4 unit quaternions in (x, y, z, w) order, each\n"
      "relative to its parent joint (end sites included). A read-only view of the clip's memory,\n"
      "not a copy.");
  def_view(
      cls, "translations", [](const MotionParts& p) -> const auto& { return p.motion.translations; },
      "Local joint translations, frames x joints x 3, metres: each joint's offset from its parent\n"
      "in the parent's frame, per frame (the root's is its position; joints without translation\n"
      "channels repeat their rest offset). A read-only view, not a copy.");
  def_view(
      cls, "positions", [](const MotionParts& p) -> const auto& { return p.poses.positions; },
      "Global joint positions, frames x joints x 3, metres, Y up (forward kinematics of rotations\n"
      "and translations). A read-only view, not a copy.");
  def_joint_array<Handle, std::int64_t>(
      cls, "parents", [](const core::Joint& j) { return j.parent; },
      "Parent index of each joint (int64, -1 for the root); parents come before children. A copy.");
  def_joint_array<Handle, bool>(
      cls, "end_sites", [](const core::Joint& j) { return j.end_site; },
      "Whether each joint is an end site (no channels: a BVH 'End Site'). A copy.");
  cls.def_property_readonly(
         "joint_names",
         [](const Handle& h) {
           py::list names;
           for (const core::Joint& j : parts(h).skeleton.joints) names.append(text(j.name));
           return names;
         },
         "Joint names in joint order (end sites included, named as the file names them). A new list.")
      .def_property_readonly(
          "offsets",
          [](const Handle& h) {
            const core::Skeleton& s = parts(h).skeleton;
            py::array_t<double> out({static_cast<py::ssize_t>(s.num_joints()), py::ssize_t{3}});
            auto w = out.mutable_unchecked<2>();
            for (int j = 0; j < s.num_joints(); ++j) {
              for (int a = 0; a < 3; ++a) w(j, a) = s.joints[static_cast<std::size_t>(j)].offset[a];
            }
            return out;
          },
          "Rest offset of each joint from its parent, joints x 3, metres, Y up. A copy.")
      .def_property_readonly(
          "legs", [](const Handle& h) { return legs_dict(parts(h).legs); },
          "Leg joints: {'left': {'hip', 'knee', 'ankle', 'toe', 'toe_tip'}, 'right': {...}}, each a\n"
          "joint index (toe is None on a leg without a toe joint).")
      .def_property_readonly(
          "fps", [](const Handle& h) { return parts(h).motion.fps(); }, "Frames per second.")
      .def_property_readonly(
          "frame_time_s", [](const Handle& h) { return parts(h).motion.frame_time_s; }, "Seconds per frame.")
      .def_property_readonly(
          "num_frames", [](const Handle& h) { return parts(h).motion.num_frames; }, "Number of frames.")
      .def_property_readonly(
          "num_joints", [](const Handle& h) { return parts(h).motion.num_joints; },
          "Number of joints, end sites included.");
}

// metres per unit from a float or a name of core::kNamedUnits; None = auto.
std::optional<double> unit_from_python(const py::object& unit_m) {
  if (unit_m.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(unit_m)) {
    const std::string name = unit_m.cast<std::string>();
    if (auto m = core::named_unit_m(name)) return m;
    std::string names;
    for (const core::NamedUnit& u : core::kNamedUnits) names += (names.empty() ? "" : ", ") + std::string(u.name);
    raise_invalid("unit_m: unknown unit '" + name + "'; expected a number of metres per unit or one of " + names);
  }
  if (py::isinstance<py::bool_>(unit_m) || !(py::isinstance<py::float_>(unit_m) || py::isinstance<py::int_>(unit_m))) {
    raise_invalid("unit_m: expected a number of metres per unit or a unit name, got " +
                  std::string(py::str(unit_m.get_type().attr("__name__"))));
  }
  return unit_m.cast<double>();
}

ClipHandle read(const std::filesystem::path& path, const std::optional<std::filesystem::path>& skeleton,
                const py::object& unit_m, const std::optional<std::string>& up, std::optional<double> fps,
                std::optional<int> trim,
                const std::optional<std::map<std::string, std::string>>& joint_map) {
  pipeline::LoadOptions options;
  if (skeleton) options.skeleton_path = skeleton->string();
  options.normalise.unit_m = unit_from_python(unit_m);
  if (up) {
    options.normalise.up_axis = core::parse_enum<core::UpAxis>(core::kUpAxisNames, *up);
    if (!options.normalise.up_axis) {
      raise_invalid("up: expected one of " + core::enum_names_text<core::UpAxis>(core::kUpAxisNames) + ", got '" +
                    *up + "'");
    }
  }
  options.fps = fps;
  if (trim && *trim < 0) raise_invalid("trim: expected a frame count >= 0, got " + std::to_string(*trim));
  options.trim_frames = trim;
  if (joint_map) options.joint_map = *joint_map;
  const std::string file = path.string();
  py::gil_scoped_release release;
  auto loaded = pipeline::load_clip(file, options);
  return ClipHandle{std::make_shared<const pipeline::LoadedClip>(value_or_raise(std::move(loaded)))};
}

}  // namespace

void bind_clip(py::module_& m) {
  py::class_<ClipHandle> clip(m, "Clip", R"doc(
A motion clip read by footfall.read(): validated, trimmed of converter frames, in metres
with Y up, with its leg chains found. Immutable: the array attributes are read-only views
of the clip's memory (no copy; each keeps the clip alive), the others are new objects.
)doc");
  def_motion_attributes(clip);
  clip.def_property_readonly(
          "path", [](const ClipHandle& c) { return text(c.loaded->clip.info.source_path); },
          "The motion file, as given to read().")
      .def_property_readonly(
          "format",
          [](const ClipHandle& c) {
            return text(core::enum_name<core::SourceFormat>(core::kSourceFormatNames, c.loaded->clip.info.format));
          },
          "The file's format: 'bvh' or 'asf-amc'.")
      .def_property_readonly(
          "unit_m", [](const ClipHandle& c) { return c.loaded->clip.info.unit_m; },
          "Metres per length unit of the file (given, stated by the file, or detected).")
      .def_property_readonly(
          "up",
          [](const ClipHandle& c) {
            return text(core::enum_name<core::UpAxis>(core::kUpAxisNames, c.loaded->clip.info.up_axis));
          },
          "The file's up axis ('y', 'z', '-y', ...), now turned to +Y.")
      .def_property_readonly(
          "trimmed_frames", [](const ClipHandle& c) { return c.loaded->converter.count; },
          "Leading converter frames (T-pose etc.) removed before frame 0.")
      .def_property_readonly(
          "declared_frames", [](const ClipHandle& c) { return c.loaded->declared_frames; },
          "Frames the file's header declares (before trimming).")
      .def_property_readonly(
          "floor_height_m", [](const ClipHandle& c) { return c.loaded->floor.height_m; },
          "Estimated floor height in metres (a low percentile of the per-frame lowest foot point).")
      .def_property_readonly(
          "sha256", [](const ClipHandle& c) { return c.loaded->sha256; }, "SHA-256 of the motion file's bytes.")
      .def("__repr__", [](const ClipHandle& c) {
        const core::Motion& mo = c.loaded->clip.motion;
        return "<footfall.Clip " + std::string(py::repr(text(c.loaded->clip.info.source_path))) + ": " +
               std::to_string(mo.num_frames) + " frames x " + std::to_string(mo.num_joints) + " joints at " +
               std::string(py::str(py::float_(mo.fps()))) + " fps>";
      });

  py::class_<ResultHandle> result(m, "Result", R"doc(
A clip retargeted by footfall.retarget(): the same array attributes as a Clip (on the
target skeleton; read-only views, no copy), plus what the retargeting reports.
)doc");
  def_motion_attributes(result);
  result
      .def_property_readonly(
          "source", [](const ResultHandle& r) { return ClipHandle{r.data->source}; },
          "The Clip this was retargeted from.")
      .def_property_readonly(
          "target", [](const ResultHandle& r) { return text(r.data->target); },
          "The target as given: a spec, a skeleton file, or the canonical spec of a segments dict.")
      .def_property_readonly(
          "method", [](const ResultHandle& r) { return text(core::method_name(r.data->options.method)); },
          "The method: 'copy', 'root-scale', 'limb-vector' or 'contact-lock'.")
      .def_property_readonly(
          "ground_match",
          [](const ResultHandle& r) { return text(core::ground_match_name(r.data->options.ground_match)); },
          "Step f's rule, 'robust' or 'paper' (used by limb-vector only).")
      .def_property_readonly(
          "ground_height_m", [](const ResultHandle& r) { return r.data->options.ground_height_m; },
          "The ground plane height the retargeting scaled about, metres.")
      .def_property_readonly(
          "scale", [](const ResultHandle& r) { return r.data->run.result.scale; },
          "Eq. 1: target leg length (thigh + shin) over the source's, mean of both legs.")
      .def_property_readonly(
          "ground_delta_m", [](const ResultHandle& r) { return r.data->run.result.ground_delta_m; },
          "Eq. 6: metres added to the root height by ground matching (limb-vector only, else 0).")
      .def_property_readonly(
          "unreachable_frames", [](const ResultHandle& r) { return r.data->run.result.unreachable_frames; },
          "Frames in which a leg could not reach its target and was straightened towards it.")
      .def_property_readonly(
          "reachable",
          [](const ResultHandle& r) {
            const auto& legs = r.data->run.result.legs;
            py::array_t<bool> out({static_cast<py::ssize_t>(legs.size()), py::ssize_t{2}});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t f = 0; f < legs.size(); ++f) {
              for (std::size_t s = 0; s < 2; ++s) w(f, s) = legs[f][s].reachable;
            }
            return out;
          },
          "Per frame and leg (columns left, right): whether the leg reached its target. A copy.")
      .def("__repr__", [](const ResultHandle& r) {
        const ResultData& d = *r.data;
        return "<footfall.Result " + std::string(py::repr(text(d.source->clip.info.source_path))) + " -> " +
               std::string(py::repr(text(d.target))) + " (" + std::string(core::method_name(d.options.method)) +
               "): " + std::to_string(d.run.result.motion.num_frames) + " frames, scale " +
               std::string(py::str(py::float_(d.run.result.scale))) + ">";
      });

  m.def("read", &read, py::arg("path"), py::kw_only(), py::arg("skeleton") = py::none(),
        py::arg("unit_m") = py::none(), py::arg("up") = py::none(), py::arg("fps") = py::none(),
        py::arg("trim") = py::none(), py::arg("joint_map") = py::none(), R"doc(
Reads a motion file (.bvh, or .amc) into a Clip, the way every footfall command does:
read, validate, find the legs, trim leading converter frames, convert to metres and Y up,
forward kinematics.

Arguments (all optional, None = decide from the file, as the config's "auto"):
  skeleton   the ASF skeleton of an .amc file (default: the CMU layout, 02_01.amc -> 02.asf)
  unit_m     metres per file length unit, or a unit name: m, cm, mm, inch, ft, cmu
  up         the file's up axis: y, z, -y, -z, x, -x
  fps        frames per second, overriding the file's frame time
  trim       leading converter frames to drop (default: detected)
  joint_map  leg role -> joint name, e.g. {'left.hip': 'lfemur'} (roles left.hip, left.knee,
             left.ankle, left.toe, left.toe_tip and right.*)

Raises footfall.Error (footfall.FileError when the file cannot be read) with the file's
path, line and column.
)doc");
}

}  // namespace footfall::python
