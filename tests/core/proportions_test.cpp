#include "core/proportions.h"

#include <cmath>

#include "tests/core/synthetic_humanoid.h"
#include "tests/test_support.h"

namespace footfall::core {
namespace {

using test::humanoid_legs;
using test::make_humanoid;

const Joint& joint(const Skeleton& s, const char* name) { return s.joints[static_cast<size_t>(s.find(name))]; }

TEST(Proportions, AssignsEveryBoneOfTheHumanoidToItsSegment) {
  const Skeleton s = make_humanoid();
  const auto bones = segment_bones(s, humanoid_legs(s));
  auto seg = [&](const char* name) { return bones[static_cast<size_t>(s.find(name))]; };
  EXPECT_EQ(seg("LeftLeg").segment, Segment::Thigh);
  EXPECT_EQ(seg("LeftLeg").side, 0);
  EXPECT_EQ(seg("RightFoot").segment, Segment::Shin);
  EXPECT_EQ(seg("RightFoot").side, 1);
  EXPECT_EQ(seg("LeftToeBase").segment, Segment::Foot);
  EXPECT_EQ(seg("LeftToe_End").segment, Segment::Toe);
  EXPECT_EQ(seg("LeftUpLeg").segment, Segment::PelvisWidth);
  EXPECT_EQ(seg("Spine").segment, Segment::Spine);
  EXPECT_EQ(seg("Neck").segment, Segment::Spine);
  EXPECT_EQ(seg("Head").segment, Segment::NeckHead);
  EXPECT_EQ(seg("Head_End").segment, Segment::NeckHead);
  EXPECT_EQ(seg("LeftArm").segment, Segment::Uniform);  // the clavicle bone
  EXPECT_EQ(seg("RightForeArm").segment, Segment::UpperArm);
  EXPECT_EQ(seg("RightHand").segment, Segment::Forearm);
  EXPECT_EQ(seg("RightHand_End").segment, Segment::Hand);
  EXPECT_EQ(bones[0].segment, Segment::Uniform);
}

TEST(Proportions, FindsArmsUnderOtherNamingConventions) {
  const Skeleton cmu = make_humanoid();
  for (auto names : {std::array<const char*, 3>{"lhumerus", "lradius", "lwrist"},
                     std::array<const char*, 3>{"lShldr", "lForeArm", "lHand"},
                     std::array<const char*, 3>{"LeftShoulder", "LeftElbow", "LeftWrist"},
                     std::array<const char*, 3>{"UpperArm_L", "LowerArm_L", "Hand_L"}}) {
    Skeleton s = cmu;
    s.joints[static_cast<size_t>(s.find("LeftArm"))].name = names[0];
    s.joints[static_cast<size_t>(s.find("LeftForeArm"))].name = names[1];
    s.joints[static_cast<size_t>(s.find("LeftHand"))].name = names[2];
    const auto bones = segment_bones(s, humanoid_legs(cmu));
    EXPECT_EQ(bones[static_cast<size_t>(s.find(names[1]))].segment, Segment::UpperArm) << names[1];
    EXPECT_EQ(bones[static_cast<size_t>(s.find(names[2]))].segment, Segment::Forearm) << names[2];
    EXPECT_EQ(bones[static_cast<size_t>(s.find(names[0]))].segment, Segment::Uniform) << names[0];
  }
}

TEST(Proportions, Uniform60ScalesEveryOffsetTo60Percent) {
  const Skeleton s = make_humanoid();
  auto p = proportion_preset("uniform-60");
  ASSERT_TRUE(p.ok());
  auto t = apply_proportions(s, humanoid_legs(s), *p);
  ASSERT_TRUE(t.ok());
  for (size_t j = 0; j < s.joints.size(); ++j) {
    EXPECT_TRUE(test::vectors_near(t->joints[j].offset, 0.6 * s.joints[j].offset, 1e-15)) << s.joints[j].name;
    EXPECT_EQ(t->joints[j].name, s.joints[j].name);
  }
}

TEST(Proportions, PaperTable1SetsThighAndShinAndScalesTheRestByTheLegRatio) {
  const Skeleton s = make_humanoid();
  const LegChains legs = humanoid_legs(s);
  auto t = apply_proportions(s, legs, *proportion_preset("paper-table1"));
  ASSERT_TRUE(t.ok());
  const double ratio = 0.536 / 0.87;
  for (const char* side : {"Left", "Right"}) {
    EXPECT_NEAR(joint(*t, (std::string(side) + "Leg").c_str()).offset.norm(), 0.195, 1e-12);
    EXPECT_NEAR(joint(*t, (std::string(side) + "Foot").c_str()).offset.norm(), 0.341, 1e-12);
  }
  for (const char* name : {"Spine", "Head", "LeftArm", "RightForeArm", "LeftToeBase", "LeftUpLeg"}) {
    EXPECT_TRUE(test::vectors_near(joint(*t, name).offset, ratio * joint(s, name).offset, 1e-12)) << name;
  }
  // Directions are kept.
  EXPECT_TRUE(test::vectors_near(joint(*t, "LeftLeg").offset.normalized(), joint(s, "LeftLeg").offset.normalized(), 1e-15));
}

TEST(Proportions, AbsoluteLengthScalesAllBonesOfAMultiBoneSegmentByOneFactor) {
  const Skeleton s = make_humanoid();
  BodyProportions p;
  p.set_length_m(Segment::Spine, 1.1);  // source spine 0.1 + 0.25 + 0.2 = 0.55 m
  p.set_factor(Segment::Uniform, 0.9);
  auto t = apply_proportions(s, humanoid_legs(s), p);
  ASSERT_TRUE(t.ok());
  for (const char* name : {"Spine", "Spine1", "Neck"}) {
    EXPECT_TRUE(test::vectors_near(joint(*t, name).offset, 2.0 * joint(s, name).offset, 1e-12)) << name;
  }
  EXPECT_TRUE(test::vectors_near(joint(*t, "LeftLeg").offset, 0.9 * joint(s, "LeftLeg").offset, 1e-12));
  const auto bones = segment_bones(*t, humanoid_legs(*t));
  EXPECT_NEAR(segment_length_m(*t, bones, Segment::Spine, -1), 1.1, 1e-12);
}

TEST(Proportions, RightFactorMakesAnAsymmetricBody) {
  const Skeleton s = make_humanoid();
  BodyProportions p;
  p.set_factor(Segment::Shin, 1.1);
  p.right_factor[static_cast<size_t>(Segment::Shin)] = 0.9;
  auto t = apply_proportions(s, humanoid_legs(s), p);
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(joint(*t, "LeftFoot").offset.norm(), 0.42 * 1.1, 1e-12);
  EXPECT_NEAR(joint(*t, "RightFoot").offset.norm(), 0.42 * 0.9, 1e-12);
  EXPECT_NEAR(joint(*t, "RightLeg").offset.norm(), 0.45, 1e-12);
}

TEST(Proportions, RejectsBadFactorsLengthsOfMissingSegmentsAndBrokenLegs) {
  const Skeleton s = make_humanoid();
  const LegChains legs = humanoid_legs(s);
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    BodyProportions p;
    p.set_factor(Segment::Forearm, bad);
    auto r = apply_proportions(s, legs, p);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  }
  Skeleton no_arms = s;
  for (Joint& j : no_arms.joints) {
    if (j.name.find("Arm") != std::string::npos || j.name.find("Hand") != std::string::npos) j.name = "x" + j.name;
  }
  BodyProportions p;
  p.set_length_m(Segment::UpperArm, 0.3);
  EXPECT_EQ(apply_proportions(no_arms, legs, p).error().code, ErrorCode::InvalidArgument);
  LegChains broken = legs;
  broken.legs[0].hip = -1;
  EXPECT_EQ(apply_proportions(s, broken, BodyProportions{}).error().code, ErrorCode::LegNotFound);
}

TEST(Proportions, KnowsItsPresetsAndRejectsOthers) {
  const Skeleton s = make_humanoid();
  for (const ProportionPreset& preset : proportion_presets()) {
    const std::string_view name = preset.name;
    auto p = proportion_preset(name);
    ASSERT_TRUE(p.ok()) << name;
    EXPECT_EQ(p->name, name);
    EXPECT_TRUE(apply_proportions(s, humanoid_legs(s), *p).ok()) << name;
  }
  auto bad = proportion_preset("giant");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::InvalidArgument);
  auto child = apply_proportions(s, humanoid_legs(s), *proportion_preset("child"));
  EXPECT_NEAR(joint(*child, "LeftLeg").offset.norm(), 0.45 * 0.62, 1e-12);
  EXPECT_NEAR(joint(*child, "Head").offset.norm(), 0.1 * 0.85, 1e-12);
  EXPECT_NEAR(joint(*child, "Spine1").offset.norm(), 0.25 * 0.70, 1e-12);
}

