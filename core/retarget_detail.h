// Private to core/retarget*.cpp and core/limb_vector_source.cpp: the helpers the
// retargeting steps share, and steps a and c in frame blocks (the per-step functions of
// core/retarget.h and the fused pass both run them).
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/error.h"
#include "core/kinematics.h"
#include "core/leg_chain.h"
#include "core/leg_ik.h"
#include "core/motion.h"
#include "core/retarget.h"
#include "core/skeleton.h"

namespace footfall::core::retarget_detail {

// The joints and all their ancestors, ascending, so a forward pass over the list visits
// every parent before its children. This is the "FK only of what is needed" of the method.
inline std::vector<int> ancestor_closure(const Skeleton& s, std::span<const int> joints) {
  std::vector<char> mark(static_cast<size_t>(s.num_joints()), 0);
  for (int j : joints) {
    for (int k = j; k >= 0 && !mark[static_cast<size_t>(k)]; k = s.joints[static_cast<size_t>(k)].parent) {
      mark[static_cast<size_t>(k)] = 1;
    }
  }
  std::vector<int> out;
  for (int j = 0; j < s.num_joints(); ++j) {
    if (mark[static_cast<size_t>(j)]) out.push_back(j);
  }
  return out;
}

// Global transforms of `joints` (an ancestor closure) in one frame, into arrays indexed by
// joint. Entries of other joints are left as they were.
inline void partial_fk(const Skeleton& s, const Motion& m, int frame, const std::vector<int>& joints,
                Eigen::Vector3d* pos, Eigen::Quaterniond* rot) {
  const Eigen::Quaterniond* q = m.rotations.data() + m.index(frame, 0);
  const Eigen::Vector3d* t = m.translations.data() + m.index(frame, 0);
  for (int j : joints) {
    const int p = s.joints[static_cast<size_t>(j)].parent;
    if (p < 0) {
      rot[j] = q[j];
      pos[j] = t[j];
    } else {
      rot[j] = rot[p] * q[j];
      pos[j] = pos[p] + rot[p] * t[j];
    }
  }
}

inline bool is_ancestor_or_self(const Skeleton& s, int ancestor, int j) {
  for (int k = j; k >= 0; k = s.joints[static_cast<size_t>(k)].parent) {
    if (k == ancestor) return true;
  }
  return false;
}

inline int toe_point(const LegChain& leg) { return leg.toe_tip >= 0 ? leg.toe_tip : leg.ankle; }

inline Error invalid(std::string message) {
  return make_error(ErrorCode::InvalidArgument, "", 0, 0, std::move(message));
}

inline const char* side_name(size_t side) { return side == 0 ? "left" : "right"; }

// p-quantile with linear interpolation between order statistics (position p * (n - 1)).
// buffer: scratch for a copy of values (reused between calls).
inline double quantile(std::span<const double> values, double p, std::vector<double>* buffer) {
  std::vector<double>& v = *buffer;
  v.assign(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo) + 1, v.end());
  return a + (pos - static_cast<double>(lo)) * (b - a);
}


// Hinge hint per leg, in the hip joint's frame: the source's mean thigh x shin, weighted
// by how much the knee bends. Used only where a copied leg is straight.
inline std::array<Eigen::Vector3d, 2> hinge_hints_local(const Motion& source, const LegChains& legs) {
  // One pass over the frames for both legs (each side's sum still adds its frames in order).
  std::array<Eigen::Vector3d, 2> hinge_local{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int f = 0; f < source.num_frames; ++f) {
    for (size_t side = 0; side < 2; ++side) {
      const LegChain& leg = legs.legs[side];
      const Eigen::Vector3d& thigh = source.translation(f, leg.knee);
      const Eigen::Vector3d shin = source.rotation(f, leg.knee) * source.translation(f, leg.ankle);
      hinge_local[side] += thigh.cross(shin);
    }
  }
  return hinge_local;
}

