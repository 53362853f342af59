// Retargeting real CMU clips from ../shared/data: the method's invariants, the paper's
// same-proportions case, the paper's main claim (Table 2), and output validity. Skipped when
// the data folder is absent. Clips are loaded once per test binary run.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "io/bvh/bvh_writer.h"
#include "io/file_bytes.h"
#include "pipeline/retarget_clip.h"
#include "tests/assimp_check.h"
#include "tests/test_support.h"

namespace footfall::pipeline {
namespace {

namespace fs = std::filesystem;

const char* const kPaperClips[] = {"12_01", "16_05", "75_16", "87_04"};

const LoadedClip& clip(const std::string& id) {
  static std::map<std::string, LoadedClip> cache;
  auto it = cache.find(id);
  if (it == cache.end()) {
    auto loaded = load_clip((test::shared_data() / "cmu-bvh" / (id + ".bvh")).string());
    EXPECT_TRUE(loaded.ok()) << core::format_error(loaded.error());
    it = cache.emplace(id, loaded.ok() ? std::move(*loaded) : LoadedClip{}).first;
  }
  return it->second;
}

RetargetRun run(const std::string& id, const std::string& target, core::RetargetMethod method,
                core::GroundMatch ground = core::GroundMatch::Robust) {
  const LoadedClip& c = clip(id);
  auto skeleton = make_target_skeleton(c, target);
  EXPECT_TRUE(skeleton.ok()) << core::format_error(skeleton.error());
  core::RetargetOptions options;
  options.method = method;
  options.ground_match = ground;
  auto r = retarget_and_measure(c, *skeleton, options);
  EXPECT_TRUE(r.ok()) << core::format_error(r.error());
  return r.ok() ? std::move(*r) : RetargetRun{};
}

bool motion_is_finite(const core::Motion& m) {
  for (const auto& q : m.rotations) {
    if (!q.coeffs().allFinite()) return false;
  }
  for (const auto& t : m.translations) {
    if (!t.allFinite()) return false;
  }
  return true;
}

TEST(RetargetRealData, LimbVectorKeepsItsInvariantsOnEveryReachableFrame) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  for (const char* id : kPaperClips) {
    for (core::GroundMatch ground : {core::GroundMatch::Paper, core::GroundMatch::Robust}) {
      SCOPED_TRACE(std::string(id) + " ground " + std::string(ground_match_name(ground)));
      const RetargetRun r = run(id, "paper-table1", core::RetargetMethod::LimbVector, ground);
      const core::InvariantSummary& s = r.invariants.summary;
      ASSERT_EQ(s.frames, clip(id).clip.motion.num_frames);
      EXPECT_TRUE(motion_is_finite(r.result.motion));
      EXPECT_LT(s.max_direction_error_deg, 0.1);
      EXPECT_LT(s.max_length_ratio_error, 1e-4);
      EXPECT_LT(s.max_foot_orientation_error_deg, 0.1);
      EXPECT_TRUE(std::isfinite(s.max_direction_error_all_deg));
      // Unreachable frames are counted, by the retargeter and the invariants alike.
      int unreachable = 0;
      for (const auto& legs : r.result.legs) unreachable += (!legs[0].reachable || !legs[1].reachable) ? 1 : 0;
      EXPECT_EQ(s.unreachable_frames, unreachable);
      EXPECT_EQ(r.result.unreachable_frames, unreachable);
      EXPECT_LT(unreachable, s.frames) << "some frames must be reachable for the checks to mean anything";
      // An unreachable leg is clamped to the target's reach and keeps its direction. With
      // paper-table1 both target legs are 0.536 m while the source's differ (12_01: 0.789 vs
      // 0.784 m), so the longer source leg, straight, asks for scale x its length > 0.536 m.
      const double reach = core::leg_length_m(r.result.skeleton, clip(id).legs.left());
      for (const auto& legs : r.result.legs) {
        for (const core::LegFrameState& leg : legs) {
          if (leg.reachable) continue;
          EXPECT_TRUE(std::isfinite(leg.achieved_length_m));
          EXPECT_LE(leg.achieved_length_m, reach + 1e-9);
          EXPECT_NE(leg.achieved_length_m, leg.requested_length_m);
        }
      }
      EXPECT_LT(s.max_direction_error_all_deg, 0.1);
      if (ground == core::GroundMatch::Paper) {
        EXPECT_NEAR(s.target_min_toe_height_m, s.source_min_toe_height_m, 1e-3);  // Eq. 6
      }
    }
  }
}

// Paper, section 2 / Fig. 2: with every bone at 60 %, root scaling alone is free of
// distortion, and limb-vector must not add any either; copying the root path is not.
TEST(RetargetRealData, UniformSixtyAddsNoSlidingOrPenetrationWithRootScaleOrLimbVector) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  for (const char* id : kPaperClips) {
    for (core::RetargetMethod method : {core::RetargetMethod::RootScale, core::RetargetMethod::LimbVector}) {
      SCOPED_TRACE(std::string(id) + " " + std::string(method_name(method)));
      const RetargetRun r = run(id, "uniform-60", method);
      EXPECT_NEAR(r.result.scale, 0.6, 1e-9);
      for (size_t f = 0; f < r.metrics.flags.size(); ++f) {
        // The retarget flags only distortion beyond the scaled source's own; allow none.
        EXPECT_FALSE(r.metrics.flags[f].penetration) << "frame " << f;
        EXPECT_FALSE(r.metrics.flags[f].sliding) << "frame " << f;
      }
      EXPECT_EQ(r.metrics.distorted.frames, 0);
    }
  }
}

