// One target-spec language: a spec typed on the command line (`footfall retarget
// --target`) and the same spec written in a config (`segments:` / `preset:` / `sample:`)
// give the same body, bit for bit, on a real clip.
#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "core/proportions.h"
#include "pipeline/config.h"
#include "pipeline/load_clip.h"
#include "pipeline/retarget_clip.h"
#include "pipeline/targets.h"
#include "tests/test_support.h"

namespace footfall::pipeline {
namespace {

const LoadedClip& clip_16_05() {
  static const LoadedClip clip = [] {
    auto c = load_clip((test::source_dir() / "data/cmu-bvh/16_05.bvh").string(), LoadOptions{});
    EXPECT_TRUE(c.ok()) << core::format_error(c.error());
    return c.ok() ? *c : LoadedClip{};
  }();
  return clip;
}

// The first target of a config whose retarget section is `targets: [<target_yaml>]`,
// resolved as `footfall run` resolves it.
ResolvedTarget config_target(const std::string& target_yaml) {
  const std::string text = "retarget:\n  targets:\n    - " + target_yaml + "\n";
  RunConfig cfg;
  const auto errors = validate_config_text(text, "", &cfg);
  EXPECT_TRUE(errors.empty()) << target_yaml << ": " << (errors.empty() ? "" : errors[0].message);
  std::vector<ConfigError> resolve_errors;
  auto targets = resolve_targets(cfg, &resolve_errors);
  EXPECT_TRUE(resolve_errors.empty()) << target_yaml;
  return targets.empty() ? ResolvedTarget{} : targets[0];
}

void expect_same_skeleton(const core::Skeleton& a, const core::Skeleton& b) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset) << a.joints[j].name;
  }
}

struct SpecPair {
  const char* cli;
  const char* config;  // one retarget.targets entry, flow style
};

// Each row: the command-line spec and the config entry that must mean the same body.
constexpr SpecPair kSpecTable[] = {
    {"thigh=0.5,uniform=0.6", "{segments: {uniform: 0.6, thigh: 0.5}}"},
    {"uniform=0.6,thigh=0.5", "{segments: {thigh: {factor: 0.5}, uniform: 0.6}}"},
    {"thigh=0.195m,shin=0.341m", "{segments: {thigh: {length_m: 0.195}, shin: 0.341m}}"},
    {"thigh=0.195m,shin=0.341m,uniform=leg-ratio", "{segments: {thigh: 0.195m, shin: 0.341m, uniform: leg-ratio}}"},
    {"shin=1.2,foot=0.9,toe=1.1,pelvis_width=1.05", "{segments: {shin: 1.2, foot: 0.9, toe: 1.1, pelvis_width: 1.05}}"},
    {"spine=1.1,neck-head=0.9,upper_arm=1.05,forearm=0.95,hand=1.2,uniform=0.8",
     "{segments: {spine: 1.1, neck_head: 0.9, upper_arm: 1.05, forearm: 0.95, hand: 1.2, uniform: 0.8}}"},
    {"uniform=1.25", "{segments: {uniform: 1.25}}"},
    {"paper-table1", "{preset: paper-table1}"},
    {"uniform-80", "{preset: uniform-80}"},
    {"child", "{preset: child}"},
};

TEST(TargetSpec, CommandLineAndConfigGiveTheSameBodyForEverySpecInTheTable) {
  const LoadedClip& source = clip_16_05();
  ASSERT_GT(source.clip.skeleton.num_joints(), 0);
  for (const SpecPair& row : kSpecTable) {
    SCOPED_TRACE(std::string(row.cli) + "  vs  " + row.config);
    auto cli = make_target_skeleton(source, row.cli);  // what `footfall retarget --target` does
    ASSERT_TRUE(cli.ok()) << core::format_error(cli.error());
    const ResolvedTarget target = config_target(row.config);  // what `footfall run` does
    ASSERT_TRUE(target.proportions.has_value());
    auto from_config = core::apply_proportions(source.clip.skeleton, source.legs, *target.proportions);
    ASSERT_TRUE(from_config.ok()) << core::format_error(from_config.error());
    expect_same_skeleton(*cli, *from_config);
  }
}