TEST(Proportions, SegmentNamesRoundTrip) {
  for (int i = 0; i < kSegmentCount; ++i) {
    Segment s{};
    ASSERT_TRUE(parse_segment(segment_name(static_cast<Segment>(i)), &s));
    EXPECT_EQ(s, static_cast<Segment>(i));
  }
  Segment s{};
  EXPECT_FALSE(parse_segment("tail", &s));
}

bool same(const BodyProportions& a, const BodyProportions& b) {
  return a.factor == b.factor && a.right_factor == b.right_factor && a.length_m == b.length_m;
}

TEST(ProportionSampling, SameSeedGivesIdenticalTargetsAndOtherSeedsDiffer) {
  const SamplingSpec spec;
  const auto a = sample_proportions(42, 20, spec);
  const auto b = sample_proportions(42, 20, spec);
  const auto c = sample_proportions(43, 20, spec);
  ASSERT_EQ(a.size(), 20u);
  int differing = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same(a[i], b[i]));
    differing += same(a[i], c[i]) ? 0 : 1;
  }
  EXPECT_EQ(differing, 20);
  EXPECT_FALSE(same(a[0], a[1]));
  // Target i depends on (seed, i) only.
  const auto prefix = sample_proportions(42, 3, spec);
  for (size_t i = 0; i < prefix.size(); ++i) EXPECT_TRUE(same(prefix[i], a[i]));
  EXPECT_EQ(a[7].name, "sample-42-7");
  EXPECT_TRUE(sample_proportions(42, 0, spec).empty());
}

