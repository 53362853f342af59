// Contact-lock (core/retarget.h, "contact-lock"): the source's contact phases, the lock's
// blend weight and the lock's pass over a limb-vector result.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "core/leg_ik.h"
#include "core/retarget.h"
#include "core/retarget_detail.h"
#include "core/rotation.h"

namespace footfall::core {

using namespace retarget_detail;

namespace {

// Calls fn(begin, end) for every maximal run of frames [begin, end) of [0, frames) where
// in(f) holds.
template <typename In, typename Fn>
void for_each_run(int frames, In in, Fn fn) {
  for (int f = 0; f < frames;) {
    if (!in(f)) {
      ++f;
      continue;
    }
    const int begin = f;
    while (f < frames && in(f)) ++f;
    fn(begin, f);
  }
}

std::vector<ContactPhase> point_phases(const FootContacts& contacts, int foot, int point) {
  std::vector<ContactPhase> out;
  for_each_run(
      contacts.num_frames, [&](int f) { return contacts.point(f, foot, point); },
      [&](int begin, int end) { out.push_back({begin, end}); });
  return out;
}

// Below this a horizontal vector (metres) has no heading.
constexpr double kTinyHorizontal_m = 1e-9;

// Heading of a horizontal vector (x, z): the angle about +Y from +Z, so that turning by a
// about +Y adds a.
double heading(const Eigen::Vector2d& xz) { return std::atan2(xz.x(), xz.y()); }

Eigen::Vector2d horizontal(const Eigen::Vector3d& v) { return {v.x(), v.z()}; }

// (x, z) of v turned by a about +Y.
Eigen::Vector2d turned(const Eigen::Vector2d& xz, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * xz.x() + s * xz.y(), -s * xz.x() + c * xz.y()};
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return rad_to_deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

// One lock over its phases (ascending, disjoint), as retarget.h ("contact-lock") describes:
// add(f, weight, weighted move) for every frame of a phase or a blend. held(begin, end): the
// held value of the phase [begin, end); move(f, held): held - value(f); zero: T's zero.
// Phases at most blend_frames apart are one: the lock holds through the gap.
template <class T, class Held, class Move, class Add>
void add_lock(const std::vector<ContactPhase>& given, int frames, int blend_frames, const T& zero, Held held,
              Move move, Add add) {
  constexpr int kFar = 1 << 30;
  std::vector<ContactPhase> phases;
  for (const ContactPhase& p : given) {
    if (!phases.empty() && p.begin - phases.back().end <= blend_frames) {
      phases.back().end = p.end;
    } else {
      phases.push_back(p);
    }
  }
  for (size_t i = 0; i < phases.size(); ++i) {
    const int begin = std::max(phases[i].begin, 0), end = std::min(phases[i].end, frames);
    if (end <= begin) continue;
    const auto h = held(begin, end);
    for (int f = begin; f < end; ++f) add(f, 1.0, move(f, h));
    const int before = std::min(blend_frames, begin - (i > 0 ? phases[i - 1].end : -kFar));
    const int after = std::min(blend_frames, (i + 1 < phases.size() ? phases[i + 1].begin : kFar) - end);
    const bool two = end - begin >= 2;
    const T first = move(begin, h), last = move(end - 1, h);
    const T first_slope = two ? T(move(begin + 1, h) - first) : zero;
    const T last_slope = two ? T(last - move(end - 2, h)) : zero;
    // The move fades as 1 - S(u) from the edge's move, plus a Hermite term u (1 - u)^2 that
    // carries the edge's rate of change and decays to zero slope: C1 at both ends.
    for (int k = 1; k <= after && end - 1 + k < frames; ++k) {
      const double u = static_cast<double>(k) / (after + 1);
      const double w = 1.0 - lock_blend_weight(u);
      add(end - 1 + k, w, T(w * last + ((after + 1) * u * (1.0 - u) * (1.0 - u)) * last_slope));
    }
    for (int k = 1; k <= before && begin - k >= 0; ++k) {
      const double u = static_cast<double>(k) / (before + 1);
      const double w = 1.0 - lock_blend_weight(u);
      add(begin - k, w, T(w * first - ((before + 1) * u * (1.0 - u) * (1.0 - u)) * first_slope));
    }
  }
}

}  // namespace

std::array<FootPhases, 2> contact_phases(const FootContacts& contacts) {
  std::array<FootPhases, 2> out;
  for (int foot = 0; foot < kNumFeet; ++foot) {
    FootPhases& p = out[static_cast<size_t>(foot)];
    const auto& joints = contacts.joints[static_cast<size_t>(foot)];
    const int ankle = static_cast<int>(FootPoint::Ankle);
    if (joints[static_cast<size_t>(ankle)] >= 0) p.heel = point_phases(contacts, foot, ankle);
    // The toe joint, or the toe tip where the leg has none.
    int toe = static_cast<int>(FootPoint::Toe);
    if (joints[static_cast<size_t>(toe)] < 0) toe = static_cast<int>(FootPoint::ToeTip);
    if (joints[static_cast<size_t>(toe)] >= 0) {
      p.toe_joint = joints[static_cast<size_t>(toe)];
      p.toe = point_phases(contacts, foot, toe);
    }
  }
  return out;
}

void set_contact_phases(const FootContacts& contacts, LimbVectorSource* source) {
  source->contact_phases = contact_phases(contacts);
  source->has_contact_phases = true;
}

double lock_blend_weight(double u) {
  if (!(u > 0.0)) return 0.0;
  if (u >= 1.0) return 1.0;
  return u * u * u * (u * (6.0 * u - 15.0) + 10.0);
}

namespace retarget_detail {

int contact_lock_pass(const Skeleton& target, const LegChains& legs, const std::array<FootPhases, 2>& phases,
                      int blend_frames, HingeHints* hinge, Motion* motion,
                      std::vector<std::array<LegFrameState, 2>>* states, std::vector<std::array<LockFrame, 2>>* lock,
                      const std::vector<int>& pose_closure, JointTracks* tracks) {
  Motion& m = *motion;
  const int frames = m.num_frames;
  const int n = target.num_joints();
  std::vector<std::array<LockFrame, 2>>& lf = *lock;
  lf.assign(static_cast<size_t>(frames), {});

  // The toe each foot's toe lock and yaw use: a joint below the ankle, or none.
  std::array<int, 2> toe{-1, -1};
  std::vector<int> points{legs.left().ankle, legs.right().ankle};
  for (size_t side = 0; side < 2; ++side) {
    const int j = phases[side].toe_joint;
    const int ankle = legs.legs[side].ankle;
    if (j >= 0 && j < n && j != ankle && is_ancestor_or_self(target, ankle, j)) {
      toe[side] = j;
      points.push_back(j);
    }
  }
  const std::vector<int> foot_closure = ancestor_closure(target, points);
  const std::vector<int> ankle_closure =
      ancestor_closure(target, std::array<int, 2>{legs.left().ankle, legs.right().ankle});
  std::vector<Eigen::Vector3d> pos(static_cast<size_t>(n));
  std::vector<Eigen::Quaterniond> rot(static_cast<size_t>(n));

  // Per foot: its heel phases, its toe phases (with a toe) and its foot phases (either).
  std::array<std::vector<ContactPhase>, 2> foot_phases;
  for (size_t side = 0; side < 2; ++side) {
    for (const std::vector<ContactPhase>* list : {&phases[side].heel, &phases[side].toe}) {
      if (list == &phases[side].toe && toe[side] < 0) continue;
      for (const ContactPhase& p : *list) {
        for (int f = std::max(p.begin, 0); f < std::min(p.end, frames); ++f) lf[static_cast<size_t>(f)][side].in_phase = true;
      }
    }
    for_each_run(
        frames, [&](int f) { return lf[static_cast<size_t>(f)][side].in_phase; },
        [&](int begin, int end) { foot_phases[side].push_back({begin, end}); });
    // Limb-vector's ankle and foot over the phases and their blends.
    for (const ContactPhase& p : foot_phases[side]) {
      for (int f = std::max(p.begin - blend_frames, 0); f < std::min(p.end + blend_frames, frames); ++f) {
        lf[static_cast<size_t>(f)][side].in_window = true;
      }
    }
  }
  for (int f = 0; f < frames; ++f) {
    std::array<LockFrame, 2>& l = lf[static_cast<size_t>(f)];
    if (!l[0].in_window && !l[1].in_window) continue;
    partial_fk(target, m, f, foot_closure, pos.data(), rot.data());
    for (size_t side = 0; side < 2; ++side) {
      const size_t ankle = static_cast<size_t>(legs.legs[side].ankle);
      l[side].ankle_m = pos[ankle];
      if (toe[side] >= 0) l[side].foot_m = pos[static_cast<size_t>(toe[side])] - pos[ankle];
    }
  }

  for (size_t side = 0; side < 2; ++side) {
    const auto at = [&](int f) -> LockFrame& { return lf[static_cast<size_t>(f)][side]; };
    if (toe[side] >= 0) {
      // Yaw: to the foot phase's mean heading. A foot with no heading (pointing straight
      // down) in a frame is not turned there.
      add_lock(
          foot_phases[side], frames, blend_frames, 0.0,
          [&](int begin, int end) {
            Eigen::Vector2d sum = Eigen::Vector2d::Zero();
            for (int f = begin; f < end; ++f) sum += horizontal(at(f).foot_m);
            return sum.norm() > kTinyHorizontal_m ? std::optional<double>(heading(sum)) : std::nullopt;
          },
          [&](int f, const std::optional<double>& mean) {
            const Eigen::Vector2d v = horizontal(at(f).foot_m);
            return mean && v.norm() > kTinyHorizontal_m ? std::remainder(*mean - heading(v), 2.0 * kPi) : 0.0;
          },
          [&](int f, double w, double move) {
            at(f).yaw_weight += w;
            at(f).yaw_rad += move;
          });
    }
    // Heel: at the phase's mean position.
    const auto mean_of = [&](int begin, int end, const auto& value) {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (int f = begin; f < end; ++f) sum += value(f);
      return Eigen::Vector2d(sum / static_cast<double>(end - begin));
    };
    // A point held at its phase's mean position (x, z): value(f) its limb-vector position,
    // its lock's weight and move in LockFrame::*weight and ::*move.
    const auto add_point_lock = [&](const std::vector<ContactPhase>& list, const auto& value, double LockFrame::*weight,
                                    Eigen::Vector2d LockFrame::*move) {
      add_lock(
          list, frames, blend_frames, Eigen::Vector2d(Eigen::Vector2d::Zero()),
          [&](int begin, int end) { return mean_of(begin, end, value); },
          [&](int f, const Eigen::Vector2d& held) { return Eigen::Vector2d(held - value(f)); },
          [&](int f, double w, const Eigen::Vector2d& step) {
            at(f).*weight += w;
            at(f).*move += step;
          });
    };
    const auto ankle_xz = [&](int f) { return horizontal(at(f).ankle_m); };
    add_point_lock(phases[side].heel, ankle_xz, &LockFrame::heel_weight, &LockFrame::heel_move_m);
    // Toe: at the phase's mean position after the yaw.
    if (toe[side] >= 0) {
      const auto toe_xz = [&](int f) {
        return Eigen::Vector2d(ankle_xz(f) + turned(horizontal(at(f).foot_m), at(f).yaw_rad));
      };
      add_point_lock(phases[side].toe, toe_xz, &LockFrame::toe_weight, &LockFrame::toe_move_m);
    }
    // The ankle's move: both locks combined.
    for (int f = 0; f < frames; ++f) {
      LockFrame& l = at(f);
      if (!l.in_window) continue;
      const double wh = std::min(l.heel_weight, 1.0), wt = std::min(l.toe_weight, 1.0);
      l.weight = std::min(l.yaw_weight, 1.0);
      if (!(l.heel_weight + l.toe_weight > 0.0)) continue;
      const double w = 1.0 - (1.0 - wh) * (1.0 - wt);
      l.shift_m = w * (l.heel_move_m + l.toe_move_m) / (l.heel_weight + l.toe_weight);
      l.weight = std::max(l.weight, w);
    }
  }

  // The legs reach the moved ankles; the feet take the turned orientation.
  int released_frames = 0;
  const size_t slots = tracks != nullptr ? tracks->joints.size() : 0;
  for (int f = 0; f < frames; ++f) {
    const size_t fu = static_cast<size_t>(f);
    const std::array<LockFrame, 2>& l = lf[fu];
    if (!(l[0].weight > 0.0) && !(l[1].weight > 0.0)) continue;
    partial_fk(target, m, f, ankle_closure, pos.data(), rot.data());
    Eigen::Quaterniond* q = m.rotations.data() + m.index(f, 0);
    bool changed = false, released = false;
    for (size_t side = 0; side < 2; ++side) {
      if (!(l[side].weight > 0.0)) continue;
      const LegChain& leg = legs.legs[side];
      const size_t hip = static_cast<size_t>(leg.hip), knee = static_cast<size_t>(leg.knee),
                   ankle = static_cast<size_t>(leg.ankle);
      LegFrameState& st = (*states)[fu][side];
      const int p = target.joints[hip].parent;
      Eigen::Quaterniond hip_local = q[leg.hip], knee_local = q[leg.knee];
      if (l[side].shift_m.x() != 0.0 || l[side].shift_m.y() != 0.0) {
        const auto solve = [&](const Eigen::Vector3d& goal) {
          return solve_target_leg(leg, side, hinge, pos.data(), rot.data(), goal);
        };
        const Eigen::Vector3d move(l[side].shift_m.x(), 0.0, l[side].shift_m.y());
        LegIkResult ik = solve(pos[ankle] + move);
        if (!ik.reached) {
          // Out of reach: the lock gives way as far as the leg needs, so the ankle goes as far
          // towards the held position as the leg reaches (the root t in [0, 1] of
          // |d + t move| = thigh + shin, d = limb-vector's hip -> ankle).
          st.lock_released = true;
          released = true;
          const Eigen::Vector3d d = pos[ankle] - pos[hip];
          const double reach = (pos[knee] - pos[hip]).norm() + (pos[ankle] - pos[knee]).norm();
          const double mm = move.squaredNorm(), dm = d.dot(move), dd = d.squaredNorm() - reach * reach;
          const double disc = dm * dm - mm * dd;
          const double t = disc >= 0.0 ? std::clamp((-dm + std::sqrt(disc)) / mm, 0.0, 1.0) : 0.0;
          ik = solve(pos[ankle] + t * move);
          if (!ik.reached) continue;
        }
        const Eigen::Quaterniond parent_rot = p >= 0 ? rot[static_cast<size_t>(p)] : Eigen::Quaterniond::Identity();
        hip_local = (parent_rot.conjugate() * ik.hip_global).normalized();
        knee_local = (ik.hip_global.conjugate() * ik.knee_global).normalized();
        st.lock_turn_deg = angle_deg(pos[ankle] - pos[hip], ik.ankle_world_m - pos[hip]);
      }
      // The knee's new global, as partial_fk forms it from the new hip and knee locals.
      const Eigen::Quaterniond hip_rot = p < 0 ? hip_local : Eigen::Quaterniond(rot[static_cast<size_t>(p)] * hip_local);
      const Eigen::Quaterniond knee_rot = hip_rot * knee_local;
      const Eigen::Quaterniond foot =
          Eigen::Quaterniond(Eigen::AngleAxisd(l[side].yaw_rad, Eigen::Vector3d::UnitY())) * rot[ankle];
      q[leg.hip] = hip_local;
      q[leg.knee] = knee_local;
      q[leg.ankle] = (knee_rot.conjugate() * foot).normalized();
      st.lock_weight = l[side].weight;
      changed = true;
    }
    released_frames += released ? 1 : 0;
    if (changed && tracks != nullptr) {
      partial_fk(target, m, f, pose_closure, pos.data(), rot.data());
      Eigen::Vector3d* pos_out = tracks->positions.data() + fu * slots;
      Eigen::Quaterniond* rot_out = tracks->rotations.data() + fu * slots;
      for (size_t k = 0; k < slots; ++k) {
        const size_t j = static_cast<size_t>(tracks->joints[k]);
        pos_out[k] = pos[j];
        rot_out[k] = rot[j];
      }
    }
  }
  return released_frames;
}

}  // namespace retarget_detail
}  // namespace footfall::core
