#include "core/metrics.h"

#include <vector>

#include "tests/core/synthetic_walk.h"
#include "tests/test_support.h"

namespace footfall::core {
namespace {

// Frames where a flag is set, for comparison with the frames a test broke.
template <typename Pick>
std::vector<int> frames_where(const ClipMetrics& m, Pick pick) {
  std::vector<int> out;
  for (int f = 0; f < m.num_frames; ++f) {
    if (pick(m.flags[static_cast<size_t>(f)])) out.push_back(f);
  }
  return out;
}
std::vector<int> range(int from, int to) {
  std::vector<int> out;
  for (int f = from; f <= to; ++f) out.push_back(f);
  return out;
}
const auto kPen = [](const FrameFlags& f) { return f.penetration; };
const auto kFlo = [](const FrameFlags& f) { return f.floating; };
const auto kSli = [](const FrameFlags& f) { return f.sliding; };
const auto kDri = [](const FrameFlags& f) { return f.drift; };
const auto kAny = [](const FrameFlags& f) { return f.distorted(); };

// Table 1 of the paper: target thigh 0.195 m, shin 0.341 m; the walk's legs are 0.45 / 0.44.
constexpr double kTableThigh = 0.195;
constexpr double kTableShin = 0.341;
constexpr double kTableScale = (kTableThigh + kTableShin) / (0.45 + 0.44);

class WalkMetrics : public ::testing::Test {
 protected:
  void SetUp() override {
    walk_ = test::make_walk();
    src_ = forward_kinematics(walk_.skeleton, walk_.motion);
    dt_ = walk_.motion.frame_time_s;
    contacts_ = detect_contacts(src_, dt_, walk_.legs, 0.0);
    pelvis_ = pelvis_joint(walk_.skeleton, walk_.legs);
  }
  ClipMetrics against_source(const GlobalPoses& target, double scale = 1.0) const {
    RetargetReference ref;
    ref.scale = scale;
    return measure_retarget(src_, contacts_, target, dt_, pelvis_, ref);
  }
  const LegChain& left() const { return walk_.legs.left(); }