TEST(ProportionSampling, StaysWithinTheDocumentedBoundsAndCentresOnOne) {
  SamplingSpec spec;
  spec.symmetric = false;
  spec.min_leg_factor = 0.9;
  spec.max_leg_factor = 1.1;
  const auto samples = sample_proportions(7, 2000, spec);
  const double k = spec.truncate_sigmas;
  const double su = spec.sigma[static_cast<size_t>(Segment::Uniform)];
  double foot_sum = 0.0, foot_sq = 0.0;
  int asymmetric = 0;
  for (const BodyProportions& p : samples) {
    for (int s = 0; s < kSegmentCount; ++s) {
      const double ss = s == static_cast<int>(Segment::Uniform) ? 0.0 : spec.sigma[static_cast<size_t>(s)];
      const double lo = (1 - k * su) * (1 - k * ss), hi = (1 + k * su) * (1 + k * ss);
      ASSERT_TRUE(p.factor[static_cast<size_t>(s)].has_value());
      for (const auto& v : {p.factor[static_cast<size_t>(s)], p.right_factor[static_cast<size_t>(s)]}) {
        if (!v) continue;
        ASSERT_GE(*v, lo - 1e-15);
        ASSERT_LE(*v, hi + 1e-15);
        if (s == static_cast<int>(Segment::Thigh) || s == static_cast<int>(Segment::Shin)) {
          ASSERT_GE(*v, 0.9);
          ASSERT_LE(*v, 1.1);
        }
      }
    }
    EXPECT_FALSE(p.right_factor[static_cast<size_t>(Segment::Spine)].has_value());
    asymmetric += p.right_factor[static_cast<size_t>(Segment::Foot)] != p.factor[static_cast<size_t>(Segment::Foot)];
  }
  EXPECT_EQ(asymmetric, 2000);
  // Distribution with the default, loose leg bounds (the tight ones above condition the size).
  for (const BodyProportions& p : sample_proportions(7, 2000, SamplingSpec{})) {
    const double f = *p.factor[static_cast<size_t>(Segment::Foot)];
    foot_sum += f;
    foot_sq += f * f;
  }
  const double mean = foot_sum / 2000.0;
  const double sd = std::sqrt(foot_sq / 2000.0 - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.01);
  // Foot: size sigma 0.08 and foot sigma 0.05 combine to about 0.094, less by the truncation.
  EXPECT_GT(sd, 0.07);
  EXPECT_LT(sd, 0.10);
}

