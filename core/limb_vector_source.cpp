// Preparing a source clip once for limb-vector retargeting onto many targets
// (core/retarget.h, LimbVectorSource): the source's leg vectors, ankle rotations and lowest
// toe heights per frame, from its motion or from globals the caller already has.
#include <algorithm>
#include <array>
#include <cassert>
#include <vector>

#include "core/retarget.h"
#include "core/retarget_detail.h"

namespace footfall::core {

using namespace retarget_detail;

void prepare_limb_vector_source(const Clip& source, const LegChains& legs, LimbVectorSource* out) {
  const Skeleton& s = source.skeleton;
  const Motion& m = source.motion;
  const int n = s.num_joints();
  const int frames = m.num_frames;
  LimbVectorSource& src = *out;
  src.num_frames = frames;
  src.has_contact_phases = false;
  src.root_carriers = find_root_carriers(s, m);
  src.leg_vector_m.resize(static_cast<size_t>(frames));
  src.ankle_global.resize(static_cast<size_t>(frames));
  src.lowest_toe_y_m.resize(static_cast<size_t>(frames));
  const int left_toe = toe_point(legs.left());
  const int right_toe = toe_point(legs.right());
  const std::vector<int> joints =
      ancestor_closure(s, std::array<int, 4>{legs.left().ankle, legs.right().ankle, left_toe, right_toe});
  std::vector<Eigen::Vector3d> pos(static_cast<size_t>(n));
  std::vector<Eigen::Quaterniond> rot(static_cast<size_t>(n));
  for (int f = 0; f < frames; ++f) {
    const size_t fu = static_cast<size_t>(f);
    partial_fk(s, m, f, joints, pos.data(), rot.data());
    for (size_t side = 0; side < 2; ++side) {
      const LegChain& leg = legs.legs[side];
      src.leg_vector_m[fu][side] = pos[static_cast<size_t>(leg.ankle)] - pos[static_cast<size_t>(leg.hip)];
      src.ankle_global[fu][side] = rot[static_cast<size_t>(leg.ankle)];
    }
    src.lowest_toe_y_m[fu] = std::min(pos[static_cast<size_t>(left_toe)].y(), pos[static_cast<size_t>(right_toe)].y());
  }
}

namespace {

// prepare_limb_vector_source from globals the caller has: pos(f, k) / rot(f, k) give the
// global position / rotation in frame f of point k of `points` (hip, ankle, toe point of
// the left leg, then of the right).
template <typename Pos, typename Rot>
void prepare_from_globals(const Clip& source, Pos pos, Rot rot, LimbVectorSource* out) {
  const Motion& m = source.motion;
  const int frames = m.num_frames;
  LimbVectorSource& src = *out;
  src.num_frames = frames;
  src.has_contact_phases = false;
  src.root_carriers = find_root_carriers(source.skeleton, m);
  src.leg_vector_m.resize(static_cast<size_t>(frames));
  src.ankle_global.resize(static_cast<size_t>(frames));
  src.lowest_toe_y_m.resize(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const size_t fu = static_cast<size_t>(f);
    for (size_t side = 0; side < 2; ++side) {
      const int k = 3 * static_cast<int>(side);
      src.leg_vector_m[fu][side] = pos(f, k + 1) - pos(f, k);
      src.ankle_global[fu][side] = rot(f, k + 1);
    }
    src.lowest_toe_y_m[fu] = std::min(pos(f, 2).y(), pos(f, 5).y());
  }
}

std::array<int, 6> source_points(const LegChains& legs) {
  return {legs.left().hip, legs.left().ankle, toe_point(legs.left()),
          legs.right().hip, legs.right().ankle, toe_point(legs.right())};
}

}  // namespace

std::vector<int> limb_vector_source_joints(const LegChains& legs) {
  const std::array<int, 6> points = source_points(legs);
  std::vector<int> out;
  for (int j : {points[0], points[1], points[2], points[3], points[4], points[5], legs.left().knee, legs.right().knee}) {
    if (std::find(out.begin(), out.end(), j) == out.end()) out.push_back(j);
  }
  return out;
}

void prepare_limb_vector_source(const Clip& source, const LegChains& legs, const GlobalPoses& source_poses,
                                LimbVectorSource* out) {
  assert(source_poses.num_frames == source.motion.num_frames &&
         source_poses.num_joints == source.skeleton.num_joints());
  const std::array<int, 6> joint = source_points(legs);
  prepare_from_globals(
      source, [&](int f, int k) -> const Eigen::Vector3d& { return source_poses.position(f, joint[k]); },
      [&](int f, int k) -> const Eigen::Quaterniond& { return source_poses.rotation(f, joint[k]); }, out);
}

void prepare_limb_vector_source(const Clip& source, const LegChains& legs, const JointTracks& source_tracks,
                                LimbVectorSource* out) {
  assert(source_tracks.num_frames == source.motion.num_frames);
  const std::array<int, 6> joint = source_points(legs);
  std::array<int, 6> slot{};
  for (size_t k = 0; k < 6; ++k) {
    slot[k] = source_tracks.slot(joint[k]);
    assert(slot[k] >= 0 && "the source tracks lack a joint of limb_vector_source_joints");
  }
  prepare_from_globals(
      source,
      [&](int f, int k) -> const Eigen::Vector3d& { return source_tracks.position(f, slot[static_cast<size_t>(k)]); },
      [&](int f, int k) -> const Eigen::Quaterniond& { return source_tracks.rotation(f, slot[static_cast<size_t>(k)]); },
      out);
}

}  // namespace footfall::core