  test::Walk walk_;
  GlobalPoses src_;
  double dt_ = 0.0;
  FootContacts contacts_;
  int pelvis_ = -1;
};

TEST_F(WalkMetrics, AFaithfulCopyAtScaleOneHasNoFlags) {
  const ClipMetrics m = against_source(src_);
  EXPECT_EQ(m.num_frames, src_.num_frames);
  EXPECT_EQ(m.distorted.frames, 0);
  EXPECT_DOUBLE_EQ(m.drift_m.max, 0.0);
  EXPECT_LT(m.sliding_m_s.max, 1e-9);
  ASSERT_TRUE(m.root_path_ratio.has_value());
  EXPECT_NEAR(*m.root_path_ratio, 1.0, 1e-9);
}

TEST_F(WalkMetrics, SinkingAPlantedFootFlagsPenetrationOnExactlyThoseFrames) {
  GlobalPoses dst = src_;
  test::shift(&dst, {left().ankle, left().toe, left().toe_tip}, 20, 40, Eigen::Vector3d(0, -0.05, 0));
  const ClipMetrics m = against_source(dst);
  EXPECT_EQ(frames_where(m, kPen), range(20, 40));
  EXPECT_EQ(frames_where(m, kAny), range(20, 40));
  EXPECT_NEAR(m.penetration_m.max, 0.05, 1e-9);
  EXPECT_EQ(m.penetration.frames, 21);
  EXPECT_NEAR(m.penetration.share, 21.0 / m.num_frames, 1e-12);
}

TEST_F(WalkMetrics, LiftingAPlantedFootFlagsFloatingOnExactlyThoseFrames) {
  GlobalPoses dst = src_;
  test::shift(&dst, {left().ankle, left().toe, left().toe_tip}, 20, 40, Eigen::Vector3d(0, 0.05, 0));
  const ClipMetrics m = against_source(dst);
  EXPECT_EQ(frames_where(m, kFlo), range(20, 40));
  EXPECT_EQ(frames_where(m, kAny), range(20, 40));
  EXPECT_NEAR(m.floating_m.max, 0.05, 1e-9);
}

TEST_F(WalkMetrics, SlidingAPlantedFootFlagsSlidingOnExactlyThoseFrames) {
  // The left foot is planted in frames 0-71; it creeps forward at 0.6 m/s in 20-40 and
  // keeps the gained offset afterwards.
  GlobalPoses dst = src_;
  for (int f = 20; f < dst.num_frames; ++f) {
    const double moved = 0.6 * dt_ * (std::min(f, 40) - 20);
    test::shift(&dst, {left().ankle, left().toe, left().toe_tip}, f, f, Eigen::Vector3d(0, 0, moved));
  }
  const ClipMetrics m = against_source(dst);
  EXPECT_EQ(frames_where(m, kSli), range(20, 40));
  EXPECT_EQ(frames_where(m, kAny), range(20, 40));
  EXPECT_NEAR(m.sliding_m_s.max, 0.6, 1e-6);
  EXPECT_GT(m.published.skate_mm, 0.0);
}

TEST_F(WalkMetrics, DriftingTheRootFlagsDriftOnExactlyThoseFrames) {
  GlobalPoses dst = src_;
  test::shift(&dst, {pelvis_}, 50, 80, Eigen::Vector3d(0.10, 0, 0));
  const ClipMetrics m = against_source(dst);
  EXPECT_EQ(frames_where(m, kDri), range(50, 80));
  EXPECT_EQ(frames_where(m, kAny), range(50, 80));
  EXPECT_NEAR(m.drift_m.max, 0.10, 1e-9);
}

TEST_F(WalkMetrics, UniformSixtyPercentWithScaledRootIsFlaggedNowhere) {
  const Skeleton small = test::walk_skeleton(0.6 * 0.45, 0.6 * 0.44, 0.6, 0.6);
  const GlobalPoses dst = test::retarget_copy(walk_, small, 0.6);
  const ClipMetrics m = against_source(dst, 0.6);
  EXPECT_EQ(m.distorted.frames, 0);
  EXPECT_LT(m.penetration_m.max, 1e-9);
  EXPECT_LT(m.floating_m.max, 1e-9);
  EXPECT_LT(m.sliding_m_s.max, 1e-9);
  EXPECT_LT(m.drift_m.max, 1e-9);
  ASSERT_TRUE(m.root_path_ratio && m.foot_path_ratio);
  EXPECT_NEAR(*m.root_path_ratio, 0.6, 1e-9);
  EXPECT_NEAR(*m.foot_path_ratio, 0.6, 1e-9);
  EXPECT_NEAR(measure_foot_scale(src_, dst, contacts_.joints, 1.0), 0.6, 1e-9);
  EXPECT_DOUBLE_EQ(m.published.penetrate_mm, 0.0);
  EXPECT_DOUBLE_EQ(m.published.float_mm, 0.0);
}

TEST_F(WalkMetrics, CopyOntoTheTableOneLegsIsHeavilyDistortedAndRootScaleLess) {
  const Skeleton table = test::walk_skeleton(kTableThigh, kTableShin);
  const ClipMetrics copy = against_source(test::retarget_copy(walk_, table, 1.0), kTableScale);
  const ClipMetrics root_scale = against_source(test::retarget_copy(walk_, table, kTableScale), kTableScale);
  // Copy: the root stays at the source's height on legs 0.35 m shorter, so planted feet
  // float, and it travels the source's distance, so it drifts from the scaled path.
  EXPECT_GT(copy.floating.share, 0.5);
  EXPECT_GT(copy.drift.share, 0.5);
  EXPECT_GT(copy.distorted.share, 0.9);
  // Root-scale: the unscaled pelvis drop and feet leave the scaled root too low (every frame
  // penetrates, as the paper's step f would correct), and the copied angles on legs of other
  // proportions still move the planted feet, but far less than copy.
  EXPECT_EQ(root_scale.drift.frames, 0);
  EXPECT_EQ(root_scale.floating.frames, 0);
  EXPECT_GT(root_scale.penetration.share, 0.9);
  EXPECT_GT(root_scale.sliding.frames, 0);
  EXPECT_LT(root_scale.sliding.frames * 4, copy.sliding.frames);
  EXPECT_LT(root_scale.sliding_m_s.max, copy.sliding_m_s.max);
}

TEST_F(WalkMetrics, GivesTheSameShareOfDistortedFramesAtEveryFrameRate) {
  const Skeleton table = test::walk_skeleton(kTableThigh, kTableShin);
  double shares[2];
  const double rates[2] = {120.0, 30.0};
  for (int i = 0; i < 2; ++i) {
    test::WalkParams p;
    p.fps = rates[i];
    const test::Walk w = test::make_walk(p);
    const GlobalPoses src = forward_kinematics(w.skeleton, w.motion);
    const FootContacts c = detect_contacts(src, w.motion.frame_time_s, w.legs, 0.0);
    RetargetReference ref;
    ref.scale = kTableScale;
    const ClipMetrics m = measure_retarget(src, c, test::retarget_copy(w, table, kTableScale), w.motion.frame_time_s,
                                           pelvis_, ref);
    shares[i] = m.sliding.share;
  }
  EXPECT_GT(shares[0], 0.0);
  EXPECT_NEAR(shares[1], shares[0], 0.05);
}

TEST_F(WalkMetrics, MeasuresTheSourceAgainstItsOwnContactLevels) {
  const ClipMetrics clean = measure_source(src_, dt_, walk_.legs, 0.0);
  EXPECT_EQ(clean.distorted.frames, 0);
  EXPECT_EQ(clean.drift_m.samples, 0);
  EXPECT_DOUBLE_EQ(clean.published.penetrate_mm, 0.0);
  EXPECT_FALSE(clean.root_path_ratio.has_value());

  GlobalPoses sunk = src_;
  test::shift(&sunk, {left().ankle, left().toe, left().toe_tip}, 20, 40, Eigen::Vector3d(0, -0.05, 0));
  const ClipMetrics m = measure_source(sunk, dt_, walk_.legs, 0.0);
  EXPECT_EQ(frames_where(m, kPen), range(20, 40));
  EXPECT_TRUE(frames_where(m, kFlo).empty());
}

TEST_F(WalkMetrics, ReportsPhysDiffPenetrateAndFloatInMillimetres) {
  // At least one foot is planted in every frame of the walk, so moving the whole target by
  // 2 cm moves the lowest foot point by 2 cm in every frame.
  GlobalPoses down = src_;
  GlobalPoses up = src_;
  for (int j = 0; j < src_.num_joints; ++j) {
    test::shift(&down, {j}, 0, src_.num_frames - 1, Eigen::Vector3d(0, -0.02, 0));
    test::shift(&up, {j}, 0, src_.num_frames - 1, Eigen::Vector3d(0, 0.02, 0));
  }
  const ClipMetrics clean = against_source(src_);
  EXPECT_DOUBLE_EQ(clean.published.penetrate_mm, 0.0);
  EXPECT_DOUBLE_EQ(clean.published.float_mm, 0.0);
  const ClipMetrics d = against_source(down);
  EXPECT_NEAR(d.published.penetrate_mm, 20.0, 1e-6);
  EXPECT_DOUBLE_EQ(d.published.float_mm, 0.0);
  const ClipMetrics u = against_source(up);
  EXPECT_NEAR(u.published.float_mm, 20.0, 1e-6);
  EXPECT_NEAR(u.published.phys_err_mm, u.published.float_mm + u.published.penetrate_mm + u.published.skate_mm, 1e-9);
  // Neither moves a flag: 2 cm is inside the 3 cm thresholds.
  EXPECT_EQ(d.distorted.frames + u.distorted.frames, 0);
}

TEST_F(WalkMetrics, CountsFootSkatingPairsLikeGmd) {
  // The left foot skates at 1 m/s along +x for frames 20-50 of its stance (0-71).
  GlobalPoses dst = src_;
  for (int f = 20; f < dst.num_frames; ++f) {
    const double moved = 1.0 * dt_ * (std::min(f, 50) - 20);
    test::shift(&dst, {left().ankle, left().toe, left().toe_tip}, f, f, Eigen::Vector3d(moved, 0, 0));
  }
  const ClipMetrics m = against_source(dst);
  // The synthetic swing leaves and lands low and fast, which GMD's definition already counts
  // as skating; the skate adds at most its 30 pairs (20-21 ... 49-50), fewer where the 0.25 s
  // moving average (30 frames) is pulled below 0.5 m/s at its ends.
  const double pairs = m.num_frames - 1;
  const double clean = against_source(src_).published.foot_skating_ratio;
  EXPECT_GT(m.published.foot_skating_ratio, clean + 10.0 / pairs);
  EXPECT_LE(m.published.foot_skating_ratio, clean + 30.0 / pairs + 1e-12);
}

TEST(PelvisJoint, IsTheNearestCommonAncestorOfTheHips) {
  const test::Walk w = test::make_walk();
  EXPECT_EQ(pelvis_joint(w.skeleton, w.legs), 0);
  // Bandai-like: a static joint_Root above Hips.
  Skeleton s;
  s.joints.resize(4);
  s.joints[0].name = "joint_Root";
  s.joints[1].name = "Hips";
  s.joints[1].parent = 0;
  s.joints[2].name = "UpperLeg_L";
  s.joints[2].parent = 1;
  s.joints[3].name = "UpperLeg_R";
  s.joints[3].parent = 1;
  LegChains legs;
  legs.legs[0].hip = 2;
  legs.legs[1].hip = 3;
  EXPECT_EQ(pelvis_joint(s, legs), 1);
  EXPECT_EQ(pelvis_joint(s, LegChains{}), 0);
}

TEST(Summarise, GivesMeanNinetyNinthPercentileAndMax) {
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i);
  const QuantityStats s = summarise(&v);
  EXPECT_EQ(s.samples, 101);
  EXPECT_DOUBLE_EQ(s.mean, 50.0);
  EXPECT_DOUBLE_EQ(s.p99, 99.0);
  EXPECT_DOUBLE_EQ(s.max, 100.0);
  std::vector<double> empty;
  EXPECT_EQ(summarise(&empty).samples, 0);
}

// A planted toe that skates at 0.6 m/s, copied onto a body 0.6 x the size: the published
// ratio (fixed 0.5 m/s) no longer sees the copy's 0.36 m/s, the leg-scaled one finds exactly
// the source's ratio and 0.6 x its Skate.
TEST(LegScaledSkating, AUniformlyScaledCopyHasTheSourcesRatioAndScaledSkate) {
  test::WalkParams p;
  p.stance_slide_m_s = 0.6;
  p.ankle_height_m = 0.05;  // toes on the floor when planted
  p.hip_height_m = 0.87;
  const test::Walk w = test::make_walk(p);
  const GlobalPoses src = forward_kinematics(w.skeleton, w.motion);
  const double dt = w.motion.frame_time_s;
  const ClipMetrics source = measure_source(src, dt, w.legs, 0.0);
  const PublishedMeasures& s = source.published;
  EXPECT_GT(s.foot_skating_ratio, 0.2);
  EXPECT_GT(s.skate_mm, 1.0);
  EXPECT_EQ(s.foot_skating_ratio_leg_scaled, s.foot_skating_ratio);
  EXPECT_EQ(s.skate_leg_scaled_mm, s.skate_mm);
  const Skeleton small = test::walk_skeleton(0.6 * p.thigh_m, 0.6 * p.shin_m, 0.6, 0.6);
  const GlobalPoses dst = test::retarget_copy(w, small, 0.6);
  RetargetReference ref;
  ref.scale = 0.6;
  const ClipMetrics m =
      measure_retarget(src, source.contacts, dst, dt, pelvis_joint(w.skeleton, w.legs), ref);
  EXPECT_NEAR(m.published.foot_skating_ratio_leg_scaled, s.foot_skating_ratio, 1e-12);
  EXPECT_NEAR(m.published.skate_leg_scaled_mm, 0.6 * s.skate_mm, 1e-9);
  EXPECT_NEAR(m.published.skate_planted_leg_scaled_mm, 0.6 * s.skate_planted_leg_scaled_mm, 1e-9);
  EXPECT_LT(m.published.foot_skating_ratio, 0.5 * s.foot_skating_ratio);
}

}  // namespace
}  // namespace footfall::core
