#include "core/retarget_invariants.h"

#include <algorithm>

#include "core/kinematics.h"
#include "core/proportions.h"
#include "core/rotation.h"
#include "tests/core/synthetic_humanoid.h"
#include "tests/test_support.h"

namespace footfall::core {
namespace {

using test::humanoid_legs;
using test::make_walk_clip;

Skeleton preset_target(const Skeleton& s, const char* name) {
  return *apply_proportions(s, humanoid_legs(s), *proportion_preset(name));
}

TEST(RetargetInvariants, LimbVectorKeepsLegDirectionsLengthRatioAndFeet) {
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  for (const char* preset : {"paper-table1", "long-shins", "child", "long-legs"}) {
    const Skeleton target = preset_target(clip.skeleton, preset);
    auto r = retarget(clip, legs, target);
    ASSERT_TRUE(r.ok());
    const RetargetInvariants inv = measure_invariants(clip, legs, *r);
    EXPECT_EQ(inv.summary.frames, clip.motion.num_frames);
    EXPECT_LT(inv.summary.unreachable_frames, clip.motion.num_frames / 10) << preset;
    EXPECT_LT(inv.summary.max_direction_error_deg, 0.1) << preset;
    EXPECT_LT(inv.summary.max_length_ratio_error, 1e-4) << preset;
    EXPECT_LT(inv.summary.max_foot_orientation_error_deg, 0.1) << preset;
    EXPECT_EQ(inv.summary.unreachable_frames, r->unreachable_frames);
  }
}

// The pipeline's fast path (measure_invariants_into on packed tracks of a few joints) must
// give what the whole-skeleton measurement gives, bit for bit, for every method and for a
// toe-less leg (the toe point is then the ankle).
void expect_same_invariants(const Clip& clip, const LegChains& legs, const RetargetResult& r, double ground) {
  const RetargetInvariants whole = measure_invariants(clip, legs, r, ground);
  JointTracks src, tgt;
  // Slot order differs between the two tracks on purpose: lookups go by joint.
  std::vector<int> joints = limb_vector_source_joints(legs);
  gather_tracks(forward_kinematics(clip.skeleton, clip.motion), joints, &src);
  std::reverse(joints.begin(), joints.end());
  joints.push_back(0);
  forward_kinematics_tracks(r.skeleton, r.motion, joints, &tgt);
  RetargetInvariants fast;
  fast.frames.resize(3);  // stale contents must not leak through
  measure_invariants_into(src, tgt, legs, r, ground, &fast);
  const InvariantSummary& a = whole.summary;
  const InvariantSummary& b = fast.summary;
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.unreachable_frames, b.unreachable_frames);
  EXPECT_EQ(a.unreachable_leg_frames, b.unreachable_leg_frames);
  EXPECT_EQ(a.max_direction_error_deg, b.max_direction_error_deg);
  EXPECT_EQ(a.mean_direction_error_deg, b.mean_direction_error_deg);
  EXPECT_EQ(a.max_length_ratio_error, b.max_length_ratio_error);
  EXPECT_EQ(a.max_foot_orientation_error_deg, b.max_foot_orientation_error_deg);
  EXPECT_EQ(a.mean_foot_orientation_error_deg, b.mean_foot_orientation_error_deg);
  EXPECT_EQ(a.max_direction_error_all_deg, b.max_direction_error_all_deg);
  EXPECT_EQ(a.source_min_toe_height_m, b.source_min_toe_height_m);
  EXPECT_EQ(a.target_min_toe_height_m, b.target_min_toe_height_m);
  ASSERT_EQ(whole.frames.size(), fast.frames.size());
  for (size_t f = 0; f < whole.frames.size(); ++f) {
    for (size_t side = 0; side < 2; ++side) {
      EXPECT_EQ(whole.frames[f][side].direction_error_deg, fast.frames[f][side].direction_error_deg);
      EXPECT_EQ(whole.frames[f][side].length_ratio, fast.frames[f][side].length_ratio);
      EXPECT_EQ(whole.frames[f][side].foot_orientation_error_deg, fast.frames[f][side].foot_orientation_error_deg);
      EXPECT_EQ(whole.frames[f][side].reachable, fast.frames[f][side].reachable);
    }
  }
}

TEST(RetargetInvariants, FromTracksEqualTheWholeSkeletonMeasurementBitForBit) {
  const Clip clip = make_walk_clip();
  LegChains legs = humanoid_legs(clip.skeleton);
  for (RetargetMethod m : {RetargetMethod::Copy, RetargetMethod::RootScale, RetargetMethod::LimbVector}) {
    RetargetOptions o;
    o.method = m;
    o.ground_height_m = 0.02;
    auto r = retarget(clip, legs, preset_target(clip.skeleton, "long-legs"), o);
    ASSERT_TRUE(r.ok());
    expect_same_invariants(clip, legs, *r, o.ground_height_m);
  }
  legs.legs[0].toe_tip = -1;  // the left toe point is the ankle
  auto r = retarget(clip, legs, preset_target(clip.skeleton, "child"));
  ASSERT_TRUE(r.ok());
  expect_same_invariants(clip, legs, *r, 0.0);
}

TEST(RetargetInvariants, CopyAndRootScaleBreakTheInvariantsWhenProportionsDiffer) {
  // The check must be able to fail: without steps d-f, paper-table1 legs point elsewhere.
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  const Skeleton target = preset_target(clip.skeleton, "paper-table1");
  RetargetOptions o;
  o.method = RetargetMethod::RootScale;
  auto r = retarget(clip, legs, target, o);
  ASSERT_TRUE(r.ok());
  const RetargetInvariants inv = measure_invariants(clip, legs, *r);
  EXPECT_GT(inv.summary.max_direction_error_deg, 1.0);
  EXPECT_GT(inv.summary.max_length_ratio_error, 1e-3);  // measured 0.003 on this walk
}

TEST(RetargetInvariants, PaperGroundRuleKeepsTheLowestToeTipHeight) {
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  RetargetOptions o;
  o.ground_match = GroundMatch::Paper;
  for (const char* preset : {"paper-table1", "long-shins", "child"}) {
    auto r = retarget(clip, legs, preset_target(clip.skeleton, preset), o);
    ASSERT_TRUE(r.ok());
    const RetargetInvariants inv = measure_invariants(clip, legs, *r);
    EXPECT_NEAR(inv.summary.target_min_toe_height_m, inv.summary.source_min_toe_height_m, 1e-3) << preset;
  }
}

TEST(RetargetInvariants, RetargetingToTheSourceSkeletonChangesNothing) {
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  for (RetargetMethod m : {RetargetMethod::Copy, RetargetMethod::RootScale, RetargetMethod::LimbVector}) {
    RetargetOptions o;
    o.method = m;
    auto r = retarget(clip, legs, preset_target(clip.skeleton, "identity"), o);
    ASSERT_TRUE(r.ok());
    const RetargetInvariants inv = measure_invariants(clip, legs, *r);
    EXPECT_LT(inv.summary.max_direction_error_all_deg, 1e-6);
    EXPECT_LT(inv.summary.max_length_ratio_error, 1e-9);
    EXPECT_LT(inv.summary.max_foot_orientation_error_deg, 1e-6);
    const GlobalPoses a = forward_kinematics(clip.skeleton, clip.motion);
    const GlobalPoses b = forward_kinematics(r->skeleton, r->motion);
    double worst = 0.0;
    for (size_t k = 0; k < a.positions.size(); ++k) worst = std::max(worst, (a.positions[k] - b.positions[k]).norm());
    EXPECT_LT(worst, 1e-6);
  }
}

TEST(RetargetInvariants, Uniform60WithRootScaleIsTheScaledSourceAboutTheGround) {
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  RetargetOptions o;
  o.method = RetargetMethod::RootScale;
  auto r = retarget(clip, legs, preset_target(clip.skeleton, "uniform-60"), o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->scale, 0.6, 1e-12);
  const GlobalPoses a = forward_kinematics(clip.skeleton, clip.motion);
  const GlobalPoses b = forward_kinematics(r->skeleton, r->motion);
  double worst = 0.0;
  for (size_t k = 0; k < a.positions.size(); ++k) worst = std::max(worst, (b.positions[k] - 0.6 * a.positions[k]).norm());
  EXPECT_LT(worst, 1e-12);
  // The paper's special case: same proportions, so the leg invariants already hold.
  const RetargetInvariants inv = measure_invariants(clip, legs, *r);
  EXPECT_LT(inv.summary.max_direction_error_all_deg, 1e-6);
  EXPECT_LT(inv.summary.max_length_ratio_error, 1e-12);
}

TEST(RetargetInvariants, HoldForSampledTargetsOnEveryReachableFrame) {
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  int checked = 0;
  for (const BodyProportions& p : sample_proportions(2024, 12, SamplingSpec{})) {
    auto target = apply_proportions(clip.skeleton, legs, p);
    ASSERT_TRUE(target.ok());
    auto r = retarget(clip, legs, *target);
    ASSERT_TRUE(r.ok());
    const RetargetInvariants inv = measure_invariants(clip, legs, *r);
    EXPECT_LT(inv.summary.max_direction_error_deg, 0.1) << p.name;
    EXPECT_LT(inv.summary.max_length_ratio_error, 1e-4) << p.name;
    EXPECT_LT(inv.summary.max_foot_orientation_error_deg, 0.1) << p.name;
    checked += inv.summary.frames - inv.summary.unreachable_frames;
  }
  EXPECT_GT(checked, 12 * 100);
}

TEST(RetargetInvariants, CountUnreachableLegFramesAsTheResultFlaggedThem) {
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  Skeleton target = clip.skeleton;
  for (const LegChain& leg : legs.legs) {
    target.joints[static_cast<size_t>(leg.knee)].offset = Eigen::Vector3d(0, -0.85, 0);
    target.joints[static_cast<size_t>(leg.ankle)].offset = Eigen::Vector3d(0, -0.02, 0);
  }
  auto r = retarget(clip, legs, target);
  ASSERT_TRUE(r.ok());
  const RetargetInvariants inv = measure_invariants(clip, legs, *r);
  int flagged = 0;
  for (const auto& f : r->legs) flagged += (!f[0].reachable) + (!f[1].reachable);
  EXPECT_GT(flagged, 0);
  EXPECT_EQ(inv.summary.unreachable_leg_frames, flagged);
  EXPECT_EQ(inv.summary.unreachable_frames, r->unreachable_frames);
  // Clamped frames keep the direction; only the length ratio departs from scale.
  EXPECT_LT(inv.summary.max_direction_error_all_deg, 1e-6);
}

// The knees turning about a fixed axis by theta(t) = a t^2 / 2: angular acceleration a in every
// frame, source and (copied) target alike; a target whose knees stay put has none.
TEST(RetargetInvariants, KneeAngularAccelerationIsTheSecondDifferenceOfTheKneesTurn) {
  Clip clip = make_walk_clip(60);
  const LegChains legs = humanoid_legs(clip.skeleton);
  const double a = 40.0;  // rad/s^2
  const double dt = clip.motion.frame_time_s;
  for (int f = 0; f < clip.motion.num_frames; ++f) {
    const double t = f * dt;
    for (const LegChain& leg : legs.legs) {
      clip.motion.rotation(f, leg.knee) = Eigen::AngleAxisd(0.5 * a * t * t, Eigen::Vector3d::UnitX());
    }
  }
  RetargetOptions copy;
  copy.method = RetargetMethod::Copy;
  auto r = retarget(clip, legs, clip.skeleton, copy);
  ASSERT_TRUE(r.ok());
  const InvariantSummary s = measure_invariants(clip, legs, *r).summary;
  EXPECT_NEAR(s.source_knee_peak_acceleration_deg_s2, rad_to_deg(a), 1e-4 * rad_to_deg(a));
  EXPECT_NEAR(s.source_knee_p99_acceleration_deg_s2, rad_to_deg(a), 1e-4 * rad_to_deg(a));
  EXPECT_NEAR(s.target_knee_peak_acceleration_deg_s2, rad_to_deg(a), 1e-4 * rad_to_deg(a));
  for (int f = 0; f < r->motion.num_frames; ++f) {
    for (const LegChain& leg : legs.legs) r->motion.rotation(f, leg.knee) = Eigen::Quaterniond::Identity();
  }
  const InvariantSummary still = measure_invariants(clip, legs, *r).summary;
  EXPECT_LT(still.target_knee_peak_acceleration_deg_s2, 1e-6);
  EXPECT_NEAR(still.source_knee_peak_acceleration_deg_s2, rad_to_deg(a), 1e-4 * rad_to_deg(a));
}

}  // namespace
}  // namespace footfall::core
