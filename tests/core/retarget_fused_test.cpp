// retarget() / retarget_into() run steps d, e and f as one pass over the frames; these tests
// hold that pass to the step functions run one after another, bit for bit, and the
// caller-owned variants (retarget_into, measure_retarget_into, forward_kinematics_subset)
// to their allocating counterparts.
#include <cmath>
#include <vector>

#include "core/kinematics.h"
#include "core/metrics.h"
#include "core/retarget.h"
#include "tests/core/synthetic_humanoid.h"
#include "tests/test_support.h"

namespace footfall::core {
namespace {

using test::humanoid_legs;
using test::make_walk_clip;

// Steps a-f by the public step functions, in the order the method lists them.
RetargetResult stepwise(const Clip& clip, const LegChains& legs, const Skeleton& target, const RetargetOptions& o) {
  RetargetResult r;
  r.skeleton = target;
  r.scale = compute_scale(clip.skeleton, target, legs);
  r.root_carriers = find_root_carriers(clip.skeleton, clip.motion);
  r.motion = copy_rotations(clip.skeleton, clip.motion, target, r.root_carriers);
  scale_root_translation(target, r.root_carriers, r.scale, o, &r.motion);
  r.legs = solve_leg_vectors(clip.skeleton, clip.motion, target, legs, r.scale, &r.motion);
  restore_foot_orientation(clip.skeleton, clip.motion, target, legs, &r.motion);
  r.ground_delta_m = match_ground(clip.skeleton, clip.motion, target, legs, o, &r.motion);
  for (const auto& frame : r.legs) r.unreachable_frames += (!frame[0].reachable || !frame[1].reachable) ? 1 : 0;
  return r;
}

void expect_identical(const RetargetResult& a, const RetargetResult& b) {
  ASSERT_EQ(a.motion.num_frames, b.motion.num_frames);
  ASSERT_EQ(a.motion.rotations.size(), b.motion.rotations.size());
  ASSERT_EQ(a.motion.translations.size(), b.motion.translations.size());
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.ground_delta_m, b.ground_delta_m);
  EXPECT_EQ(a.unreachable_frames, b.unreachable_frames);
  EXPECT_EQ(a.root_carriers, b.root_carriers);
  for (size_t i = 0; i < a.motion.rotations.size(); ++i) {
    ASSERT_EQ(a.motion.rotations[i].coeffs(), b.motion.rotations[i].coeffs()) << "rotation " << i;
    ASSERT_EQ(a.motion.translations[i], b.motion.translations[i]) << "translation " << i;
  }
  ASSERT_EQ(a.legs.size(), b.legs.size());
  for (size_t f = 0; f < a.legs.size(); ++f) {
    for (size_t side = 0; side < 2; ++side) {
      EXPECT_EQ(a.legs[f][side].reachable, b.legs[f][side].reachable);
      EXPECT_EQ(a.legs[f][side].requested_length_m, b.legs[f][side].requested_length_m);
      EXPECT_EQ(a.legs[f][side].achieved_length_m, b.legs[f][side].achieved_length_m);
    }
  }
}

TEST(RetargetFused, LimbVectorEqualsTheStepFunctionsRunInOrderBitForBit) {
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  Skeleton unreachable = clip.skeleton;  // thigh 0.85, shin 0.02: many clamped frames
  for (const LegChain& leg : legs.legs) {
    unreachable.joints[static_cast<size_t>(leg.knee)].offset = Eigen::Vector3d(0, -0.85, 0);
    unreachable.joints[static_cast<size_t>(leg.ankle)].offset = Eigen::Vector3d(0, -0.02, 0);
  }
  for (const Skeleton& target : {test::paper_like_target(clip.skeleton), test::scaled_uniformly(clip.skeleton, 0.6),
                                 unreachable}) {
    for (GroundMatch rule : {GroundMatch::Paper, GroundMatch::Robust}) {
      RetargetOptions o;
      o.ground_match = rule;
      o.ground_height_m = 0.01;
      auto fused = retarget(clip, legs, target, o);
      ASSERT_TRUE(fused.ok());
      expect_identical(*fused, stepwise(clip, legs, target, o));
    }
  }
}

// A copied leg that is straight needs the hinge hint (the source's mean knee axis), which
// the pass sums only then. Straight knees in frames 10-19; the target's left thigh is longer,
// so there the left knee must bend, and the hint alone says which way.
TEST(RetargetFused, StraightLegsBendAboutTheSourcesMeanKneeAxis) {
  for (double flexion_sign : {1.0, -1.0}) {
    Clip clip = make_walk_clip();
    const LegChains legs = humanoid_legs(clip.skeleton);
    const int knee = legs.left().knee;
    for (int f = 0; f < clip.motion.num_frames; ++f) {
      for (const LegChain& leg : legs.legs) {
        Eigen::Quaterniond& q = clip.motion.rotation(f, leg.knee);
        if (f >= 10 && f < 20) {
          q = Eigen::Quaterniond::Identity();
        } else if (flexion_sign < 0) {
          q = q.conjugate();  // the same flexion the other way: the mean axis flips
        }
      }
    }
    const Skeleton target = test::with_scaled_bones(clip.skeleton, {"LeftLeg"}, 1.3);
    auto fused = retarget(clip, legs, target);
    ASSERT_TRUE(fused.ok());
    expect_identical(*fused, stepwise(clip, legs, target, {}));
    for (int f = 10; f < 20; ++f) {
      const Eigen::Quaterniond& q = fused->motion.rotation(f, knee);
      EXPECT_GT(std::abs(q.x()), 0.01) << "frame " << f << ": the knee must bend";
      EXPECT_GT(flexion_sign * q.x() * q.w(), 0.0) << "frame " << f << ": it bends about the mean axis";
    }
  }
}

TEST(RetargetFused, RetargetIntoReusesAResultAndMatchesRetarget) {
  const Clip long_clip = make_walk_clip(120);
  const Clip short_clip = make_walk_clip(30);
  const LegChains legs = humanoid_legs(long_clip.skeleton);
  const Skeleton target = test::paper_like_target(long_clip.skeleton);
  RetargetResult reused;
  RetargetScratch scratch;
  // Long, then short (shrinking buffers), then another method into the same result.
  for (const Clip* clip : {&long_clip, &short_clip}) {
    ASSERT_TRUE(retarget_into(*clip, legs, target, {}, &reused, &scratch).ok());
    expect_identical(reused, *retarget(*clip, legs, target));
  }
  // A prepared source shared by several targets gives the same results.
  LimbVectorSource prepared;
  prepare_limb_vector_source(long_clip, legs, &prepared);
  EXPECT_EQ(prepared.num_frames, long_clip.motion.num_frames);
  for (const Skeleton& t : {target, test::scaled_uniformly(long_clip.skeleton, 1.3)}) {
    ASSERT_TRUE(retarget_into(long_clip, legs, t, {}, &reused, &scratch, &prepared).ok());
    expect_identical(reused, *retarget(long_clip, legs, t));
  }
  // Prepared from the source's poses (no second FK of the source), whole or as packed tracks
  // (with an unrelated joint in front, so slots differ from joint order): the same source,
  // bit for bit.
  const GlobalPoses source_poses = forward_kinematics(long_clip.skeleton, long_clip.motion);
  JointTracks source_tracks;
  std::vector<int> track_list = limb_vector_source_joints(legs);
  EXPECT_EQ(track_list.size(), 8u);  // hips, ankles, toe tips, knees
  track_list.insert(track_list.begin(), long_clip.skeleton.find("Head"));
  gather_tracks(source_poses, track_list, &source_tracks);
  ASSERT_EQ(source_tracks.num_slots(), 9);
  LimbVectorSource from_poses, from_tracks;
  prepare_limb_vector_source(long_clip, legs, source_poses, &from_poses);
  prepare_limb_vector_source(long_clip, legs, source_tracks, &from_tracks);
  for (const LimbVectorSource* other : {&from_poses, &from_tracks}) {
    ASSERT_EQ(other->num_frames, prepared.num_frames);
    EXPECT_EQ(other->root_carriers, prepared.root_carriers);
    for (size_t f = 0; f < static_cast<size_t>(prepared.num_frames); ++f) {
      EXPECT_EQ(other->lowest_toe_y_m[f], prepared.lowest_toe_y_m[f]);
      for (size_t side = 0; side < 2; ++side) {
        ASSERT_EQ(other->leg_vector_m[f][side], prepared.leg_vector_m[f][side]);
        ASSERT_EQ(other->ankle_global[f][side].coeffs(), prepared.ankle_global[f][side].coeffs());
      }
    }
    ASSERT_TRUE(retarget_into(long_clip, legs, target, {}, &reused, &scratch, other).ok());
    expect_identical(reused, *retarget(long_clip, legs, target));
  }
  RetargetOptions copy;
  copy.method = RetargetMethod::Copy;
  ASSERT_TRUE(retarget_into(long_clip, legs, target, copy, &reused, &scratch).ok());
  expect_identical(reused, *retarget(long_clip, legs, target, copy));
  EXPECT_EQ(reused.ground_delta_m, 0.0);
  // Errors are reported like retarget()'s.
  Skeleton wrong = target;
  wrong.joints.pop_back();
  EXPECT_EQ(retarget_into(long_clip, legs, wrong, {}, &reused).error().code, ErrorCode::InvalidArgument);
}

TEST(RetargetFused, TrackKinematicsAndTrackMetricsMatchTheFullOnes) {
  const Clip clip = make_walk_clip();
  const LegChains legs = humanoid_legs(clip.skeleton);
  const Skeleton target = test::paper_like_target(clip.skeleton);
  auto r = retarget(clip, legs, target);
  ASSERT_TRUE(r.ok());
  const double dt = clip.motion.frame_time_s;
  const GlobalPoses src = forward_kinematics(clip.skeleton, clip.motion);
  const FootContacts contacts = detect_contacts(src, dt, legs, 0.0);
  const int pelvis = pelvis_joint(clip.skeleton, legs);
  const GlobalPoses full = forward_kinematics(target, r->motion);

  const std::vector<int> joints = metric_joints(contacts, pelvis);
  EXPECT_EQ(joints.size(), 7u);  // pelvis + ankle, toe and toe tip of each foot
  // Packed tracks by FK of the joints alone, and gathered from the full FK: the full FK's
  // values, in the order asked (invalid and repeated joints dropped).
  std::vector<int> asked = joints;
  asked.insert(asked.begin() + 1, {-1, joints[0], 1000});
  EXPECT_EQ(track_joints(asked, target.num_joints()), joints);
  JointTracks fk_tracks, gathered;
  forward_kinematics_tracks(target, r->motion, asked, &fk_tracks);
  gather_tracks(full, asked, &gathered);
  for (const JointTracks* t : {&fk_tracks, &gathered}) {
    ASSERT_EQ(t->joints, joints);
    ASSERT_EQ(t->num_frames, full.num_frames);
    ASSERT_EQ(t->positions.size(), static_cast<size_t>(full.num_frames) * joints.size());
    for (int f = 0; f < full.num_frames; ++f) {
      for (int s = 0; s < t->num_slots(); ++s) {
        ASSERT_EQ(t->position(f, s), full.position(f, joints[static_cast<size_t>(s)]));
        ASSERT_EQ(t->rotation(f, s).coeffs(), full.rotation(f, joints[static_cast<size_t>(s)]).coeffs());
      }
    }
  }
  EXPECT_EQ(fk_tracks.slot(joints[2]), 2);
  EXPECT_EQ(fk_tracks.slot(clip.skeleton.find("Head")), -1);

  // The tracks retarget_into returns alongside equal the full FK's bit for bit, for the
  // metric joints and for a joint the pass does not otherwise compute (the head), put first.
  const std::vector<int> more = [&] {
    std::vector<int> v = joints;
    v.insert(v.begin(), clip.skeleton.find("Head"));
    return v;
  }();
  for (RetargetMethod method : {RetargetMethod::LimbVector, RetargetMethod::Copy}) {
    for (const std::vector<int>* track_list : {&joints, &more}) {
      RetargetOptions o;
      o.method = method;
      RetargetResult result;
      JointTracks tracks;
      // Twice into the same buffers, the second time after a clip of another length.
      for (int round = 0; round < 2; ++round) {
        ASSERT_TRUE(retarget_into(clip, legs, target, o, &result, nullptr, nullptr, *track_list, &tracks).ok());
        ASSERT_EQ(tracks.joints, *track_list);
        ASSERT_EQ(tracks.num_frames, clip.motion.num_frames);
        const GlobalPoses all = forward_kinematics(target, result.motion);
        for (int f = 0; f < all.num_frames; ++f) {
          for (int s = 0; s < tracks.num_slots(); ++s) {
            const int j = tracks.joints[static_cast<size_t>(s)];
            ASSERT_EQ(tracks.position(f, s), all.position(f, j)) << "frame " << f << " joint " << j;
            ASSERT_EQ(tracks.rotation(f, s).coeffs(), all.rotation(f, j).coeffs());
          }
        }
        const Clip other = make_walk_clip(17);
        ASSERT_TRUE(retarget_into(other, legs, target, o, &result, nullptr, nullptr, *track_list, &tracks).ok());
        ASSERT_EQ(tracks.num_frames, 17);
      }
    }
  }

  // Source tracks as the fast path keeps them: metric joints and the limb-vector joints.
  std::vector<int> source_list = joints;
  for (int j : limb_vector_source_joints(legs)) source_list.push_back(j);
  JointTracks src_tracks;
  gather_tracks(src, source_list, &src_tracks);

  RetargetReference ref;
  ref.scale = r->scale;
  const ClipMetrics want = measure_retarget(src, contacts, full, dt, pelvis, ref);
  ClipMetrics got;
  // Twice into the same result: the second call must not inherit the first's values. Odd
  // rounds measure whole poses, even ones packed tracks.
  for (int round = 0; round < 4; ++round) {
    if (round % 2 == 0) {
      measure_retarget_into(src_tracks, contacts, fk_tracks, dt, pelvis, ref, {}, &got);
    } else {
      measure_retarget_into(src, contacts, full, dt, pelvis, ref, {}, &got);
    }
    EXPECT_EQ(got.foot_path_ratio, want.foot_path_ratio);
    EXPECT_EQ(got.published.foot_skating_ratio, want.published.foot_skating_ratio);
    EXPECT_EQ(got.floating_m.p99, want.floating_m.p99);
    EXPECT_EQ(got.distorted.frames, want.distorted.frames);
    EXPECT_EQ(got.penetration_m.max, want.penetration_m.max);
    EXPECT_EQ(got.penetration_m.p99, want.penetration_m.p99);
    EXPECT_EQ(got.sliding_m_s.mean, want.sliding_m_s.mean);
    EXPECT_EQ(got.drift_m.max, want.drift_m.max);
    EXPECT_EQ(got.published.phys_err_mm, want.published.phys_err_mm);
    EXPECT_EQ(got.root_path_ratio, want.root_path_ratio);
    ASSERT_EQ(got.quantities.size(), want.quantities.size());
    for (size_t f = 0; f < want.quantities.size(); ++f) {
      ASSERT_EQ(got.quantities[f].penetration_m, want.quantities[f].penetration_m);
      ASSERT_EQ(got.quantities[f].floating_m, want.quantities[f].floating_m);
      ASSERT_EQ(got.flags[f].distorted(), want.flags[f].distorted());
    }
  }
}

}  // namespace
}  // namespace footfall::core
