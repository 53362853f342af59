// Acclaim ASF skeleton reader (the CMU motion capture database's skeleton format).
//
// An ASF file describes bones: each has a rest direction (unit vector, world axes), a
// length, a local axis frame C (`axis ax ay az XYZ`) and degrees of freedom (`dof rx ry rz`).
// Footfall uses joints, not bones, so parse_asf converts:
//
//   * `:root` becomes joint "root": offset = `position`, channels in the `order` line
//     (TX TY TZ RX RY RZ -> Xposition ... Xrotation ...), axis_rotation = `orientation`
//     composed in the `axis` order.
//   * every bone B becomes a joint named B at the START of the bone, i.e. at the end of its
//     parent bone: offset = parent direction * parent length (zero for children of the root,
//     which start at the root position). Its channels are B's dofs in the order written.
//   * every leaf bone B also gets an end-site joint "B_end" at offset B.direction * B.length
//     (with extra '_' appended in the rare case the name is taken).
//
// Rotation semantics (Acclaim, as CMU's own AMC viewer implements it): a bone's local
// rotation is L = C * M * C^-1 where, in column-vector convention,
//   C = Rz(az) * Ry(ay) * Rx(ax) for `axis ... XYZ` (the written order is the order the
//       rotations apply to a vector, so the composition is its reverse), and
//   M = Rz(rz) * Ry(ry) * Rx(rx) for `dof rx ry rz` (again the reverse of the written order).
// joint.rotation_order therefore holds the reversed dof order (padded with the absent axes,
// whose angle is always 0) and joint.axis_rotation holds C; core::build_clip then computes
// C * M * C^-1. For the root, M's order comes from the rotation tokens of `order` and C from
// `orientation` in the `axis` order. At rest (all dof values 0) every global rotation is the
// identity, so the joint offsets are world-space vectors in ASF length units.
//
// Units: `:units length L` -> stated_unit_m = 0.0254 / L (CMU: one unit is 1/L inch);
// `angle deg|rad` applies to `axis`, `orientation` and `limits` (converted when C is built);
// `mass` is ignored. CMU ASF is Y-up, so stated_up = UpAxis::Y.
//
// Unsupported: translation and length dofs on bones (`tx ty tz l`), which CMU never uses;
// they are rejected with AsfSyntax rather than silently ignored.
//
// Errors (Error with path, line, column): AsfSyntax (structure: missing or misplaced
// keyword, unknown or duplicate bone, bone not attached to the root, bad rotation order,
// unsupported dof), BadNumber, NonFinite (NaN or infinity; `limits` may say inf),
// ValueRange (a root position or orientation, bone direction, length or axis beyond
// core::kMaxAbsValue in magnitude),
// UnexpectedEnd (file ends inside a begin/end block or a limits list), TooDeep (hierarchy
// deeper than kMaxAsfDepth), TooLarge (more than kMaxAsfBones bones). No input crashes or
// allocates out of proportion to its size; the parser keeps no global state.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/error.h"
#include "core/raw_clip.h"
#include "core/rotation.h"
#include "core/skeleton.h"

namespace footfall::io {

// Deepest bone chain accepted (root = depth 0). CMU skeletons are 9 deep.
constexpr int kMaxAsfDepth = 256;
// Most bones accepted in one ASF file. CMU skeletons have 30.
constexpr int kMaxAsfBones = 10000;

// One ASF bone, as the file states it (lengths in ASF units, angles in the ASF angle unit).
struct AsfBone {
  std::string name;
  int id = 0;                                           // `id`, 0 when absent
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit (normalised), world axes at rest
  double length = 0.0;                                  // ASF length units
  Eigen::Vector3d axis_angles = Eigen::Vector3d::Zero();  // `axis` angles for X, Y, Z
  std::string axis_order = "XYZ";                       // as written: order applied to a vector
  Eigen::Quaterniond axis_rotation = Eigen::Quaterniond::Identity();  // C
  std::vector<core::ChannelType> dofs;                  // rotation channels, as written
  std::vector<std::pair<double, double>> limits;        // per dof (min, max); may be +-inf
  int parent = -1;                                      // index into AsfSkeleton::bones, -1 = root
  int joint = -1;                                       // index of the bone's joint in skeleton_only
  int line = 0;                                         // line of the bone's `begin`
};

struct AsfSkeleton {
  // The skeleton as Footfall joints (see the file comment), parents first, with no frames:
  // path and skeleton_path = the ASF path, format AsfAmc, channels_per_frame set, values
  // empty, angle_unit = the ASF angle unit, stated_unit_m and stated_up set.
  core::RawClip skeleton_only;
  std::string name;                  // `:name`
  std::string version;               // `:version`
  core::AngleUnit angle_unit = core::AngleUnit::Degrees;  // `:units angle`
  double length_unit = 1.0;          // `:units length` (CMU: 0.45)
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d root_orientation = Eigen::Vector3d::Zero();  // ASF angle unit
  std::vector<AsfBone> bones;        // in joint order (parents first)
};

// Parses ASF text; path is used only in errors and in the result.
core::Result<AsfSkeleton> parse_asf(std::string_view text, const std::string& path);

// Reads and parses an ASF file. Errors: Io/TooLarge from reading, and those of parse_asf.
core::Result<AsfSkeleton> read_asf(const std::string& path);

}  // namespace footfall::io
