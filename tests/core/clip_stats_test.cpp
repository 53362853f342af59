#include "core/clip_stats.h"

#include "core/floor.h"
#include "core/kinematics.h"
#include "core/proportions.h"
#include "tests/core/synthetic_humanoid.h"
#include "tests/test_support.h"

namespace footfall::core {
namespace {

using test::humanoid_legs;
using test::make_walk_clip;

struct Measured {
  Clip clip;
  LegChains legs;
  RetargetOptions options;
  RetargetResult result;
  ClipMetrics source_metrics, metrics;
  RetargetInvariants invariants;
};

Measured measure(const char* preset, RetargetMethod method, GroundMatch ground) {
  Measured m;
  m.clip = make_walk_clip();
  m.legs = humanoid_legs(m.clip.skeleton);
  m.options.method = method;
  m.options.ground_match = ground;
  m.options.ground_height_m = 0.01;
  const Skeleton target = *apply_proportions(m.clip.skeleton, m.legs, *proportion_preset(preset));
  m.result = *retarget(m.clip, m.legs, target, m.options);
  GlobalPoses source, poses;
  forward_kinematics(m.clip.skeleton, m.clip.motion, &source);
  forward_kinematics(m.result.skeleton, m.result.motion, &poses);
  m.source_metrics = measure_source(source, m.clip.motion.frame_time_s, m.legs,
                                    estimate_floor(m.clip.skeleton, source, m.legs).height_m);
  RetargetReference reference;
  reference.scale = m.result.scale;
  reference.ground_height_m = m.options.ground_height_m;
  m.metrics = measure_retarget(source, m.source_metrics.contacts, poses, m.clip.motion.frame_time_s,
                               pelvis_joint(m.clip.skeleton, m.legs), reference);
  m.invariants = measure_invariants(m.clip, m.legs, m.result, m.options.ground_height_m);
  return m;
}

RetargetStats summarise(const Measured& m) {
  return summarise_retarget({"walk", "walk.bvh", "00", "child", "preset child"}, m.options,
                            m.clip.skeleton, m.legs, m.result, m.source_metrics, m.metrics, m.invariants.summary);
}

TEST(ClipStats, TheRecordHoldsTheResultsMetricsAndInvariants) {
  const Measured m = measure("child", RetargetMethod::LimbVector, GroundMatch::Robust);
  const RetargetStats s = summarise(m);
  EXPECT_EQ(s.subject.clip, "walk");
  EXPECT_EQ(s.subject.target_spec, "preset child");
  EXPECT_EQ(s.method, RetargetMethod::LimbVector);
  EXPECT_EQ(s.ground_match, GroundMatch::Robust);
  EXPECT_EQ(s.ground_height_m, 0.01);
  EXPECT_EQ(s.scale, m.result.scale);
  EXPECT_EQ(s.ground_delta_m, m.result.ground_delta_m);
  EXPECT_NE(s.ground_delta_m, 0.0);
  EXPECT_EQ(s.unreachable_frames, m.result.unreachable_frames);
  EXPECT_NEAR(s.source_leg_m, 0.87, 1e-12);  // thigh 0.45 + shin 0.42
  EXPECT_NEAR(s.target_leg_m, s.scale * s.source_leg_m, 1e-12);
  EXPECT_EQ(s.source.num_frames, m.clip.motion.num_frames);
  EXPECT_EQ(s.source.scale, 1.0);
  EXPECT_EQ(s.retarget.scale, m.result.scale);
  EXPECT_EQ(s.retarget.distorted.frames, m.metrics.distorted.frames);
  EXPECT_EQ(s.retarget.sliding_m_s.p99, m.metrics.sliding_m_s.p99);
  EXPECT_EQ(s.retarget.published.phys_err_mm, m.metrics.published.phys_err_mm);
  EXPECT_EQ(s.retarget.root_path_ratio, m.metrics.root_path_ratio);
  EXPECT_TRUE(s.retarget.root_path_ratio.has_value());
  EXPECT_FALSE(s.source.root_path_ratio.has_value());
  EXPECT_EQ(s.source.contact_frames[0], m.source_metrics.contacts.foot_frames(0));
  EXPECT_EQ(s.source.contact_frames[1], m.source_metrics.contacts.foot_frames(1));
  EXPECT_EQ(s.invariants.max_direction_error_deg, m.invariants.summary.max_direction_error_deg);
  EXPECT_EQ(s.invariants.target_min_toe_height_m, m.invariants.summary.target_min_toe_height_m);
  EXPECT_EQ(method_label(s), "limb-vector-robust");
}

TEST(ClipStats, AMethodWithoutStepFHasNoGroundMatch) {
  const Measured m = measure("child", RetargetMethod::RootScale, GroundMatch::Paper);
  const RetargetStats s = summarise(m);
  EXPECT_EQ(s.method, RetargetMethod::RootScale);
  EXPECT_FALSE(s.ground_match.has_value());
  EXPECT_EQ(s.ground_delta_m, 0.0);
  EXPECT_EQ(method_label(s), "root-scale");
}

TEST(ClipStats, ContactFramesCountEachFootsPlantedFrames) {
  ClipMetrics m;
  m.num_frames = 3;
  m.contacts.num_frames = 3;
  m.contacts.in_contact.assign(3 * kNumFeet * kNumFootPoints, 0);
  auto plant = [&](int frame, int foot, int point) {
    m.contacts.in_contact[(static_cast<size_t>(frame) * kNumFeet + static_cast<size_t>(foot)) * kNumFootPoints +
                          static_cast<size_t>(point)] = 1;
  };
  plant(0, 0, 0);
  plant(1, 0, 1);
  plant(1, 0, 0);  // two points, one frame
  plant(2, 1, 0);
  const MetricsSummary s = summarise_metrics(m);
  EXPECT_EQ(s.contact_frames[0], 2);
  EXPECT_EQ(s.contact_frames[1], 1);
}

TEST(ClipStats, EmptyMetricsSummariseToZeroContactFrames) {
  const MetricsSummary s = summarise_metrics(ClipMetrics{});
  EXPECT_EQ(s.num_frames, 0);
  EXPECT_EQ(s.contact_frames[0], 0);
  EXPECT_EQ(s.contact_frames[1], 0);
  EXPECT_FALSE(s.foot_path_ratio.has_value());
}

}  // namespace
}  // namespace footfall::core
