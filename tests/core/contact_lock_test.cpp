// Contact-lock (core/retarget.h, "contact-lock") on synthetic walks whose planted feet are
// still, slide by a known amount, or turn: the lock removes the slide, leaves still feet
// alone, blends without a step in position or velocity, and gives way where a leg cannot
// reach the held foot.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/contacts.h"
#include "core/kinematics.h"
#include "core/metrics.h"
#include "core/retarget.h"
#include "core/retarget_invariants.h"
#include "core/schema.h"
#include "tests/core/synthetic_walk.h"

namespace footfall::core {
namespace {

Clip walk_clip(const test::WalkParams& p) {
  const test::Walk w = test::make_walk(p);
  Clip c;
  c.skeleton = w.skeleton;
  c.motion = w.motion;
  c.info.source_path = "synthetic-walk";
  c.info.normalised = true;
  return c;
}

// A body with shorter legs in other proportions (thigh:shin 0.71 against the walk's 1.02),
// and a smaller pelvis and feet.
Skeleton small_target() { return test::walk_skeleton(0.25, 0.35, 0.67, 0.67); }

RetargetOptions with(RetargetMethod method, int blend_frames = 8) {
  RetargetOptions o;
  o.method = method;
  o.lock_blend_frames = blend_frames;
  return o;
}

struct Pair {
  RetargetResult limb, lock;
  GlobalPoses limb_poses, lock_poses;
};

Pair retarget_both(const Clip& clip, const LegChains& legs, const Skeleton& target, int blend_frames = 8) {
  Pair p;
  auto limb = retarget(clip, legs, target, with(RetargetMethod::LimbVector));
  auto lock = retarget(clip, legs, target, with(RetargetMethod::ContactLock, blend_frames));
  EXPECT_TRUE(limb.ok() && lock.ok());
  p.limb = std::move(*limb);
  p.lock = std::move(*lock);
  p.limb_poses = forward_kinematics(p.limb.skeleton, p.limb.motion);
  p.lock_poses = forward_kinematics(p.lock.skeleton, p.lock.motion);
  return p;
}

double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// The runs of frames in which the lock holds the leg fully (weight 1), at least `min` long.
std::vector<ContactPhase> held_runs(const RetargetResult& r, size_t side, int min = 10) {
  std::vector<ContactPhase> out;
  const int n = static_cast<int>(r.legs.size());
  for (int f = 0; f < n;) {
    if (r.legs[static_cast<size_t>(f)][side].lock_weight != 1.0) {
      ++f;
      continue;
    }
    const int b = f;
    while (f < n && r.legs[static_cast<size_t>(f)][side].lock_weight == 1.0) ++f;
    if (f - b >= min) out.push_back({b, f});
  }
  return out;
}

TEST(ContactLock, IsAMethodOfTheOneNamesTable) {
  EXPECT_EQ(parse_enum<RetargetMethod>(kRetargetMethodNames, "contact-lock"), RetargetMethod::ContactLock);
  EXPECT_EQ(method_name(RetargetMethod::ContactLock), "contact-lock");
  EXPECT_NE(enum_names_text<RetargetMethod>(kRetargetMethodNames).find("contact-lock"), std::string::npos);
  EXPECT_TRUE(solves_legs(RetargetMethod::ContactLock));
  EXPECT_TRUE(solves_legs(RetargetMethod::LimbVector));
  EXPECT_FALSE(solves_legs(RetargetMethod::RootScale));
}

TEST(ContactLock, BlendWeightIsSmoothWithFlatEnds) {
  EXPECT_EQ(lock_blend_weight(-1.0), 0.0);
  EXPECT_EQ(lock_blend_weight(0.0), 0.0);
  EXPECT_EQ(lock_blend_weight(1.0), 1.0);
  EXPECT_EQ(lock_blend_weight(2.0), 1.0);
  EXPECT_DOUBLE_EQ(lock_blend_weight(0.5), 0.5);
  const double h = 1e-4;
  // Slope 0 at both ends (one-sided differences of order h^2 or smaller), positive inside.
  EXPECT_LT(lock_blend_weight(h) / h, 1e-6);
  EXPECT_LT((1.0 - lock_blend_weight(1.0 - h)) / h, 1e-6);
  double prev = 0.0, max_slope = 0.0, max_curvature = 0.0;
  for (int i = 1; i <= 1000; ++i) {
    const double u = i / 1000.0;
    const double w = lock_blend_weight(u);
    EXPECT_GE(w, prev) << u;  // monotone
    prev = w;
    const double d1 = (lock_blend_weight(u + h) - lock_blend_weight(u - h)) / (2 * h);
    const double d2 = (lock_blend_weight(u + h) - 2 * w + lock_blend_weight(u - h)) / (h * h);
    max_slope = std::max(max_slope, d1);
    max_curvature = std::max(max_curvature, std::abs(d2));
  }
  // No jump in value or slope anywhere, including across 0 and 1 (slope 15/8 at the middle
  // is the largest; the curvature stays bounded, 10/sqrt(3) at most).
  EXPECT_NEAR(max_slope, 1.875, 1e-6);
  EXPECT_LT(max_curvature, 5.78);
}

TEST(ContactLock, LeavesAWalkWithStillFeetAsLimbVectorLeavesIt) {
  const Clip clip = walk_clip({});
  const LegChains legs = test::walk_legs();
  const Pair p = retarget_both(clip, legs, small_target());
  int locked = 0;
  for (const auto& frame : p.lock.legs) locked += (frame[0].lock_weight > 0.0) + (frame[1].lock_weight > 0.0);
  ASSERT_GT(locked, clip.motion.num_frames / 2) << "the lock must have engaged for the check to mean anything";
  EXPECT_EQ(p.lock.lock_released_frames, 0);
  double worst = 0.0;
  for (size_t i = 0; i < p.limb_poses.positions.size(); ++i) {
    worst = std::max(worst, (p.limb_poses.positions[i] - p.lock_poses.positions[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
  for (size_t i = 0; i < p.limb.motion.rotations.size(); ++i) {
    ASSERT_LT((p.limb.motion.rotations[i].coeffs() - p.lock.motion.rotations[i].coeffs()).cwiseAbs().maxCoeff(), 1e-9)
        << "rotation " << i;
  }
}

// Planted feet slide forward at 0.1 m/s (12 cm over a stance of 0.6 s; 0.83 mm a frame at
// 120 fps, scaled by the target's leg ratio).
test::WalkParams sliding_walk() {
  test::WalkParams p;
  p.stance_slide_m_s = 0.1;
  // Toes on the floor (y = 0) when planted, so the ground match puts the target's there too
  // and the scaled contact levels the metrics expect are where its feet stand.
  p.ankle_height_m = 0.05;
  p.hip_height_m = 0.87;
  return p;
}

TEST(ContactLock, HoldsASlidingPlantedFootStill) {
  const test::WalkParams params = sliding_walk();
  const Clip clip = walk_clip(params);
  const LegChains legs = test::walk_legs();
  const Pair p = retarget_both(clip, legs, small_target());
  const double slide_per_frame = p.lock.scale * params.stance_slide_m_s * clip.motion.frame_time_s;
  for (size_t side = 0; side < 2; ++side) {
    const int ankle = legs.legs[side].ankle;
    const std::vector<ContactPhase> held = held_runs(p.lock, side);
    ASSERT_GE(held.size(), 3u) << "side " << side;
    for (const ContactPhase& h : held) {
      const int last = h.end - 1;
      // Limb-vector keeps the source's slide, scaled; the lock holds the ankle still.
      EXPECT_NEAR(horizontal_distance(p.limb_poses.position(h.begin, ankle), p.limb_poses.position(last, ankle)),
                  slide_per_frame * (last - h.begin), 1e-6);
      for (int f = h.begin; f < h.end; ++f) {
        ASSERT_LT(horizontal_distance(p.lock_poses.position(f, ankle), p.lock_poses.position(h.begin, ankle)), 1e-9)
            << "side " << side << " frame " << f;
      }
    }
  }
  // Heights and the root are limb-vector's: the lock moves feet only in the ground plane.
  double height = 0.0;
  for (int f = 0; f < clip.motion.num_frames; ++f) {
    for (const LegChain& leg : legs.legs) {
      for (int j : {leg.ankle, leg.toe, leg.toe_tip}) {
        height = std::max(height, std::abs(p.lock_poses.position(f, j).y() - p.limb_poses.position(f, j).y()));
      }
    }
    ASSERT_EQ(p.lock.motion.translation(f, 0), p.limb.motion.translation(f, 0));
    ASSERT_EQ(p.lock.motion.rotation(f, 0).coeffs(), p.limb.motion.rotation(f, 0).coeffs());
  }
  EXPECT_LT(height, 1e-9);
  EXPECT_EQ(p.lock.ground_delta_m, p.limb.ground_delta_m);
  EXPECT_EQ(p.lock.lock_released_frames, 0);
}

TEST(ContactLock, RemovesTheKnownSlideFromTheSkate) {
  const test::WalkParams params = sliding_walk();
  const Clip clip = walk_clip(params);
  const LegChains legs = test::walk_legs();
  const Pair p = retarget_both(clip, legs, small_target());
  const GlobalPoses source = forward_kinematics(clip.skeleton, clip.motion);
  const double dt = clip.motion.frame_time_s;
  const FootContacts contacts = detect_contacts(source, dt, legs, 0.0);
  RetargetReference reference;
  reference.scale = p.lock.scale;
  const int pelvis = pelvis_joint(clip.skeleton, legs);
  const ClipMetrics limb = measure_retarget(source, contacts, p.limb_poses, dt, pelvis, reference);
  const ClipMetrics lock = measure_retarget(source, contacts, p.lock_poses, dt, pelvis, reference);
  // Every frame pair has a planted foot whose points all slide by the known amount: that is
  // limb-vector's Skate (give or take the first and last frames of swing near the ground).
  const double known_mm = 1000.0 * p.lock.scale * params.stance_slide_m_s * dt;
  EXPECT_NEAR(limb.published.skate_leg_scaled_mm, known_mm, 0.1 * known_mm);
  EXPECT_NEAR(limb.published.skate_planted_leg_scaled_mm, known_mm, 0.1 * known_mm);
  // The lock holds the planted points still: the planted Skate is gone and the Skate drops
  // by the known amount; what is left is catching up off the ground.
  EXPECT_LT(lock.published.skate_planted_leg_scaled_mm, 1e-6);
  EXPECT_GT(limb.published.skate_leg_scaled_mm - lock.published.skate_leg_scaled_mm, 0.9 * known_mm);
  // A still source has no slide for the lock to take away.
  const Clip still = walk_clip({});
  const Pair q = retarget_both(still, legs, small_target());
  const GlobalPoses still_source = forward_kinematics(still.skeleton, still.motion);
  const ClipMetrics still_limb = measure_retarget(still_source, detect_contacts(still_source, dt, legs, 0.0),
                                                  q.limb_poses, dt, pelvis, reference);
  EXPECT_LT(still_limb.published.skate_planted_leg_scaled_mm, 1e-9);
}

// The largest second difference (per frame, metres) of the ankles' horizontal paths.
double max_acceleration_per_frame(const GlobalPoses& poses, const LegChains& legs) {
  double worst = 0.0;
  for (const LegChain& leg : legs.legs) {
    for (int f = 1; f + 1 < poses.num_frames; ++f) {
      const Eigen::Vector3d a = poses.position(f + 1, leg.ankle) - 2.0 * poses.position(f, leg.ankle) +
                                poses.position(f - 1, leg.ankle);
      worst = std::max(worst, std::hypot(a.x(), a.z()));
    }
  }
  return worst;
}

TEST(ContactLock, BlendsWithoutAStepInPositionOrVelocity) {
  const Clip clip = walk_clip(sliding_walk());
  const LegChains legs = test::walk_legs();
  const Pair blended = retarget_both(clip, legs, small_target(), 8);
  const Pair switched = retarget_both(clip, legs, small_target(), 0);
  const double limb = max_acceleration_per_frame(blended.limb_poses, legs);
  const double with_blend = max_acceleration_per_frame(blended.lock_poses, legs);
  const double without = max_acceleration_per_frame(switched.lock_poses, legs);
  // The fastest step between neighbouring frames beyond limb-vector's own.
  const auto extra_step = [&](const Pair& p) {
    double worst = 0.0;
    for (const LegChain& leg : legs.legs) {
      for (int f = 1; f < clip.motion.num_frames; ++f) {
        worst = std::max(worst, horizontal_distance(p.lock_poses.position(f, leg.ankle), p.lock_poses.position(f - 1, leg.ankle)) -
                                    horizontal_distance(p.limb_poses.position(f, leg.ankle), p.limb_poses.position(f - 1, leg.ankle)));
      }
    }
    return worst;
  };
  // Each held foot is up to D = 2 cm (half a stance's slide, scaled) plus the lag of its
  // catching up away from limb-vector's. Blended over R = 8 frames that move costs at most
  // 1.875 D / (R + 1) = 4.2 mm of extra step and 5.8 D / (R + 1)^2 = 1.4 mm of extra second
  // difference per frame (the blend's peak slope and curvature), with the lag's share on top;
  // switched at once the whole move falls into one frame, a step in position (and so in
  // velocity).
  EXPECT_LT(extra_step(blended), 0.007);
  EXPECT_LT(with_blend, limb + 0.0025) << "limb-vector " << limb;
  EXPECT_GT(extra_step(switched), 0.015) << "the check must see a switched lock's jump";
  EXPECT_GT(without, limb + 0.01) << "the check must see a switched lock's jump";
}

TEST(ContactLock, HoldsTheMeanHeadingOfATurningFoot) {
  test::WalkParams params;
  params.stance_twist_rad = 0.2;  // the planted foot turns from -11.5 to +11.5 degrees
  const Clip clip = walk_clip(params);
  const LegChains legs = test::walk_legs();
  const Pair p = retarget_both(clip, legs, small_target());
  for (size_t side = 0; side < 2; ++side) {
    const LegChain& leg = legs.legs[side];
    const auto heading = [&](const GlobalPoses& g, int f) {
      const Eigen::Vector3d v = g.position(f, leg.toe) - g.position(f, leg.ankle);
      return std::atan2(v.x(), v.z());
    };
    const std::vector<ContactPhase> held = held_runs(p.lock, side, 30);  // whole stances
    ASSERT_GE(held.size(), 3u);
    for (const ContactPhase& h : held) {
      EXPECT_GT(std::abs(heading(p.limb_poses, h.end - 1) - heading(p.limb_poses, h.begin)), 0.2);
      for (int f = h.begin; f < h.end; ++f) {
        ASSERT_NEAR(heading(p.lock_poses, f), heading(p.lock_poses, h.begin), 1e-9) << "frame " << f;
        ASSERT_LT(horizontal_distance(p.lock_poses.position(f, leg.toe), p.lock_poses.position(h.begin, leg.toe)), 1e-9);
      }
    }
  }
}

TEST(ContactLock, GivesWayWhereTheLegCannotReachTheHeldFootAndFlagsIt) {
  // Long strides: a foot held at its stance's mean is beyond the leg at both ends of the
  // stance, while the source's foot, sliding along, stays within reach.
  test::WalkParams params;
  params.speed_m_s = 1.3;
  params.stance_slide_m_s = 0.25;
  const Clip clip = walk_clip(params);
  const LegChains legs = test::walk_legs();
  const Skeleton target = test::walk_skeleton(0.8 * params.thigh_m, 0.8 * params.shin_m, 0.8, 0.8);
  RetargetScratch scratch;
  RetargetResult lock;
  ASSERT_TRUE(retarget_into(clip, legs, target, with(RetargetMethod::ContactLock), &lock, &scratch).ok());
  auto limb = retarget(clip, legs, target, with(RetargetMethod::LimbVector));
  ASSERT_TRUE(limb.ok());
  const GlobalPoses limb_poses = forward_kinematics(limb->skeleton, limb->motion);
  const GlobalPoses lock_poses = forward_kinematics(lock.skeleton, lock.motion);
  int released_legs = 0, held_legs = 0;
  for (int f = 0; f < clip.motion.num_frames; ++f) {
    const size_t fu = static_cast<size_t>(f);
    bool any = false;
    for (size_t side = 0; side < 2; ++side) {
      const LegChain& leg = legs.legs[side];
      const LockFrame& l = scratch.lock[fu][side];
      const Eigen::Vector3d hip = limb_poses.position(f, leg.hip);
      const double reach = leg_length_m(target, leg);
      const Eigen::Vector3d goal = l.ankle_m + Eigen::Vector3d(l.shift_m.x(), 0.0, l.shift_m.y());
      const LegFrameState& st = lock.legs[fu][side];
      if (!(l.weight > 0.0)) continue;
      if (st.lock_released) {
        ++released_legs;
        any = true;
        // Flagged exactly where the held foot is out of reach; the leg is then straight,
        // its ankle on the way from limb-vector's towards the held position.
        EXPECT_GT((goal - hip).norm(), reach * (1.0 + 1e-9)) << "frame " << f;
        EXPECT_NEAR((lock_poses.position(f, leg.ankle) - hip).norm(), reach, 1e-6) << "frame " << f;
        EXPECT_LE(horizontal_distance(lock_poses.position(f, leg.ankle), goal),
                  horizontal_distance(limb_poses.position(f, leg.ankle), goal) + 1e-9);
      } else {
        ++held_legs;
        EXPECT_LE((goal - hip).norm(), reach * (1.0 + 1e-9)) << "frame " << f;
        EXPECT_LT((lock_poses.position(f, leg.ankle) - goal).norm(), 1e-6) << "frame " << f;
      }
    }
    if (any) {
      EXPECT_GT(lock.lock_released_frames, 0);
    }
  }
  EXPECT_GT(released_legs, 0);
  EXPECT_GT(held_legs, released_legs);
  int frames = 0;
  for (const auto& frame : lock.legs) frames += (frame[0].lock_released || frame[1].lock_released) ? 1 : 0;
  EXPECT_EQ(lock.lock_released_frames, frames);
}

TEST(ContactLock, PreparedPhasesAndTracksAgreeWithTheSelfContainedCall) {
  const Clip clip = walk_clip(sliding_walk());
  const LegChains legs = test::walk_legs();
  const Skeleton target = small_target();
  const RetargetOptions o = with(RetargetMethod::ContactLock);
  auto alone = retarget(clip, legs, target, o);
  ASSERT_TRUE(alone.ok());
  // The phases the pipeline sets from its contacts (default thresholds, the floor at 0 as
  // estimate_floor finds it for this walk) give the same result bit for bit, and the tracks
  // the pass returns are forward kinematics of the result, bit for bit.
  const GlobalPoses source = forward_kinematics(clip.skeleton, clip.motion);
  LimbVectorSource prepared;
  prepare_limb_vector_source(clip, legs, source, &prepared);
  EXPECT_FALSE(prepared.has_contact_phases);
  set_contact_phases(detect_contacts(source, clip.motion.frame_time_s, legs, 0.0), &prepared);
  ASSERT_TRUE(prepared.has_contact_phases);
  EXPECT_EQ(prepared.contact_phases[0].toe_joint, legs.left().toe);
  ASSERT_FALSE(prepared.contact_phases[0].heel.empty());
  RetargetResult out;
  RetargetScratch scratch;
  JointTracks tracks;
  const std::vector<int> joints = limb_vector_source_joints(legs);
  for (int pass = 0; pass < 2; ++pass) {  // the second reuses the buffers
    ASSERT_TRUE(retarget_into(clip, legs, target, o, &out, &scratch, &prepared, joints, &tracks).ok());
    ASSERT_EQ(out.motion.rotations.size(), alone->motion.rotations.size());
    for (size_t i = 0; i < out.motion.rotations.size(); ++i) {
      ASSERT_EQ(out.motion.rotations[i].coeffs(), alone->motion.rotations[i].coeffs()) << i;
      ASSERT_EQ(out.motion.translations[i], alone->motion.translations[i]) << i;
    }
    JointTracks fresh;
    forward_kinematics_tracks(out.skeleton, out.motion, joints, &fresh);
    ASSERT_EQ(tracks.joints, fresh.joints);
    for (size_t i = 0; i < fresh.positions.size(); ++i) {
      ASSERT_EQ(tracks.positions[i], fresh.positions[i]) << i;
      ASSERT_EQ(tracks.rotations[i].coeffs(), fresh.rotations[i].coeffs()) << i;
    }
  }
  // Limb-vector into the same buffers afterwards carries no lock state over.
  ASSERT_TRUE(retarget_into(clip, legs, target, with(RetargetMethod::LimbVector), &out, &scratch, &prepared).ok());
  EXPECT_EQ(out.lock_released_frames, 0);
  for (const auto& frame : out.legs) {
    for (const LegFrameState& st : frame) {
      ASSERT_EQ(st.lock_weight, 0.0);
      ASSERT_FALSE(st.lock_released);
    }
  }
}

TEST(ContactLock, RejectsABlendOutOfRange) {
  const Clip clip = walk_clip({});
  RetargetOptions o = with(RetargetMethod::ContactLock, -1);
  EXPECT_FALSE(retarget(clip, test::walk_legs(), small_target(), o).ok());
  o.lock_blend_frames = kMaxLockBlendFrames + 1;
  EXPECT_FALSE(retarget(clip, test::walk_legs(), small_target(), o).ok());
  o.lock_blend_frames = 0;
  EXPECT_TRUE(retarget(clip, test::walk_legs(), small_target(), o).ok());
}

}  // namespace
}  // namespace footfall::core