TEST(TargetSpec, ASegmentFactorIsItsOwnNotMultipliedByUniform) {
  // The finding: `thigh=0.5,uniform=0.6` gave a thigh of 0.5 on the command line and
  // 0.3 (0.5 x 0.6) in a config. Both now give 0.5 of the source's thigh.
  const LoadedClip& source = clip_16_05();
  const ResolvedTarget target = config_target("{segments: {uniform: 0.6, thigh: 0.5}}");
  ASSERT_TRUE(target.proportions.has_value());
  auto skeleton = core::apply_proportions(source.clip.skeleton, source.legs, *target.proportions);
  ASSERT_TRUE(skeleton.ok());
  for (const core::LegChain& leg : source.legs.legs) {
    const double src = source.clip.skeleton.joints[static_cast<size_t>(leg.knee)].offset.norm();
    const double tgt = skeleton->joints[static_cast<size_t>(leg.knee)].offset.norm();
    EXPECT_NEAR(tgt / src, 0.5, 1e-12);
    const double src_shin = source.clip.skeleton.joints[static_cast<size_t>(leg.ankle)].offset.norm();
    const double tgt_shin = skeleton->joints[static_cast<size_t>(leg.ankle)].offset.norm();
    EXPECT_NEAR(tgt_shin / src_shin, 0.6, 1e-12);
  }
}

TEST(TargetSpec, EveryPresetIsAcceptedByTheConfigAndTheCommandLineAlike) {
  // The finding: `run` accepted uniform-80, `retarget` refused it.
  const LoadedClip& source = clip_16_05();
  for (const core::ProportionPreset& preset : core::proportion_presets()) {
    SCOPED_TRACE(std::string(preset.name));
    auto cli = make_target_skeleton(source, std::string(preset.name));
    ASSERT_TRUE(cli.ok()) << core::format_error(cli.error());
    const ResolvedTarget target = config_target("{preset: " + std::string(preset.name) + "}");
    ASSERT_TRUE(target.proportions.has_value());
    auto from_config = core::apply_proportions(source.clip.skeleton, source.legs, *target.proportions);
    ASSERT_TRUE(from_config.ok());
    expect_same_skeleton(*cli, *from_config);
    // A preset is exactly its spec.
    auto spec = make_target_skeleton(source, std::string(preset.spec));
    ASSERT_TRUE(spec.ok());
    expect_same_skeleton(*cli, *spec);
  }
}

TEST(TargetSpec, TheRecordedSpecOfAConfigTargetReadsBackToTheSameBody) {
  const LoadedClip& source = clip_16_05();
  for (const SpecPair& row : kSpecTable) {
    SCOPED_TRACE(row.config);
    const ResolvedTarget target = config_target(row.config);
    ASSERT_TRUE(target.proportions.has_value());
    const std::string spec = core::format_proportion_spec(*target.proportions);
    auto again = make_target_skeleton(source, spec);
    ASSERT_TRUE(again.ok()) << spec;
    auto direct = core::apply_proportions(source.clip.skeleton, source.legs, *target.proportions);
    ASSERT_TRUE(direct.ok());
    expect_same_skeleton(*again, *direct);
  }
}

TEST(TargetSpec, CommandLineAndConfigRefuseTheSameValues) {
  // Each value is refused in both places (a factor or length out of range, a length for
  // uniform, leg-ratio on a segment).
  for (const char* bad : {"thigh=0", "thigh=-1", "thigh=11", "thigh=6m", "uniform=0.5m", "shin=leg-ratio"}) {
    SCOPED_TRACE(bad);
    EXPECT_FALSE(core::parse_proportion_spec(bad).ok());
    std::string item(bad);
    const size_t eq = item.find('=');
    const std::string text = "retarget:\n  targets:\n    - segments: {" + item.substr(0, eq) + ": " +
                             item.substr(eq + 1) + "}\n";
    EXPECT_FALSE(validate_config_text(text, "", nullptr).empty());
  }
}

// The config holds core's and io's own types, so no enum, segment list or threshold set is
// mirrored (they were: kSegmentCount was 10 in the config and 11 in core). A mirror would
// fail to compile here.
static_assert(std::is_same_v<decltype(RetargetConfig::methods)::value_type, core::RetargetMethod>);
static_assert(std::is_same_v<decltype(RetargetConfig::ground_match)::value_type, core::GroundMatch>);
static_assert(std::is_same_v<decltype(TargetConfig::segments), core::BodyProportions>);
static_assert(std::is_same_v<decltype(TargetConfig::sample), core::SampleSpec>);
static_assert(std::is_same_v<decltype(RunConfig::metrics), core::MetricThresholds>);
static_assert(std::is_same_v<decltype(OutputsConfig::exr_compression), io::ExrCompression>);
static_assert(std::is_same_v<decltype(InputsConfig::formats)::value_type, core::SourceFormat>);