TEST(RetargetRealData, UniformSixtyWithCopyIsDetectedAsFloatingSlidingAndDrift) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  for (const char* id : kPaperClips) {
    SCOPED_TRACE(id);
    const RetargetRun r = run(id, "uniform-60", core::RetargetMethod::Copy);
    const int n = r.metrics.num_frames;
    // The unscaled root lifts a 60 % body by 0.4 x its hip height: floating whenever a
    // foot is planted, drift as soon as it has moved 5 cm / 0.4 = 12.5 cm.
    EXPECT_GT(r.metrics.floating.frames, 0);
    EXPECT_GT(r.metrics.distorted.share, 0.9) << r.metrics.distorted.frames << " of " << n;
    EXPECT_GT(r.metrics.floating_m.max, 0.2);
    EXPECT_GT(r.metrics.drift.frames + r.metrics.sliding.frames, 0);
    const RetargetRun rs = run(id, "uniform-60", core::RetargetMethod::RootScale);
    EXPECT_GT(r.metrics.distorted.frames, rs.metrics.distorted.frames);
  }
}

// The paper's Table 2 claim with the Table 1 target: limb-vector < root-scale < copy, and
// the project's goal of at most 1 % distorted frames with the default (robust) ground match.
TEST(RetargetRealData, TableOneTargetOrdersLimbVectorBelowRootScaleBelowCopy) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  for (const char* id : kPaperClips) {
    SCOPED_TRACE(id);
    const int copy = run(id, "paper-table1", core::RetargetMethod::Copy).metrics.distorted.frames;
    const int root = run(id, "paper-table1", core::RetargetMethod::RootScale).metrics.distorted.frames;
    const RetargetRun limb = run(id, "paper-table1", core::RetargetMethod::LimbVector);
    EXPECT_LT(limb.metrics.distorted.frames, root);
    EXPECT_LT(root, copy);
    EXPECT_LE(limb.metrics.distorted.share, 0.01)
        << "limb-vector (robust): " << limb.metrics.distorted.frames << " distorted of " << limb.metrics.num_frames
        << " (pen " << limb.metrics.penetration.frames << ", float " << limb.metrics.floating.frames << ", slide "
        << limb.metrics.sliding.frames << ", drift " << limb.metrics.drift.frames << ")";
  }
}

TEST(RetargetRealData, RetargetingToItsOwnSkeletonReturnsTheClipUnchanged) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  for (const char* id : {"16_05", "87_04"}) {
    const LoadedClip& c = clip(id);
    for (auto method : {core::RetargetMethod::Copy, core::RetargetMethod::RootScale, core::RetargetMethod::LimbVector}) {
      SCOPED_TRACE(std::string(id) + " " + std::string(method_name(method)));
      const RetargetRun r = run(id, "identity", method);
      EXPECT_NEAR(r.result.scale, 1.0, 1e-12);
      double max_position = 0.0;
      for (size_t k = 0; k < c.poses.positions.size(); ++k) {
        max_position = std::max(max_position, (c.poses.positions[k] - r.poses.positions[k]).norm());
      }
      EXPECT_LE(max_position, 1e-6);
      double max_rotation = 0.0;
      for (size_t k = 0; k < c.clip.motion.rotations.size(); ++k) {
        max_rotation = std::max(max_rotation, c.clip.motion.rotations[k].angularDistance(r.result.motion.rotations[k]));
      }
      EXPECT_LE(max_rotation, 1e-6);
      EXPECT_EQ(r.metrics.distorted.frames, 0);
    }
  }
}