// hinge_hints_local of a source, computed on first use. Only a leg that the copy leaves
// straight reads its hint (solve_leg_ik asks for it only then), which real clips almost
// never have, while the sum is a pass over the whole source motion: beyond cache, scattered
// lines of every frame. One per call (not shared between threads).
class HingeHints {
 public:
  HingeHints(const Motion& source, const LegChains& legs) : source_(source), legs_(legs) {}
  const Eigen::Vector3d& operator[](size_t side) {
    if (!ready_) {
      value_ = hinge_hints_local(source_, legs_);
      ready_ = true;
    }
    return value_[side];
  }

 private:
  const Motion& source_;
  const LegChains& legs_;
  bool ready_ = false;
  std::array<Eigen::Vector3d, 2> value_{};
};

// solve_leg_ik for one leg of the target in one frame, from its globals pos / rot (a
// closure holding the leg) towards goal; the straight-leg hint comes from hinge (read only
// if the solver asks for it).
inline LegIkResult solve_target_leg(const LegChain& leg, size_t side, HingeHints* hinge, const Eigen::Vector3d* pos,
                                    const Eigen::Quaterniond* rot, const Eigen::Vector3d& goal) {
  const size_t hip = static_cast<size_t>(leg.hip), knee = static_cast<size_t>(leg.knee),
               ankle = static_cast<size_t>(leg.ankle);
  LegPose pose;
  pose.hip_world_m = pos[hip];
  pose.knee_world_m = pos[knee];
  pose.ankle_world_m = pos[ankle];
  pose.hip_global = rot[hip];
  pose.knee_global = rot[knee];
  // The hint in world space, computed only if the solver reads it (a straight leg).
  struct Hint {
    HingeHints* hints;
    size_t side;
    const Eigen::Quaterniond* hip_rot;
  } hint{hinge, side, &rot[hip]};
  return solve_leg_ik(
      pose, goal,
      [](void* context) {
        Hint& h = *static_cast<Hint*>(context);
        return Eigen::Vector3d(*h.hip_rot * (*h.hints)[h.side]);
      },
      &hint);
}

// ContactLock's pass over a limb-vector result in *motion (core/contact_lock.cpp; retarget.h,
// "contact-lock"): moves the legs in the frames of `phases`, sets the lock fields of
// *states, and, with tracks (their joints set, pose_closure their ascending ancestor
// closure), recomputes the tracks of the frames it changed. lock: scratch. Returns the frames
// with at least one released lock.
int contact_lock_pass(const Skeleton& target, const LegChains& legs, const std::array<FootPhases, 2>& phases,
                      int blend_frames, HingeHints* hinge, Motion* motion,
                      std::vector<std::array<LegFrameState, 2>>* states, std::vector<std::array<LockFrame, 2>>* lock,
                      const std::vector<int>& pose_closure, JointTracks* tracks);

// Step a in frame blocks: begin() sizes *motion (reusing its storage) and fixes the offset
// change per joint; frames(f0, f1) copies frames [f0, f1). begin() then frames(0, n) is
// copy_rotations.
class RotationCopier {
 public:
  RotationCopier(const Skeleton& source_skeleton, const Motion& source, const Skeleton& target,
                 std::span<const int> carriers, Motion* motion)
      : source_(source), out_(*motion), n_(static_cast<size_t>(target.num_joints())) {
    assert(source.num_joints == target.num_joints() && source_skeleton.num_joints() == target.num_joints());
    out_.frame_time_s = source.frame_time_s;
    out_.num_frames = source.num_frames;
    out_.num_joints = target.num_joints();
    out_.rotations.resize(source.rotations.size());
    out_.translations.resize(source.translations.size());
    // Offset change per joint; zero for carriers, which keep the source translation.
    offset_change_.resize(n_);
    for (size_t j = 0; j < n_; ++j) offset_change_[j] = target.joints[j].offset - source_skeleton.joints[j].offset;
    for (int c : carriers) offset_change_[static_cast<size_t>(c)].setZero();
  }
  void frames(int f0, int f1) {
    if (n_ == 0 || f1 <= f0) return;
    const size_t b = static_cast<size_t>(f0) * n_, e = static_cast<size_t>(f1) * n_;
    std::copy(source_.rotations.begin() + static_cast<std::ptrdiff_t>(b),
              source_.rotations.begin() + static_cast<std::ptrdiff_t>(e),
              out_.rotations.begin() + static_cast<std::ptrdiff_t>(b));
    // Per frame dst[j] = src[j] + offset_change[j], over the coordinates as one flat array
    // of doubles (Vector3d is three packed doubles), so the compiler vectorises the adds.
    static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
    const size_t width = 3 * n_;
    const double* change = offset_change_[0].data();
    for (int f = f0; f < f1; ++f) {
      const double* src = source_.translations[source_.index(f, 0)].data();
      double* dst = out_.translations[out_.index(f, 0)].data();
      for (size_t i = 0; i < width; ++i) dst[i] = src[i] + change[i];
    }
  }

