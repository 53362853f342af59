#include "core/retarget.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "core/floor.h"
#include "core/leg_ik.h"
#include "core/retarget_detail.h"

namespace footfall::core {
using namespace retarget_detail;


Status validate_retarget_input(const Skeleton& source, const Skeleton& target, const LegChains& legs) {
  const int n = source.num_joints();
  if (target.num_joints() != n) {
    return invalid("the target skeleton has " + std::to_string(target.num_joints()) +
                   " joints, the source " + std::to_string(n));
  }
  for (size_t j = 0; j < static_cast<size_t>(n); ++j) {
    const Joint& a = source.joints[j];
    const Joint& b = target.joints[j];
    if (a.parent != b.parent || a.end_site != b.end_site || a.channels != b.channels) {
      return invalid("target joint " + std::to_string(j) + " ('" + b.name +
                     "') differs in parent, end site or channels from source joint '" + a.name + "'");
    }
  }
  for (size_t side = 0; side < 2; ++side) {
    const LegChain& leg = legs.legs[side];
    for (int j : {leg.hip, leg.knee, leg.ankle}) {
      if (j < 0 || j >= n) {
        return make_error(ErrorCode::LegNotFound, "", 0, 0,
                          std::string("the ") + side_name(side) + " leg lacks a hip, knee or ankle joint");
      }
    }
    if (source.joints[static_cast<size_t>(leg.knee)].parent != leg.hip ||
        source.joints[static_cast<size_t>(leg.ankle)].parent != leg.knee) {
      return invalid(std::string("the ") + side_name(side) +
                     " leg is not chained hip -> knee -> ankle by direct parenthood");
    }
    if (leg.toe >= n || leg.toe_tip >= n ||
        (leg.toe_tip >= 0 && !is_ancestor_or_self(source, leg.ankle, leg.toe_tip))) {
      return invalid(std::string("the ") + side_name(side) + " toe tip is not a joint below the ankle");
    }
    if (!(leg_length_m(source, leg) > 0.0) || !(leg_length_m(target, leg) > 0.0)) {
      return invalid(std::string("the ") + side_name(side) + " leg (thigh + shin) has zero length");
    }
  }
  const LegChain& l = legs.left();
  const LegChain& r = legs.right();
  if (is_ancestor_or_self(source, l.hip, r.hip) || is_ancestor_or_self(source, r.hip, l.hip)) {
    return invalid("the left and right legs share joints");
  }
  return Ok{};
}

std::vector<int> find_root_carriers(const Skeleton& skeleton, const Motion& motion) {
  std::vector<int> out;
  if (skeleton.num_joints() == 0) return out;
  out.push_back(0);
  for (int j = 1; j < skeleton.num_joints(); ++j) {
    if (!skeleton.joints[static_cast<size_t>(j)].has_translation_channels()) continue;
    bool varies = false;
    for (int f = 1; f < motion.num_frames && !varies; ++f) {
      varies = (motion.translation(f, j) - motion.translation(0, j)).cwiseAbs().maxCoeff() > kCarrierTolerance_m;
    }
    if (varies) out.push_back(j);
  }
  return out;
}

namespace {

// copy_rotations into *motion, reusing its storage.
void copy_rotations_to(const Skeleton& source_skeleton, const Motion& source, const Skeleton& target,
                       std::span<const int> carriers, Motion* motion) {
  RotationCopier copier(source_skeleton, source, target, carriers, motion);
  copier.frames(0, source.num_frames);
}

}  // namespace

Motion copy_rotations(const Skeleton& source_skeleton, const Motion& source, const Skeleton& target,
                      std::span<const int> carriers) {
  Motion out;
  copy_rotations_to(source_skeleton, source, target, carriers, &out);
  return out;
}

double leg_length_m(const Skeleton& skeleton, const LegChain& leg) {
  const int n = skeleton.num_joints();
  if (leg.knee < 0 || leg.knee >= n || leg.ankle < 0 || leg.ankle >= n) return 0.0;
  return skeleton.joints[static_cast<size_t>(leg.knee)].offset.norm() +
         skeleton.joints[static_cast<size_t>(leg.ankle)].offset.norm();
}

double compute_scale(const Skeleton& source, const Skeleton& target, const LegChains& legs) {
  const double l_source = 0.5 * (leg_length_m(source, legs.left()) + leg_length_m(source, legs.right()));
  const double l_target = 0.5 * (leg_length_m(target, legs.left()) + leg_length_m(target, legs.right()));
  return l_source > 0.0 ? l_target / l_source : 0.0;
}


void scale_root_translation(const Skeleton& skeleton, std::span<const int> carriers, double scale,
                            const RetargetOptions& options, Motion* motion) {
  RootScaler scaler(skeleton, carriers, scale, options, motion);
  scaler.frames(0, motion->num_frames);
}

namespace {

// Step d for one leg in one frame. leg_vector_src: the source's ankle - hip (world);
// tgt_pos / tgt_rot the target's globals (after steps a and c) from partial_fk over a
// closure holding the leg; q: the frame's local rotations of the target, whose hip and
// knee entries are set.
LegFrameState solve_leg_frame(const Skeleton& target, const LegChain& leg, size_t side, double scale,
                              HingeHints& hinge_local, const Eigen::Vector3d& leg_vector_src,
                              const Eigen::Vector3d* tgt_pos, const Eigen::Quaterniond* tgt_rot,
                              Eigen::Quaterniond* q) {
  const size_t hip = static_cast<size_t>(leg.hip), knee = static_cast<size_t>(leg.knee);
  // Eq. 3: the target leg vector has the source's direction and scale times its length.
  const Eigen::Vector3d target_ankle = tgt_pos[hip] + scale * leg_vector_src;
  const LegIkResult ik = solve_target_leg(leg, side, &hinge_local, tgt_pos, tgt_rot, target_ankle);
  const int parent = target.joints[hip].parent;
  const Eigen::Quaterniond parent_rot =
      parent >= 0 ? tgt_rot[static_cast<size_t>(parent)] : Eigen::Quaterniond::Identity();
  q[hip] = (parent_rot.conjugate() * ik.hip_global).normalized();
  q[knee] = (ik.hip_global.conjugate() * ik.knee_global).normalized();
  LegFrameState st;
  st.reachable = ik.reached;
  st.requested_length_m = ik.requested_length_m;
  st.achieved_length_m = ik.achieved_length_m;
  return st;
}

}  // namespace

std::vector<std::array<LegFrameState, 2>> solve_leg_vectors(const Skeleton& source_skeleton,
                                                            const Motion& source,
                                                            const Skeleton& target,
                                                            const LegChains& legs, double scale,
                                                            Motion* motion) {
  Motion& m = *motion;
  const int n = target.num_joints();
  std::vector<std::array<LegFrameState, 2>> states(static_cast<size_t>(m.num_frames));
  const std::vector<int> joints = ancestor_closure(target, std::array<int, 2>{legs.left().ankle, legs.right().ankle});
  HingeHints hinge_local(source, legs);

  std::vector<Eigen::Vector3d> src_pos(static_cast<size_t>(n)), tgt_pos(static_cast<size_t>(n));
  std::vector<Eigen::Quaterniond> src_rot(static_cast<size_t>(n)), tgt_rot(static_cast<size_t>(n));
  for (int f = 0; f < m.num_frames; ++f) {
    partial_fk(source_skeleton, source, f, joints, src_pos.data(), src_rot.data());
    partial_fk(target, m, f, joints, tgt_pos.data(), tgt_rot.data());
    Eigen::Quaterniond* q = m.rotations.data() + m.index(f, 0);
    for (size_t side = 0; side < 2; ++side) {
      const LegChain& leg = legs.legs[side];
      const Eigen::Vector3d leg_vector_src = src_pos[static_cast<size_t>(leg.ankle)] - src_pos[static_cast<size_t>(leg.hip)];
      states[static_cast<size_t>(f)][side] =
          solve_leg_frame(target, leg, side, scale, hinge_local, leg_vector_src, tgt_pos.data(), tgt_rot.data(), q);
    }
  }
  return states;
}

void restore_foot_orientation(const Skeleton& source_skeleton, const Motion& source,
                              const Skeleton& target, const LegChains& legs, Motion* motion) {
  Motion& m = *motion;
  const int n = target.num_joints();
  const std::vector<int> joints = ancestor_closure(target, std::array<int, 2>{legs.left().ankle, legs.right().ankle});
  std::vector<Eigen::Vector3d> src_pos(static_cast<size_t>(n)), tgt_pos(static_cast<size_t>(n));
  std::vector<Eigen::Quaterniond> src_rot(static_cast<size_t>(n)), tgt_rot(static_cast<size_t>(n));
  for (int f = 0; f < m.num_frames; ++f) {
    partial_fk(source_skeleton, source, f, joints, src_pos.data(), src_rot.data());
    partial_fk(target, m, f, joints, tgt_pos.data(), tgt_rot.data());
    for (const LegChain& leg : legs.legs) {
      // The ankle's parent is the knee (validated): local = knee_global^-1 * wanted global.
      m.rotation(f, leg.ankle) =
          (tgt_rot[static_cast<size_t>(leg.knee)].conjugate() * src_rot[static_cast<size_t>(leg.ankle)]).normalized();
    }
  }
}

std::vector<double> lowest_toe_heights_m(const Skeleton& skeleton, const Motion& motion,
                                         const LegChains& legs, double ground_height_m) {
  const int n = skeleton.num_joints();
  const int left = toe_point(legs.left());
  const int right = toe_point(legs.right());
  const std::vector<int> joints = ancestor_closure(skeleton, std::array<int, 2>{left, right});
  std::vector<Eigen::Vector3d> pos(static_cast<size_t>(n));
  std::vector<Eigen::Quaterniond> rot(static_cast<size_t>(n));
  std::vector<double> out(static_cast<size_t>(motion.num_frames));
  for (int f = 0; f < motion.num_frames; ++f) {
    partial_fk(skeleton, motion, f, joints, pos.data(), rot.data());
    out[static_cast<size_t>(f)] =
        std::min(pos[static_cast<size_t>(left)].y(), pos[static_cast<size_t>(right)].y()) - ground_height_m;
  }
  return out;
}

double ground_delta_m(std::span<const double> source_heights_m, std::span<const double> target_heights_m,
                      GroundMatch rule, double percentile) {
  if (source_heights_m.empty() || target_heights_m.empty()) return 0.0;
  if (rule == GroundMatch::Paper) {
    return *std::min_element(source_heights_m.begin(), source_heights_m.end()) -
           *std::min_element(target_heights_m.begin(), target_heights_m.end());
  }
  std::vector<double> buffer;
  return quantile(source_heights_m, percentile, &buffer) - quantile(target_heights_m, percentile, &buffer);
}

double match_ground(const Skeleton& source_skeleton, const Motion& source, const Skeleton& target,
                    const LegChains& legs, const RetargetOptions& options, Motion* motion) {
  const std::vector<double> d_source = lowest_toe_heights_m(source_skeleton, source, legs, options.ground_height_m);
  const std::vector<double> d_target = lowest_toe_heights_m(target, *motion, legs, options.ground_height_m);
  const double delta = ground_delta_m(d_source, d_target, options.ground_match, options.robust_percentile);
  // Joint 0 is the top carrier and has no parent: its translation is world space.
  for (int f = 0; f < motion->num_frames; ++f) motion->translation(f, 0).y() += delta;
  return delta;
}

namespace {

// The joints of `closure` (ascending) in the subtree of either hip: the ones steps d and e
// move. Their ancestors in the closure keep their globals.
std::vector<int> leg_subtree(const Skeleton& s, const std::vector<int>& closure, const LegChains& legs) {
  std::vector<int> out;
  for (int j : closure) {
    if (is_ancestor_or_self(s, legs.left().hip, j) || is_ancestor_or_self(s, legs.right().hip, j)) out.push_back(j);
  }
  return out;
}

// Steps d, e and f in one pass over the frames, with the arithmetic of solve_leg_vectors,
// restore_foot_orientation and match_ground: the source's side comes from `src` (the values
// those functions compute from its poses); the target's globals are computed once per frame
// over the ancestor closure of the ankles before step d and, for the legs' joints only,
// again after step e (their ancestors are unchanged, so the values equal a fresh
// partial_fk). Returns the Eq. 6 delta.
// Steps a and c run inside the same pass, a block of kBlockFrames frames ahead of d and e
// (copier: frames [0, copied_frames) already copied; scaler built on them), so a clip far
// beyond cache is streamed from memory once, not once per step; every frame's values are
// those of the steps run one after another (each frame depends only on its own data).
// pose_closure (ascending ancestor closure of tracks->joints) / tracks: see retarget_into;
// tracks may be null, else its joints are set.
constexpr int kBlockFrames = 32;  // ~140 kB of source and target motion for 38 joints: fits L2

double limb_vector_pass(const Skeleton& target, const LegChains& legs, double scale, const RetargetOptions& options,
                        const LimbVectorSource& src, HingeHints* hinge, RotationCopier* copier, int copied_frames,
                        RootScaler* scaler,
                        Motion* motion, std::vector<std::array<LegFrameState, 2>>* states, RetargetScratch* scratch,
                        const std::vector<int>& pose_closure, JointTracks* tracks) {
  Motion& m = *motion;
  const int n = target.num_joints();
  const int frames = m.num_frames;
  assert(src.num_frames == frames);
  states->resize(static_cast<size_t>(frames));
  const int left_toe = toe_point(legs.left());
  const int right_toe = toe_point(legs.right());
  const std::vector<int> joints =
      ancestor_closure(target, std::array<int, 4>{legs.left().ankle, legs.right().ankle, left_toe, right_toe});
  const std::vector<int> ankle_joints =
      ancestor_closure(target, std::array<int, 2>{legs.left().ankle, legs.right().ankle});
  const std::vector<int> leg_joints = leg_subtree(target, joints, legs);

  std::vector<Eigen::Vector3d> tgt_pos(static_cast<size_t>(n)), tgt_inc(static_cast<size_t>(n), Eigen::Vector3d::Zero());
  std::vector<Eigen::Quaterniond> tgt_rot(static_cast<size_t>(n));
  // Track joints the pass does not compute anyway.
  std::vector<int> extra_joints;
  size_t slots = 0;
  if (tracks != nullptr) {
    std::vector<char> done(static_cast<size_t>(n), 0);
    for (int j : ankle_joints) done[static_cast<size_t>(j)] = 1;
    for (int j : leg_joints) done[static_cast<size_t>(j)] = 1;
    for (int j : pose_closure) {
      if (!done[static_cast<size_t>(j)]) extra_joints.push_back(j);
    }
    slots = tracks->joints.size();
    tracks->num_frames = frames;
    tracks->positions.resize(static_cast<size_t>(frames) * slots);
    tracks->rotations.resize(static_cast<size_t>(frames) * slots);
    scratch->pose_increments_m.resize(static_cast<size_t>(frames) * pose_closure.size());
  }
  std::vector<double>& d_source = scratch->source_heights_m;
  std::vector<double>& d_target = scratch->target_heights_m;
  d_source.resize(static_cast<size_t>(frames));
  d_target.resize(static_cast<size_t>(frames));
  const double g = options.ground_height_m;
  const size_t lt = static_cast<size_t>(left_toe), rt = static_cast<size_t>(right_toe);

  Eigen::Quaterniond* q = nullptr;
  const Eigen::Vector3d* t = nullptr;
  // partial_fk's arithmetic for one joint of the current frame, keeping the parent-rotated
  // translation (the increment over the parent's position) for the poses.
  auto fk_joint = [&](int j) {
    const size_t ju = static_cast<size_t>(j);
    const int p = target.joints[ju].parent;
    if (p < 0) {
      tgt_rot[ju] = q[j];
      tgt_pos[ju] = t[j];
    } else {
      const size_t pu = static_cast<size_t>(p);
      tgt_rot[ju] = tgt_rot[pu] * q[j];
      tgt_inc[ju] = tgt_rot[pu] * t[j];
      tgt_pos[ju] = tgt_pos[pu] + tgt_inc[ju];
    }
  };

  for (int f = 0; f < frames; ++f) {
    const size_t fu = static_cast<size_t>(f);
    if (f % kBlockFrames == 0) {  // steps a and c of the next block
      const int end = std::min(frames, f + kBlockFrames);
      if (end > copied_frames) copier->frames(std::max(f, copied_frames), end);
      scaler->frames(f, end);
    }
    q = m.rotations.data() + m.index(f, 0);
    t = m.translations.data() + m.index(f, 0);
    for (int j : ankle_joints) fk_joint(j);
    std::array<LegFrameState, 2>& st = (*states)[fu];
    for (size_t side = 0; side < 2; ++side) {  // d
      st[side] = solve_leg_frame(target, legs.legs[side], side, scale, *hinge, src.leg_vector_m[fu][side],
                                 tgt_pos.data(), tgt_rot.data(), q);
    }
    for (size_t side = 0; side < 2; ++side) {  // e
      const LegChain& leg = legs.legs[side];
      // The knee's new global, as partial_fk forms it from the new hip and knee locals.
      const int p = target.joints[static_cast<size_t>(leg.hip)].parent;
      const Eigen::Quaterniond hip_rot = p < 0 ? q[leg.hip] : tgt_rot[static_cast<size_t>(p)] * q[leg.hip];
      const Eigen::Quaterniond knee_rot = hip_rot * q[leg.knee];
      q[leg.ankle] = (knee_rot.conjugate() * src.ankle_global[fu][side]).normalized();
    }
    for (int j : leg_joints) fk_joint(j);  // the legs' globals after d and e
    d_source[fu] = src.lowest_toe_y_m[fu] - g;  // f: D and D'
    d_target[fu] = std::min(tgt_pos[lt].y(), tgt_pos[rt].y()) - g;
    if (tracks != nullptr) {
      for (int j : extra_joints) fk_joint(j);
      Eigen::Quaterniond* rot_out = tracks->rotations.data() + fu * slots;
      for (size_t k = 0; k < slots; ++k) rot_out[k] = tgt_rot[static_cast<size_t>(tracks->joints[k])];
      Eigen::Vector3d* inc_out = scratch->pose_increments_m.data() + fu * pose_closure.size();
      for (size_t k = 0; k < pose_closure.size(); ++k) {
        inc_out[k] = tgt_inc[static_cast<size_t>(pose_closure[k])];  // unused for a root
      }
    }
  }

  double delta = 0.0;
  if (frames > 0) {
    if (options.ground_match == GroundMatch::Paper) {
      delta = *std::min_element(d_source.begin(), d_source.end()) - *std::min_element(d_target.begin(), d_target.end());
    } else {
      delta = quantile(d_source, options.robust_percentile, &scratch->quantile) -
              quantile(d_target, options.robust_percentile, &scratch->quantile);
    }
  }
  // Joint 0 is the top carrier and has no parent: its translation is world space.
  // With tracks, in the same loop: positions after the delta, added up as partial_fk adds
  // them (rotations and increments do not depend on the root's translation).
  for (int f = 0; f < frames; ++f) {
    m.translation(f, 0).y() += delta;
    if (tracks != nullptr) {
      const Eigen::Vector3d* tf = m.translations.data() + m.index(f, 0);
      const Eigen::Vector3d* inc = scratch->pose_increments_m.data() + static_cast<size_t>(f) * pose_closure.size();
      for (size_t k = 0; k < pose_closure.size(); ++k) {
        const size_t j = static_cast<size_t>(pose_closure[k]);
        const int p = target.joints[j].parent;
        tgt_pos[j] = p < 0 ? tf[j] : Eigen::Vector3d(tgt_pos[static_cast<size_t>(p)] + inc[k]);
      }
      Eigen::Vector3d* pos_out = tracks->positions.data() + static_cast<size_t>(f) * slots;
      for (size_t k = 0; k < slots; ++k) pos_out[k] = tgt_pos[static_cast<size_t>(tracks->joints[k])];
    }
  }
  return delta;
}

}  // namespace

Status retarget_into(const Clip& source, const LegChains& legs, const Skeleton& target,
                     const RetargetOptions& options, RetargetResult* out, RetargetScratch* scratch,
                     const LimbVectorSource* prepared, std::span<const int> tracked_joints,
                     JointTracks* tracks) {
  if (Status st = validate_retarget_input(source.skeleton, target, legs); !st.ok()) {
    Error e = st.error();
    e.file = source.info.source_path;
    return e;
  }
  if (!std::isfinite(options.ground_height_m) || !(options.robust_percentile >= 0.0 && options.robust_percentile <= 1.0)) {
    return make_error(ErrorCode::InvalidArgument, source.info.source_path, 0, 0,
                      "retarget options: the ground height must be finite and the percentile within [0, 1]");
  }
  if (options.lock_blend_frames < 0 || options.lock_blend_frames > kMaxLockBlendFrames) {
    return make_error(ErrorCode::InvalidArgument, source.info.source_path, 0, 0,
                      "retarget options: the lock blend must be 0 to " + std::to_string(kMaxLockBlendFrames) +
                          " frames, got " + std::to_string(options.lock_blend_frames));
  }
  RetargetScratch local_scratch;
  if (scratch == nullptr) scratch = &local_scratch;
  const bool limb_vector = solves_legs(options.method);
  if (prepared == nullptr && limb_vector) {
    prepare_limb_vector_source(source, legs, &scratch->source);
    prepared = &scratch->source;
  }
  assert(prepared == nullptr || prepared->num_frames == source.motion.num_frames);
  const Skeleton& src_skel = source.skeleton;
  RetargetResult& r = *out;
  r.skeleton = target;
  r.scale = compute_scale(src_skel, target, legs);
  r.ground_delta_m = 0.0;
  r.unreachable_frames = 0;
  r.lock_released_frames = 0;
  if (prepared != nullptr) {
    r.root_carriers = prepared->root_carriers;
  } else {
    r.root_carriers = find_root_carriers(src_skel, source.motion);
  }
  if (!limb_vector) {
    copy_rotations_to(src_skel, source.motion, target, r.root_carriers, &r.motion);  // a
    if (options.method != RetargetMethod::Copy) {
      scale_root_translation(target, r.root_carriers, r.scale, options, &r.motion);  // b, c
    }
  }
  if (limb_vector) {
    // a and c run block by block inside the d-f pass; the anchor of c needs frame 0 copied.
    RotationCopier copier(src_skel, source.motion, target, r.root_carriers, &r.motion);
    const int copied = std::min(source.motion.num_frames, 1);
    copier.frames(0, copied);
    RootScaler scaler(target, r.root_carriers, r.scale, options, &r.motion);
    std::vector<int> pose_closure;
    if (tracks != nullptr) {
      tracks->joints = track_joints(tracked_joints, target.num_joints());
      pose_closure = ancestor_closure(target, tracks->joints);
    }
    HingeHints hinge(source.motion, legs);
    r.ground_delta_m = limb_vector_pass(target, legs, r.scale, options, *prepared, &hinge, &copier, copied, &scaler,
                                        &r.motion, &r.legs, scratch, pose_closure, tracks);  // a, c, d-f
    if (options.method == RetargetMethod::ContactLock) {
      const std::array<FootPhases, 2>* phases = &prepared->contact_phases;
      if (!prepared->has_contact_phases) {
        // The contacts the metrics find by default (pipeline::load_clip's floor estimate).
        const GlobalPoses poses = forward_kinematics(src_skel, source.motion);
        const double floor_m = estimate_floor(src_skel, poses, legs).height_m;
        scratch->phases = contact_phases(detect_contacts(poses, source.motion.frame_time_s, legs, floor_m));
        phases = &scratch->phases;
      }
      r.lock_released_frames = contact_lock_pass(target, legs, *phases, options.lock_blend_frames, &hinge, &r.motion,
                                                 &r.legs, &scratch->lock, pose_closure, tracks);
    }
  } else {
    r.legs.assign(static_cast<size_t>(source.motion.num_frames), {});
    if (tracks != nullptr) forward_kinematics_tracks(target, r.motion, tracked_joints, tracks);
  }
  for (const auto& frame : r.legs) {
    if (!frame[0].reachable || !frame[1].reachable) ++r.unreachable_frames;
  }
  return Ok{};
}

Result<RetargetResult> retarget(const Clip& source, const LegChains& legs, const Skeleton& target,
                                const RetargetOptions& options) {
  RetargetResult out;
  if (Status st = retarget_into(source, legs, target, options, &out); !st.ok()) return st.error();
  return out;
}

}  // namespace footfall::core