// The written BVH is what a third-party reader and our own reader see: assimp finds the
// same joints and frames, and reading it back gives the same metrics as in memory.
TEST(RetargetRealData, OutputBvhLoadsInAssimpAndBackWithTheSameMetrics) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  const fs::path dir = test::temp_dir("retarget_real");
  const LoadedClip& c = clip("16_05");
  const RetargetRun r = run("16_05", "paper-table1", core::RetargetMethod::LimbVector);
  const fs::path out = dir / "16_05_table1.bvh";
  ASSERT_TRUE(io::write_bvh_file(out.string(), io::format_bvh(r.result.skeleton, r.result.motion)).ok());

  LoadOptions back_options;
  back_options.normalise.unit_m = 1.0;
  back_options.normalise.up_axis = core::UpAxis::Y;
  back_options.trim_frames = 0;
  auto back = load_clip(out.string(), back_options);
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  ASSERT_EQ(back->clip.motion.num_frames, c.clip.motion.num_frames);
  double max_position = 0.0;
  for (size_t k = 0; k < r.poses.positions.size(); ++k) {
    max_position = std::max(max_position, (back->poses.positions[k] - r.poses.positions[k]).norm());
  }
  EXPECT_LE(max_position, 1e-6);
  auto m = measure_against_source(c, *back, 0.0);
  ASSERT_TRUE(m.ok()) << core::format_error(m.error());
  EXPECT_NEAR(m->scale, r.result.scale, 1e-9);
  EXPECT_EQ(m->distorted.frames, r.metrics.distorted.frames);
  EXPECT_EQ(m->floating.frames, r.metrics.floating.frames);

  if (test::have_assimp()) {
    const test::AssimpCounts a = test::assimp_counts(out, dir / "16_05_table1");
    EXPECT_EQ(a.nodes, c.clip.skeleton.num_joints()) << a.info;
    EXPECT_EQ(a.animation_channels, c.clip.skeleton.num_animated_joints()) << a.info;
    EXPECT_EQ(a.position_keys, c.clip.motion.num_frames);
  } else {
    std::fprintf(stderr, "assimp is not on PATH: the assimp half of this test did not run\n");
  }
  fs::remove_all(dir);
}

TEST(ProportionSpec, ParsesFactorsAndLengthsInMetres) {
  auto p = core::parse_proportion_spec("thigh=0.195m, shin=0.341m,uniform=0.6,pelvis-width=1.1");
  ASSERT_TRUE(p.ok()) << core::format_error(p.error());
  EXPECT_DOUBLE_EQ(*p->length_m[static_cast<size_t>(core::Segment::Thigh)], 0.195);
  EXPECT_DOUBLE_EQ(*p->length_m[static_cast<size_t>(core::Segment::Shin)], 0.341);
  EXPECT_DOUBLE_EQ(*p->factor[static_cast<size_t>(core::Segment::Uniform)], 0.6);
  EXPECT_DOUBLE_EQ(*p->factor[static_cast<size_t>(core::Segment::PelvisWidth)], 1.1);
  EXPECT_FALSE(p->factor[static_cast<size_t>(core::Segment::Foot)].has_value());
}

TEST(ProportionSpec, ReadsPresetNames) {
  auto p = core::parse_proportion_spec("uniform-60");
  ASSERT_TRUE(p.ok());
  EXPECT_DOUBLE_EQ(*p->factor[static_cast<size_t>(core::Segment::Uniform)], 0.6);
}

TEST(ProportionSpec, RejectsUnknownSegmentsBadValuesAndRepeats) {
  for (const char* bad : {"tail=2", "thigh=-1", "thigh=0", "thigh=abc", "thigh", "thigh=0.2m,thigh=0.3",
                          "uniform=0.5m", "no-such-preset", "thigh=nanm", ""}) {
    SCOPED_TRACE(bad);
    auto p = core::parse_proportion_spec(bad);
    ASSERT_FALSE(p.ok());
    EXPECT_EQ(p.error().code, core::ErrorCode::InvalidArgument);
  }
}

TEST(TargetSkeleton, AFileTargetGivesItsOwnLegLengths) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  const LoadedClip& c = clip("16_05");
  const std::string other = (test::shared_data() / "cmu-bvh" / "12_01.bvh").string();
  auto target = make_target_skeleton(c, other);
  ASSERT_TRUE(target.ok()) << core::format_error(target.error());
  auto other_clip = load_clip(other);
  ASSERT_TRUE(other_clip.ok());
  EXPECT_NEAR(core::mean_leg_length(*target, c.legs),
              core::mean_leg_length(other_clip->clip.skeleton, other_clip->legs), 1e-9);
  // ASF: subject 02's skeleton onto a BVH of another subject.
  auto asf_target = make_target_skeleton(c, (test::shared_data() / "cmu-asf-amc" / "02.asf").string());
  ASSERT_TRUE(asf_target.ok()) << core::format_error(asf_target.error());
  const double leg = core::mean_leg_length(*asf_target, c.legs);
  EXPECT_GT(leg, 0.6);
  EXPECT_LT(leg, 1.1);
}

}  // namespace
}  // namespace footfall::pipeline