 private:
  const Motion& source_;
  Motion& out_;
  size_t n_;
  std::vector<Eigen::Vector3d> offset_change_;
};


// Step c in frame blocks: the constructor fixes the anchor from frame 0 of *motion as it
// stands (so frame 0 must hold step a's result); frames(f0, f1) scales frames [f0, f1).
// Constructing it and calling frames(0, n) is scale_root_translation.
class RootScaler {
 public:
  RootScaler(const Skeleton& skeleton, std::span<const int> carriers, double scale, const RetargetOptions& options,
             Motion* motion)
      : skeleton_(skeleton), m_(*motion), scale_(scale), anchor_(0.0, options.ground_height_m, 0.0) {
    const size_t n = static_cast<size_t>(skeleton.num_joints());
    active_ = !carriers.empty() && m_.num_frames > 0;
    if (!active_) return;
    is_carrier_.assign(n, 0);
    for (int c : carriers) is_carrier_[static_cast<size_t>(c)] = 1;
    joints_ = ancestor_closure(skeleton, carriers);
    old_pos_.resize(n);
    new_pos_.resize(n);
    rot_.resize(n);
    // The root for the anchor: the deepest carrier of the chain of carriers from joint 0.
    int primary = carriers.front();
    for (int c : carriers) {
      if (is_ancestor_or_self(skeleton, primary, c)) primary = c;
    }
    if (options.anchor_first_frame) {
      partial_fk(skeleton, m_, 0, joints_, old_pos_.data(), rot_.data());
      anchor_.x() = old_pos_[static_cast<size_t>(primary)].x();
      anchor_.z() = old_pos_[static_cast<size_t>(primary)].z();
    }
  }
  void frames(int f0, int f1) {
    if (!active_) return;
    for (int f = f0; f < f1; ++f) {
      for (int j : joints_) {
        const size_t ju = static_cast<size_t>(j);
        const int p = skeleton_.joints[ju].parent;
        const Eigen::Quaterniond& q = m_.rotation(f, j);
        Eigen::Vector3d& t = m_.translation(f, j);
        if (p < 0) {
          old_pos_[ju] = t;
          rot_[ju] = q;
        } else {
          const size_t pu = static_cast<size_t>(p);
          old_pos_[ju] = old_pos_[pu] + rot_[pu] * t;
          rot_[ju] = rot_[pu] * q;
        }
        if (is_carrier_[ju]) {
          // Eq. 2 about the anchor: r' = a + scale * (r - a).
          new_pos_[ju] = anchor_ + scale_ * (old_pos_[ju] - anchor_);
          t = p < 0 ? new_pos_[ju]
                    : Eigen::Vector3d(rot_[static_cast<size_t>(p)].conjugate() *
                                      (new_pos_[ju] - new_pos_[static_cast<size_t>(p)]));
        } else {
          new_pos_[ju] = new_pos_[static_cast<size_t>(p)] + rot_[static_cast<size_t>(p)] * t;
        }
      }
    }
  }

 private:
  const Skeleton& skeleton_;
  Motion& m_;
  double scale_;
  Eigen::Vector3d anchor_;
  bool active_ = false;
  std::vector<char> is_carrier_;
  std::vector<int> joints_;
  std::vector<Eigen::Vector3d> old_pos_, new_pos_;
  std::vector<Eigen::Quaterniond> rot_;
};

}  // namespace footfall::core::retarget_detail