TEST(OneVocabulary, EveryNameCoreSpellsIsAcceptedByTheConfigAndNoOther) {
  for (const auto& m : core::kRetargetMethodNames) {
    const std::string text = "retarget:\n  targets: [{preset: identity}]\n  methods: [" + std::string(m.name) + "]\n";
    RunConfig cfg;
    EXPECT_TRUE(validate_config_text(text, "", &cfg).empty()) << m.name;
    EXPECT_EQ(cfg.retarget.methods, std::vector<core::RetargetMethod>{m.value});
  }
  for (const auto& c : io::kExrCompressionNames) {
    const std::string text = "retarget:\n  targets: [{preset: identity}]\noutputs:\n  exr: {compression: " +
                             std::string(c.name) + "}\n";
    RunConfig cfg;
    EXPECT_TRUE(validate_config_text(text, "", &cfg).empty()) << c.name;
    EXPECT_EQ(cfg.outputs.exr_compression, c.value);
  }
  for (const std::string_view segment : core::kSegmentNames) {
    const std::string text =
        "retarget:\n  targets: [{segments: {" + std::string(segment) + ": 0.9}}]\n";
    EXPECT_TRUE(validate_config_text(text, "", nullptr).empty()) << segment;
    EXPECT_TRUE(core::parse_proportion_spec(std::string(segment) + "=0.9").ok()) << segment;
  }
  EXPECT_FALSE(validate_config_text("retarget:\n  targets: [{preset: identity}]\n  methods: [ik]\n", "", nullptr).empty());
}

TEST(SampleSpec, SamplesAreSeededNamedAndWithinTheConfiguredBounds) {
  core::SampleSpec spec;
  spec.count = 200;
  spec.seed = 42;
  spec.uniform_min = 0.9;
  spec.uniform_max = 1.3;
  auto a = core::sample_bodies(spec, "aug");
  auto b = core::sample_bodies(spec, "aug");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), 200u);
  EXPECT_EQ((*a)[0].name, "aug-0");
  EXPECT_EQ((*a)[199].name, "aug-199");
  double lo = 10, hi = 0;
  for (size_t i = 0; i < a->size(); ++i) {
    const auto& p = (*a)[i];
    EXPECT_EQ(p.factor, (*b)[i].factor) << i;
    const double size = *p.factor[static_cast<size_t>(core::Segment::Uniform)];
    lo = std::min(lo, size);
    hi = std::max(hi, size);
    EXPECT_GE(size, spec.uniform_min - 1e-12) << i;
    EXPECT_LE(size, spec.uniform_max + 1e-12) << i;
    for (core::Segment leg : {core::Segment::Thigh, core::Segment::Shin}) {
      const double f = *p.factor[static_cast<size_t>(leg)];
      EXPECT_GE(f, spec.uniform_min * spec.segment_min - 1e-12) << i;
      EXPECT_LE(f, spec.uniform_max * spec.segment_max + 1e-12) << i;
    }
  }
  // The draws spread over the range (centred on 1.1), not collapsed onto its middle.
  EXPECT_LT(lo, 1.0);
  EXPECT_GT(hi, 1.2);
  spec.seed = 43;
  auto c = core::sample_bodies(spec, "aug");
  ASSERT_TRUE(c.ok());
  EXPECT_NE((*c)[0].factor, (*a)[0].factor);
}

TEST(SampleSpec, AConfigSampleIsCoresSampleSpec) {
  const ResolvedTarget t = config_target("{name: aug, sample: {count: 3, seed: 7, uniform_min: 0.9}}");
  core::SampleSpec spec;
  spec.count = 3;
  spec.seed = 7;
  spec.uniform_min = 0.9;
  auto bodies = core::sample_bodies(spec, "aug");
  ASSERT_TRUE(bodies.ok());
  ASSERT_TRUE(t.proportions.has_value());
  EXPECT_EQ(t.proportions->factor, (*bodies)[0].factor);
  EXPECT_FALSE(core::validate_sample_spec(core::SampleSpec{}).ok());  // count 0
}

}  // namespace
}  // namespace footfall::pipeline