TEST(ProportionSampling, ValidatesItsSpec) {
  EXPECT_TRUE(validate_sampling_spec(SamplingSpec{}).ok());
  SamplingSpec wide;
  wide.sigma[0] = 0.6;  // 2 sigma > 1: factors could go negative
  EXPECT_EQ(validate_sampling_spec(wide).error().code, ErrorCode::InvalidArgument);
  EXPECT_TRUE(sample_proportions(1, 5, wide).empty());
  SamplingSpec bounds;
  bounds.min_leg_factor = 1.2;
  bounds.max_leg_factor = 1.1;
  EXPECT_FALSE(validate_sampling_spec(bounds).ok());
  SamplingSpec trunc;
  trunc.truncate_sigmas = 0.0;
  EXPECT_FALSE(validate_sampling_spec(trunc).ok());
}

TEST(ProportionsFromSkeleton, RecoversTheProportionsBetweenTwoSkeletons) {
  const Skeleton s = make_humanoid();
  const LegChains legs = humanoid_legs(s);
  BodyProportions want;
  want.set_factor(Segment::Thigh, 0.8).set_factor(Segment::Shin, 1.2).set_factor(Segment::Spine, 1.1);
  want.set_factor(Segment::Uniform, 0.95);
  want.right_factor[static_cast<size_t>(Segment::Forearm)] = 0.7;
  const Skeleton t = *apply_proportions(s, legs, want);
  // The target under another naming: the segments are found on each skeleton.
  Skeleton renamed = t;
  for (Joint& j : renamed.joints) {
    if (j.name == "RightForeArm") j.name = "rradius";
    if (j.name == "RightHand") j.name = "rwrist";
  }
  auto got = proportions_from_skeleton(s, legs, renamed, legs);
  ASSERT_TRUE(got.ok());
  const Skeleton again = *apply_proportions(s, legs, *got);
  for (size_t j = 0; j < s.joints.size(); ++j) {
    EXPECT_TRUE(test::vectors_near(again.joints[j].offset, t.joints[j].offset, 1e-12)) << s.joints[j].name;
  }
  EXPECT_NEAR(*got->factor[static_cast<size_t>(Segment::Thigh)], 0.8, 1e-12);
  EXPECT_NEAR(*got->right_factor[static_cast<size_t>(Segment::Forearm)], 0.7, 1e-12);
  EXPECT_NEAR(*got->factor[static_cast<size_t>(Segment::Forearm)], 0.95, 1e-12);
  EXPECT_NEAR(*got->factor[static_cast<size_t>(Segment::Uniform)], 0.95, 1e-12);
}

}  // namespace
}  // namespace footfall::core
