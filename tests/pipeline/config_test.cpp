#include "pipeline/config.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace footfall::pipeline {

// Readable values in failure messages: print config sections as their canonical YAML.
std::string section_text(const RunConfig& c, const std::string& section) {
  const std::string all = to_yaml(c);
  std::string out;
  bool inside = false;
  std::istringstream lines(all);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] != ' ') inside = line == section + ":";
    if (inside) out += line + "\n";
  }
  return out;
}
void PrintTo(const core::MetricThresholds& v, std::ostream* os) {
  RunConfig c;
  c.metrics = v;
  *os << "\n" << section_text(c, "metrics");
}
void PrintTo(const RunOptions& v, std::ostream* os) {
  RunConfig c;
  c.run = v;
  *os << "\n" << section_text(c, "run");
}
void PrintTo(const OutputsConfig& v, std::ostream* os) {
  RunConfig c;
  c.outputs = v;
  *os << "\n" << section_text(c, "outputs");
}
void PrintTo(const NormaliseConfig& v, std::ostream* os) {
  RunConfig c;
  c.normalise = v;
  *os << "\n" << section_text(c, "normalise");
}
void PrintTo(const ClipSettings& v, std::ostream* os) {
  RunConfig c;
  c.inputs.clip = v;
  *os << "\n" << section_text(c, "inputs");
}
void PrintTo(const TargetConfig& v, std::ostream* os) {
  RunConfig c;
  c.retarget.targets = {v};
  *os << "\n" << section_text(c, "retarget");
}

namespace {

namespace fs = std::filesystem;

fs::path configs_dir() { return test::source_dir() / "configs"; }
fs::path fixtures_dir() { return test::source_dir() / "tests" / "data" / "configs"; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string dump(const std::vector<ConfigError>& errors) {
  return format_config_errors("cfg.yaml", errors);
}

// Validates text as if it were /cfg/dir/cfg.yaml.
std::vector<ConfigError> validate(const std::string& yaml, RunConfig* out = nullptr) {
  return validate_config_text(yaml, "/cfg/dir/cfg.yaml", out);
}

// The single error for key_path; fails the test if there is not exactly one.
const ConfigError* only_error_for(const std::vector<ConfigError>& errors, const std::string& key) {
  const ConfigError* found = nullptr;
  int n = 0;
  for (const auto& e : errors) {
    if (e.key_path == key) {
      found = &e;
      ++n;
    }
  }
  EXPECT_EQ(n, 1) << "errors for " << key << " in:\n" << dump(errors);
  return found;
}

// A valid head to which tests append the part they break.
constexpr const char* kHead =
    "inputs:\n"
    "  roots: [clips]\n"
    "retarget:\n"
    "  targets:\n"
    "    - preset: uniform-60\n";

// -----------------------------------------------------------------------------------------
// The reference config and its sync with the code

// Key paths the reference mentions, list indices replaced by "[]", segment-value forms by
// "<segment>", as known_key_paths() spells them.
std::set<std::string> reference_key_paths(const RunConfig& cfg) {
  const std::regex index(R"(\[[0-9]+\])");
  const std::regex segment_form(R"(\.segments\.[a-z_]+\.(factor|length_m)$)");
  std::set<std::string> out;
  for (const auto& [path, mark] : cfg.source.key_marks) {
    std::string p = std::regex_replace(path, index, "[]");
    p = std::regex_replace(p, segment_form, ".segments.<segment>.$1");
    if (!p.empty() && p.back() == ']') continue;  // a list item, not a key
    out.insert(p);
  }
  return out;
}

TEST(ReferenceConfig, ParsesWithoutErrors) {
  RunConfig cfg;
  const auto errors = validate_config_text(read_text(configs_dir() / "reference.yaml"),
                                           (configs_dir() / "reference.yaml").string(), &cfg);
  EXPECT_TRUE(errors.empty()) << dump(errors);
}

TEST(ReferenceConfig, MentionsEveryKeyTheCodeKnowsAndNoOther) {
  RunConfig cfg;
  const auto errors = validate_config_text(read_text(configs_dir() / "reference.yaml"),
                                           (configs_dir() / "reference.yaml").string(), &cfg);
  ASSERT_TRUE(errors.empty()) << dump(errors);
  const std::set<std::string> in_reference = reference_key_paths(cfg);
  const std::vector<std::string> known = known_key_paths();
  ASSERT_GT(known.size(), 60u);
  for (const auto& k : known) EXPECT_TRUE(in_reference.count(k)) << "reference.yaml lacks " << k;
  for (const auto& k : in_reference)
    EXPECT_TRUE(std::binary_search(known.begin(), known.end(), k)) << "code does not know " << k;
}

TEST(ReferenceConfig, ValuesEqualTheDefaultsInCode) {
  const fs::path ref = configs_dir() / "reference.yaml";
  RunConfig cfg;
  const auto errors = validate_config_text(read_text(ref), ref.string(), &cfg);
  ASSERT_TRUE(errors.empty()) << dump(errors);
  const RunConfig def;

  // Sections without lists: exactly the defaults.
  EXPECT_EQ(cfg.version, def.version);
  EXPECT_EQ(cfg.normalise, def.normalise);
  EXPECT_EQ(cfg.metrics, def.metrics);
  EXPECT_EQ(cfg.run, def.run);
  OutputsConfig outputs = def.outputs;
  outputs.dir = (configs_dir() / def.outputs.dir).lexically_normal().string();
  EXPECT_EQ(cfg.outputs, outputs);
  EXPECT_EQ(cfg.inputs.globs, def.inputs.globs);
  EXPECT_EQ(cfg.inputs.formats, def.inputs.formats);
  EXPECT_EQ(cfg.inputs.clip, def.inputs.clip);
  EXPECT_EQ(cfg.retarget.methods, def.retarget.methods);
  EXPECT_EQ(cfg.retarget.ground_match, def.retarget.ground_match);
  EXPECT_EQ(cfg.retarget.ground_height_m, def.retarget.ground_height_m);
  EXPECT_EQ(cfg.retarget.anchor_first_frame, def.retarget.anchor_first_frame);

  // Lists have no default entries: the reference shows examples. Each example entry
  // equals a default entry except for the fields the example exists to show.
  ASSERT_EQ(cfg.inputs.roots.size(), 2u);
  EXPECT_EQ(cfg.inputs.roots[0].settings, ClipSettings{});
  EXPECT_EQ(cfg.inputs.roots[1].settings, ClipSettings{});
  ASSERT_EQ(cfg.inputs.files.size(), 1u);
  EXPECT_EQ(cfg.inputs.files[0].settings, ClipSettings{});

  ASSERT_EQ(cfg.retarget.targets.size(), 4u);
  TargetConfig file_target;
  file_target.kind = TargetKind::File;
  file_target.name = cfg.retarget.targets[0].name;
  file_target.file = cfg.retarget.targets[0].file;
  EXPECT_EQ(cfg.retarget.targets[0], file_target);

  TargetConfig spec_target;
  spec_target.kind = TargetKind::Segments;
  spec_target.name = cfg.retarget.targets[1].name;
  // The example: every segment listed at factor 1 (its default), the shin at 0.5 m.
  auto example = core::parse_proportion_spec(
      "uniform=1,thigh=1,shin=0.5m,foot=1,toe=1,pelvis_width=1,spine=1,neck_head=1,upper_arm=1,forearm=1,hand=1");
  ASSERT_TRUE(example.ok());
  spec_target.segments = *example;
  spec_target.segments.name.clear();
  EXPECT_EQ(cfg.retarget.targets[1], spec_target);

  EXPECT_EQ(cfg.retarget.targets[2].kind, TargetKind::Preset);

  TargetConfig sample_target;
  sample_target.kind = TargetKind::Sample;
  sample_target.sample.count = cfg.retarget.targets[3].sample.count;  // required, no default
  EXPECT_EQ(cfg.retarget.targets[3], sample_target);
}

TEST(ReferenceConfig, AKeyUnknownToTheCodeFailsValidation) {
  // What the sync test relies on: a key in the reference that the code does not know
  // is an error, so the reference cannot document keys that do not exist.
  std::string text = read_text(configs_dir() / "reference.yaml");
  const std::string anchor = "  anchor_first_frame: false\n";
  const auto pos = text.find(anchor);
  ASSERT_NE(pos, std::string::npos);
  text.insert(pos + anchor.size(), "  leg_ratio: 0.5\n");
  const auto errors = validate_config_text(text, (configs_dir() / "reference.yaml").string(), nullptr);
  ASSERT_EQ(errors.size(), 1u) << dump(errors);
  EXPECT_EQ(errors[0].key_path, "retarget.leg_ratio");
  const auto line = std::count(text.begin(), text.begin() + static_cast<long>(pos + anchor.size()), '\n') + 1;
  EXPECT_EQ(errors[0].line, line);
}

TEST(ShippedConfigs, EveryFileInConfigsValidates) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(configs_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    const LoadedConfig loaded = load_config_file(entry.path().string());
    EXPECT_TRUE(loaded.errors.empty())
        << format_config_errors(entry.path().string(), loaded.errors);
  }
  EXPECT_GE(n, 4);  // reference, demo, paper, augment
}

TEST(ShippedConfigs, PaperConfigIsThePapersExperiment) {
  auto cfg = load_config((configs_dir() / "paper.yaml").string());
  ASSERT_TRUE(cfg.ok()) << format_error(cfg.error());
  ASSERT_EQ(cfg->inputs.roots.size(), 1u);
  EXPECT_EQ(cfg->inputs.roots[0].path,
            (configs_dir() / "../../shared/data/cmu-bvh").lexically_normal().string());
  EXPECT_EQ(cfg->retarget.methods, (std::vector<core::RetargetMethod>{core::RetargetMethod::Copy, core::RetargetMethod::RootScale,
                                                                      core::RetargetMethod::LimbVector}));
  EXPECT_EQ(cfg->retarget.ground_match,
            (std::vector<core::GroundMatch>{core::GroundMatch::Paper, core::GroundMatch::Robust}));
  ASSERT_EQ(cfg->retarget.targets.size(), 1u);
  EXPECT_EQ(cfg->retarget.targets[0].preset, "paper-table1");
  // 75 and 87 at 60 fps, the others at their header rate.
  EXPECT_EQ(resolve_clip_settings(cfg->inputs, 0, "75_16.bvh").fps, 60.0);
  EXPECT_EQ(resolve_clip_settings(cfg->inputs, 0, "87_04.bvh").fps, 60.0);
  EXPECT_FALSE(resolve_clip_settings(cfg->inputs, 0, "12_01.bvh").fps.has_value());
  for (const char* clip : {"12_01.bvh", "16_05.bvh", "75_16.bvh", "87_04.bvh"}) {
    EXPECT_TRUE(std::any_of(cfg->inputs.globs.begin(), cfg->inputs.globs.end(),
                            [&](const std::string& g) { return glob_match(g, clip); }))
        << clip;
  }
}

TEST(ShippedConfigs, PaperConfigInputsExistInTheSharedData) {
  FOOTFALL_REQUIRE_SHARED_DATA();
  auto cfg = load_config((configs_dir() / "paper.yaml").string());
  ASSERT_TRUE(cfg.ok()) << format_error(cfg.error());
  // In a worktree ../../shared may not be the shared data; point the root at it.
  apply_cli_overrides(*cfg, {(test::shared_data() / "cmu-bvh").string()}, "", std::nullopt);
  EXPECT_TRUE(check_paths(*cfg).empty()) << dump(check_paths(*cfg));
  for (const char* clip : {"12_01.bvh", "16_05.bvh", "75_16.bvh", "87_04.bvh"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(cfg->inputs.roots[0].path) / clip)) << clip;
}

TEST(ShippedConfigs, AugmentConfigSamplesSixteenSeededTargets) {
  auto cfg = load_config((configs_dir() / "augment.yaml").string());
  ASSERT_TRUE(cfg.ok()) << format_error(cfg.error());
  ASSERT_EQ(cfg->retarget.targets.size(), 1u);
  EXPECT_EQ(cfg->retarget.targets[0].kind, TargetKind::Sample);
  EXPECT_EQ(cfg->retarget.targets[0].sample.count, 16);
}

TEST(ShippedConfigs, DemoConfigUsesEveryMethodAndOutput) {
  auto cfg = load_config((configs_dir() / "demo.yaml").string());
  ASSERT_TRUE(cfg.ok()) << format_error(cfg.error());
  EXPECT_EQ(cfg->retarget.methods.size(), 3u);
  EXPECT_EQ(cfg->outputs.artefacts.size(), 4u);
  std::set<TargetKind> kinds;
  for (const auto& t : cfg->retarget.targets) kinds.insert(t.kind);
  EXPECT_TRUE(kinds.count(TargetKind::Preset) && kinds.count(TargetKind::Segments) &&
              kinds.count(TargetKind::Sample));
  EXPECT_EQ(cfg->inputs.roots.at(0).path, (test::source_dir() / "data").lexically_normal().string());
}

// -----------------------------------------------------------------------------------------
// Values and defaults

TEST(ConfigValues, MinimalConfigGetsEveryDefault) {
  RunConfig cfg;
  const auto errors = validate(kHead, &cfg);
  ASSERT_TRUE(errors.empty()) << dump(errors);
  const RunConfig def;
  EXPECT_EQ(cfg.inputs.globs, def.inputs.globs);
  EXPECT_EQ(cfg.inputs.clip, ClipSettings{});
  EXPECT_EQ(cfg.retarget.methods, std::vector<core::RetargetMethod>{core::RetargetMethod::LimbVector});
  EXPECT_EQ(cfg.metrics, def.metrics);
  EXPECT_EQ(cfg.run, def.run);
  EXPECT_EQ(cfg.outputs.dir, "/cfg/dir/out");
  ASSERT_EQ(cfg.inputs.roots.size(), 1u);
  EXPECT_EQ(cfg.inputs.roots[0].path, "/cfg/dir/clips");
}

TEST(ConfigValues, UnitsAcceptNamesAndNumbers) {
  const std::pair<const char*, double> cases[] = {
      {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"inch", 0.0254}, {"ft", 0.3048},
      {"cmu", 0.0254 / 0.45}, {"0.025", 0.025}, {"2", 2.0}};
  for (const auto& [text, metres] : cases) {
    RunConfig cfg;
    const std::string yaml = "inputs:\n  roots: [clips]\n  clip: {units: " + std::string(text) +
                             "}\nretarget:\n  targets: [{preset: uniform-60}]\n";
    const auto e = validate(yaml, &cfg);
    ASSERT_TRUE(e.empty()) << text << "\n" << dump(e);
    ASSERT_TRUE(cfg.inputs.clip.unit_m.has_value()) << text;
    EXPECT_DOUBLE_EQ(*cfg.inputs.clip.unit_m, metres) << text;
  }
}

TEST(ConfigValues, ClipSettingsParseEveryKind) {
  RunConfig cfg;
  const auto errors = validate(
      "inputs:\n"
      "  roots:\n"
      "    - path: a\n"
      "      up_axis: -z\n"
      "      fps: 60\n"
      "      trim_converter_frames: 2\n"
      "      translation: replace\n"
      "      joint_map: {left.hip: lThigh, right.hip: rThigh, left.toe: auto}\n"
      "      asf_skeleton: ../skel/02.asf\n"
      "retarget:\n"
      "  targets: [{preset: uniform-60}]\n"
      "  ground_height_m: auto\n"
      "  anchor_first_frame: true\n"
      "normalise: {resample_fps: 30}\n"
      "outputs: {exr: {pixel_type: half, compression: piz}}\n"
      "run: {threads: 3, max_clips_in_flight: 2, fail_fast: true, incremental: true}\n",
      &cfg);
  ASSERT_TRUE(errors.empty()) << dump(errors);
  const ClipSettings& s = cfg.inputs.roots.at(0).settings;
  EXPECT_EQ(s.up_axis, core::UpAxis::NegZ);
  EXPECT_EQ(s.fps, 60.0);
  EXPECT_EQ(s.trim_converter_frames, 2);
  EXPECT_EQ(s.translation, core::TranslationConvention::ReplaceOffset);
  EXPECT_EQ(s.joint_map, (core::LegJointMap{{"left.hip", "lThigh"}, {"right.hip", "rThigh"}}));
  EXPECT_EQ(s.asf_skeleton, "/cfg/skel/02.asf");
  EXPECT_FALSE(cfg.retarget.ground_height_m.has_value());
  EXPECT_TRUE(cfg.retarget.anchor_first_frame);
  EXPECT_EQ(cfg.normalise.resample_fps, 30.0);
  EXPECT_EQ(cfg.outputs.exr_pixel_type, io::ExrPixelType::Half);
  EXPECT_EQ(cfg.outputs.exr_compression, io::ExrCompression::Piz);
  EXPECT_EQ(cfg.run, (RunOptions{3, 2, true, true}));
}

TEST(ConfigValues, TargetsOfEveryKindParse) {
  RunConfig cfg;
  const auto errors = validate(
      "inputs: {roots: [clips]}\n"
      "retarget:\n"
      "  targets:\n"
      "    - {file: skel/bandai.bvh, units: cm, joint_map: {left.hip: UpperLeg_L}}\n"
      "    - segments: {uniform: 0.9, thigh: 0.8, shin: {length_m: 0.4}, hand: {factor: 1.1}}\n"
      "    - preset: paper-table1\n"
      "    - {name: aug, sample: {count: 5, seed: 42, uniform_min: 0.9, symmetric: false}}\n",
      &cfg);
  ASSERT_TRUE(errors.empty()) << dump(errors);
  const auto& t = cfg.retarget.targets;
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].kind, TargetKind::File);
  EXPECT_EQ(t[0].file, "/cfg/dir/skel/bandai.bvh");
  EXPECT_EQ(t[0].file_unit_m, 0.01);
  EXPECT_EQ(t[0].file_joint_map.at("left.hip"), "UpperLeg_L");
  EXPECT_EQ(t[1].kind, TargetKind::Segments);
  const auto seg = [&](core::Segment s) { return static_cast<std::size_t>(s); };
  EXPECT_EQ(t[1].segments.factor[seg(core::Segment::Uniform)], 0.9);
  EXPECT_EQ(t[1].segments.factor[seg(core::Segment::Thigh)], 0.8);
  EXPECT_EQ(t[1].segments.length_m[seg(core::Segment::Shin)], 0.4);
  EXPECT_EQ(t[1].segments.factor[seg(core::Segment::Hand)], 1.1);
  EXPECT_FALSE(t[1].segments.factor[seg(core::Segment::Foot)] || t[1].segments.length_m[seg(core::Segment::Foot)]);
  EXPECT_EQ(t[2].preset, "paper-table1");
  EXPECT_EQ(t[3].sample.count, 5);
  EXPECT_EQ(t[3].sample.seed, 42u);
  EXPECT_EQ(t[3].sample.uniform_min, 0.9);
  EXPECT_FALSE(t[3].sample.symmetric);
  EXPECT_EQ(target_name(t[0], 0), "bandai");
  EXPECT_EQ(target_name(t[1], 1), "segments-1");
  EXPECT_EQ(target_name(t[2], 2), "paper-table1");
  EXPECT_EQ(target_name(t[3], 3), "aug");
}

TEST(ConfigValues, RelativePathsResolveAgainstTheConfigFolderFromAnyWorkingDirectory) {
  const fs::path old_cwd = fs::current_path();
  const fs::path tmp = test::temp_dir("config-cwd");
  fs::current_path(tmp);
  auto cfg = load_config((fixtures_dir() / "relative_paths.yaml").string());
  fs::current_path(old_cwd);
  ASSERT_TRUE(cfg.ok()) << format_error(cfg.error());
  const fs::path dir = fixtures_dir();
  EXPECT_EQ(cfg->inputs.roots.at(0).path, (dir / "../library").lexically_normal().string());
  EXPECT_EQ(cfg->inputs.roots.at(1).path, "/abs/library");
  EXPECT_EQ(cfg->inputs.clip.asf_skeleton, (dir / "skeletons/02.asf").lexically_normal().string());
  EXPECT_EQ(cfg->retarget.targets.at(0).file,
            (dir / "../skeletons/target.bvh").lexically_normal().string());
  EXPECT_EQ(cfg->outputs.dir, (dir / "../../out/test").lexically_normal().string());
  fs::remove_all(tmp);
}

TEST(ConfigValues, RelativeConfigPathIsTakenFromTheWorkingDirectory) {
  const fs::path old_cwd = fs::current_path();
  fs::current_path(fixtures_dir());
  auto cfg = load_config("minimal.yaml");
  fs::current_path(old_cwd);
  ASSERT_TRUE(cfg.ok()) << format_error(cfg.error());
  EXPECT_EQ(cfg->inputs.roots.at(0).path, (fixtures_dir() / "clips").lexically_normal().string());
}

TEST(ConfigValues, CliOverridesReplaceRootsOutputAndThreads) {
  RunConfig cfg;
  ASSERT_TRUE(validate(std::string(kHead) + "run: {threads: 2}\n", &cfg).empty());
  apply_cli_overrides(cfg, {"/lib/a", "rel/b"}, "results", 6);
  ASSERT_EQ(cfg.inputs.roots.size(), 2u);
  EXPECT_EQ(cfg.inputs.roots[0].path, "/lib/a");
  EXPECT_EQ(cfg.inputs.roots[1].path, (fs::current_path() / "rel/b").lexically_normal().string());
  EXPECT_EQ(cfg.outputs.dir, (fs::current_path() / "results").lexically_normal().string());
  EXPECT_EQ(cfg.run.threads, 6);

  RunConfig kept;
  ASSERT_TRUE(validate(kHead, &kept).empty());
  apply_cli_overrides(kept, {}, "", std::nullopt);
  EXPECT_EQ(kept.inputs.roots.at(0).path, "/cfg/dir/clips");
  EXPECT_EQ(kept.outputs.dir, "/cfg/dir/out");
  EXPECT_EQ(kept.run.threads, 0);
}

TEST(ConfigValues, FileOverridesLayerOverRootAndClipSettings) {
  RunConfig cfg;
  const auto errors = validate(
      "inputs:\n"
      "  roots:\n"
      "    - {path: a, units: cm, joint_map: {left.hip: A}}\n"
      "    - b\n"
      "  clip: {units: m, fps: 100, joint_map: {left.knee: K}}\n"
      "  files:\n"
      "    - {match: \"**/75_*.bvh\", fps: 60}\n"
      "    - {match: \"sub/**\", up_axis: z, joint_map: {left.hip: B}}\n"
      "retarget: {targets: [{preset: uniform-60}]}\n",
      &cfg);
  ASSERT_TRUE(errors.empty()) << dump(errors);
  const ClipSettings a = resolve_clip_settings(cfg.inputs, 0, "x/75_16.bvh");
  EXPECT_EQ(a.unit_m, 0.01);  // root beats clip
  EXPECT_EQ(a.fps, 60.0);     // file beats clip
  EXPECT_FALSE(a.up_axis.has_value());
  EXPECT_EQ(a.joint_map, (core::LegJointMap{{"left.hip", "A"}, {"left.knee", "K"}}));
  const ClipSettings b = resolve_clip_settings(cfg.inputs, 1, "sub/deep/75_01.bvh");
  EXPECT_EQ(b.unit_m, 1.0);
  EXPECT_EQ(b.fps, 60.0);
  EXPECT_EQ(b.up_axis, core::UpAxis::Z);
  EXPECT_EQ(b.joint_map.at("left.hip"), "B");
  EXPECT_EQ(resolve_clip_settings(cfg.inputs, 1, "12_01.bvh").fps, 100.0);
}

TEST(ConfigValues, CanonicalYamlLoadsBackToTheSameConfig) {
  for (const char* name : {"reference.yaml", "demo.yaml", "paper.yaml", "augment.yaml"}) {
    const fs::path path = configs_dir() / name;
    RunConfig cfg;
    ASSERT_TRUE(validate_config_text(read_text(path), path.string(), &cfg).empty()) << name;
    const std::string text = to_yaml(cfg);
    RunConfig back;
    const auto errors = validate_config_text(text, path.string(), &back);
    ASSERT_TRUE(errors.empty()) << name << "\n" << dump(errors) << text;
    EXPECT_EQ(back.inputs, cfg.inputs) << name;
    EXPECT_EQ(back.normalise, cfg.normalise) << name;
    EXPECT_EQ(back.retarget, cfg.retarget) << name;
    EXPECT_EQ(back.metrics, cfg.metrics) << name;
    EXPECT_EQ(back.outputs, cfg.outputs) << name;
    EXPECT_EQ(back.run, cfg.run) << name;
    EXPECT_EQ(to_yaml(back), text) << name;
  }
}

TEST(ConfigValues, FingerprintChangesWithOutputSettingsOnly) {
  RunConfig a;
  ASSERT_TRUE(validate(kHead, &a).empty());
  const std::string base = config_fingerprint(a);
  EXPECT_EQ(base.size(), 16u);
  RunConfig b = a;
  b.run.threads = 7;                                  // how, not what
  b.outputs.dir = "/elsewhere";
  apply_cli_overrides(b, {"/other/library"}, "", std::nullopt);
  EXPECT_EQ(config_fingerprint(b), base);
  RunConfig c = a;
  c.metrics.drift_m = 0.07;
  EXPECT_NE(config_fingerprint(c), base);
  RunConfig d = a;
  d.retarget.targets[0].preset = "uniform-80";
  EXPECT_NE(config_fingerprint(d), base);
  RunConfig e = a;
  e.inputs.roots[0].settings.fps = 60.0;
  EXPECT_NE(config_fingerprint(e), base);
}

TEST(GlobMatch, MatchesSegmentsStarsAndDoubleStars) {
  EXPECT_TRUE(glob_match("**/*.bvh", "a.bvh"));
  EXPECT_TRUE(glob_match("**/*.bvh", "x/y/a.bvh"));
  EXPECT_FALSE(glob_match("**/*.bvh", "x/a.amc"));
  EXPECT_TRUE(glob_match("*.bvh", "a.bvh"));
  EXPECT_FALSE(glob_match("*.bvh", "x/a.bvh"));  // '*' stays in one segment
  EXPECT_TRUE(glob_match("x/**", "x/y/z.bvh"));
  EXPECT_TRUE(glob_match("x/**/z.bvh", "x/z.bvh"));
  EXPECT_TRUE(glob_match("7?_*.bvh", "75_16.bvh"));
  EXPECT_FALSE(glob_match("7?_*.bvh", "175_16.bvh"));
  EXPECT_TRUE(glob_match("75_*.BVH", "75_16.bvh"));  // ASCII case is ignored
  EXPECT_TRUE(glob_match("a*b*c", "aXbYc"));
  EXPECT_FALSE(glob_match("a*b*c", "aXbY"));
}

TEST(ConfigValues, KnownKeyPathsCoverTheSchema) {
  const auto keys = known_key_paths();
  for (const char* k : {"inputs.roots", "inputs.roots[].path", "inputs.files[].match",
                        "inputs.clip.joint_map.left.toe_tip", "retarget.targets[].sample.count",
                        "retarget.targets[].segments.pelvis_width",
                        "retarget.targets[].segments.<segment>.length_m", "outputs.exr.compression",
                        "run.max_clips_in_flight", "metrics.drift_m", "normalise.resample_fps"}) {
    EXPECT_TRUE(std::binary_search(keys.begin(), keys.end(), std::string(k))) << k;
  }
}

// -----------------------------------------------------------------------------------------
// Errors: each kind names its key path and position

TEST(ConfigErrors, UnknownKeySuggestsTheClosestKey) {
  const auto errors = validate(std::string(kHead) + "  methds: [copy]\n");
  const ConfigError* e = only_error_for(errors, "retarget.methds");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->line, 6);
  EXPECT_EQ(e->column, 3);
  EXPECT_NE(e->message.find("did you mean 'methods'?"), std::string::npos) << e->message;
}

TEST(ConfigErrors, UnknownKeyInsideAListEntryNamesItsIndex) {
  const auto errors = validate(
      "inputs: {roots: [clips]}\n"
      "retarget:\n"
      "  targets:\n"
      "    - preset: uniform-60\n"
      "    - preset: uniform-80\n"
      "    - preset: paper-table1\n"
      "      leg_ratio: 0.5\n");
  ASSERT_EQ(errors.size(), 1u) << dump(errors);
  EXPECT_EQ(errors[0].key_path, "retarget.targets[2].leg_ratio");
  EXPECT_EQ(errors[0].line, 7);
  EXPECT_EQ(errors[0].message.find("did you mean"), std::string::npos);  // nothing close
}

TEST(ConfigErrors, UnknownTopLevelSectionSuggestsTheSection) {
  const auto errors = validate(std::string(kHead) + "output: {dir: x}\n");
  const ConfigError* e = only_error_for(errors, "output");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->line, 6);
  EXPECT_NE(e->message.find("'outputs'"), std::string::npos);
}

TEST(ConfigErrors, UnknownJointRoleSuggestsTheRole) {
  const auto e2 = validate(
      "inputs:\n  roots: [clips]\n  clip:\n    joint_map: {left.hp: LeftUpLeg}\n"
      "retarget: {targets: [{preset: uniform-60}]}\n");
  const ConfigError* e = only_error_for(e2, "inputs.clip.joint_map.left.hp");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->line, 4);
  EXPECT_NE(e->message.find("'left.hip'"), std::string::npos);
}

TEST(ConfigErrors, DuplicateKeyIsAnError) {
  const auto errors = validate(std::string(kHead) + "run:\n  threads: 2\n  threads: 3\n");
  const ConfigError* e = only_error_for(errors, "run.threads");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->line, 8);
  EXPECT_NE(e->message.find("twice"), std::string::npos);
}

TEST(ConfigErrors, WrongTypesNameTheKey) {
  const auto errors = validate(std::string(kHead) +
                               "  anchor_first_frame: maybe\n"     // 6
                               "run:\n"                             // 7
                               "  threads: four\n"                  // 8
                               "  max_clips_in_flight: [1]\n"       // 9
                               "metrics:\n"                         // 10
                               "  drift_m: \"0.05\"\n"              // 11 quoted: a string
                               "outputs: [dir]\n");                 // 12
  ASSERT_EQ(errors.size(), 5u) << dump(errors);
  const std::pair<const char*, int> expected[] = {{"retarget.anchor_first_frame", 6},
                                                  {"run.threads", 8},
                                                  {"run.max_clips_in_flight", 9},
                                                  {"metrics.drift_m", 11},
                                                  {"outputs", 12}};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(errors[i].key_path, expected[i].first);
    EXPECT_EQ(errors[i].line, expected[i].second) << errors[i].key_path;
  }
}

TEST(ConfigErrors, OutOfRangeValuesNameTheKey) {
  const auto errors = validate(std::string(kHead) +
                               "run: {max_clips_in_flight: 0, threads: -1}\n"       // 6
                               "metrics: {penetration_m: -0.01}\n"                  // 7
                               "normalise: {resample_fps: 0}\n"                     // 8
                               "inputs_x: 1\n");                                    // 9
  EXPECT_NE(only_error_for(errors, "run.max_clips_in_flight"), nullptr);
  EXPECT_NE(only_error_for(errors, "run.threads"), nullptr);
  const ConfigError* p = only_error_for(errors, "metrics.penetration_m");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->line, 7);
  EXPECT_NE(p->message.find("greater than 0"), std::string::npos) << p->message;
  const ConfigError* r = only_error_for(errors, "normalise.resample_fps");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->line, 8);
  EXPECT_NE(only_error_for(errors, "inputs_x"), nullptr);
}

TEST(ConfigErrors, NonFiniteNumbersAreRejected) {
  const auto errors = validate(std::string(kHead) + "metrics: {drift_m: .nan, floating_m: .inf}\n");
  EXPECT_NE(only_error_for(errors, "metrics.drift_m"), nullptr);
  EXPECT_NE(only_error_for(errors, "metrics.floating_m"), nullptr);
}

TEST(ConfigErrors, UnknownEnumValueListsTheChoicesAndSuggests) {
  const auto errors = validate(std::string(kHead) +
                               "  methods: [copy, limb-vectr]\n"      // 6
                               "  ground_match: [paper, paper]\n");   // 7
  const ConfigError* m = only_error_for(errors, "retarget.methods[1]");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->line, 6);
  EXPECT_NE(m->message.find("did you mean 'limb-vector'?"), std::string::npos) << m->message;
  EXPECT_NE(m->message.find("root-scale"), std::string::npos);
  const ConfigError* g = only_error_for(errors, "retarget.ground_match[1]");
  ASSERT_NE(g, nullptr);
  EXPECT_NE(g->message.find("twice"), std::string::npos);

  const auto e2 = validate(
      "inputs:\n  roots: [clips]\n  clip: {up_axis: w, units: furlong, translation: sum}\n"
      "retarget: {targets: [{preset: uniform-60}]}\n"
      "outputs: {exr: {compression: zip2, pixel_type: double}, artefacts: [tensr]}\n");
  for (const char* k : {"inputs.clip.up_axis", "inputs.clip.units", "inputs.clip.translation",
                        "outputs.exr.compression", "outputs.exr.pixel_type", "outputs.artefacts[0]"}) {
    const ConfigError* e = only_error_for(e2, k);
    ASSERT_NE(e, nullptr) << k;
    EXPECT_GT(e->line, 0) << k;
  }
}

TEST(ConfigErrors, UnknownPresetSuggestsAKnownOne) {
  const auto errors = validate("inputs: {roots: [clips]}\nretarget:\n  targets:\n    - preset: paper-table\n");
  const ConfigError* e = only_error_for(errors, "retarget.targets[0].preset");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->line, 4);
  EXPECT_NE(e->message.find("did you mean 'paper-table1'?"), std::string::npos) << e->message;
}

TEST(ConfigErrors, MissingRequiredKeysAreErrors) {
  const auto no_targets = validate("inputs: {roots: [clips]}\n");
  const ConfigError* t = only_error_for(no_targets, "retarget.targets");
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->message.find("missing required key"), std::string::npos);

  const auto no_targets_key = validate("inputs: {roots: [clips]}\nretarget:\n  methods: [copy]\n");
  const ConfigError* t2 = only_error_for(no_targets_key, "retarget.targets");
  ASSERT_NE(t2, nullptr);
  EXPECT_EQ(t2->line, 3);

  const auto errors = validate(
      "inputs:\n"
      "  roots:\n"
      "    - units: cm\n"                     // 3: no path
      "  files:\n"
      "    - fps: 60\n"                       // 5: no match
      "retarget:\n"
      "  targets:\n"
      "    - sample: {seed: 1}\n");           // 8: no count
  const ConfigError* p = only_error_for(errors, "inputs.roots[0].path");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->line, 3);
  const ConfigError* m = only_error_for(errors, "inputs.files[0].match");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->line, 5);
  const ConfigError* c = only_error_for(errors, "retarget.targets[0].sample.count");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->line, 8);
}

TEST(ConfigErrors, TargetMustBeExactlyOneKind) {
  const auto errors = validate(
      "inputs: {roots: [clips]}\n"
      "retarget:\n"
      "  targets:\n"
      "    - name: nothing\n"                                  // 4: none
      "    - {preset: uniform-60, file: skel.bvh}\n"           // 5: two
      "    - {preset: uniform-80, units: cm}\n");              // 6: units on a preset
  const ConfigError* none = only_error_for(errors, "retarget.targets[0]");
  ASSERT_NE(none, nullptr);
  EXPECT_EQ(none->line, 4);
  EXPECT_NE(none->message.find("found none"), std::string::npos);
  const ConfigError* two = only_error_for(errors, "retarget.targets[1]");
  ASSERT_NE(two, nullptr);
  EXPECT_EQ(two->line, 5);
  EXPECT_NE(two->message.find("preset, file"), std::string::npos) << two->message;
  const ConfigError* units = only_error_for(errors, "retarget.targets[2].units");
  ASSERT_NE(units, nullptr);
  EXPECT_EQ(units->line, 6);
}

TEST(ConfigErrors, BadTargetDetailsNameTheirKeys) {
  const auto errors = validate(
      "inputs: {roots: [clips]}\n"
      "retarget:\n"
      "  targets:\n"
      "    - {file: skel.fbx}\n"                                              // 4
      "    - segments: {uniform: {length_m: 1}, shin: {factor: 1, length_m: 0.4}, knee: 1}\n"  // 5
      "    - {name: \"a b\", preset: uniform-60}\n"                           // 6
      "    - {sample: {count: 0, uniform_min: 1.3, uniform_max: 1.1}}\n"     // 7
      "    - {name: dup, preset: uniform-60}\n"                               // 8
      "    - {name: dup, preset: uniform-80}\n");                             // 9
  for (const auto& [key, line] : std::vector<std::pair<std::string, int>>{
           {"retarget.targets[0].file", 4},
           {"retarget.targets[1].segments.uniform", 5},
           {"retarget.targets[1].segments.shin", 5},
           {"retarget.targets[1].segments.knee", 5},
           {"retarget.targets[2].name", 6},
           {"retarget.targets[3].sample.count", 7},
           {"retarget.targets[3].sample.uniform_max", 7},
           {"retarget.targets[5].name", 9}}) {
    const ConfigError* e = only_error_for(errors, key);
    ASSERT_NE(e, nullptr) << key;
    EXPECT_EQ(e->line, line) << key;
  }
}

TEST(ConfigErrors, BadInputsNameTheirKeys) {
  const auto errors = validate(
      "inputs:\n"
      "  roots: [a, a, [b]]\n"                       // 2: duplicate, not a folder
      "  globs: [\"/abs/*.bvh\"]\n"                  // 3
      "  formats: [fbx]\n"                           // 4
      "  clip: {fps: fast, trim_converter_frames: -1, asf_skeleton: x.amc}\n"  // 5
      "retarget: {targets: [{preset: uniform-60}]}\n");
  for (const char* key : {"inputs.roots[1]", "inputs.roots[2]", "inputs.globs[0]",
                          "inputs.formats[0]", "inputs.clip.fps",
                          "inputs.clip.trim_converter_frames", "inputs.clip.asf_skeleton"}) {
    const ConfigError* e = only_error_for(errors, key);
    ASSERT_NE(e, nullptr) << key;
    EXPECT_GT(e->line, 1) << key;
  }
}

TEST(ConfigErrors, EveryErrorIsCollectedInDocumentOrder) {
  const auto loaded = load_config_file((fixtures_dir() / "many_errors.yaml").string());
  const std::pair<const char*, int> expected[] = {
      {"inputs.clip.units", 5},
      {"retarget.targts", 7},
      {"retarget.targets[0].leg_ratio", 10},
      {"retarget.targets[1].sample.count", 11},
      {"run.threads", 13}};
  ASSERT_EQ(loaded.errors.size(), std::size(expected))
      << format_config_errors("many_errors.yaml", loaded.errors);
  for (std::size_t i = 0; i < std::size(expected); ++i) {
    EXPECT_EQ(loaded.errors[i].key_path, expected[i].first);
    EXPECT_EQ(loaded.errors[i].line, expected[i].second) << expected[i].first;
  }
  EXPECT_NE(loaded.errors[1].message.find("did you mean 'targets'?"), std::string::npos);
}

TEST(ConfigErrors, LoadConfigReturnsAConfigErrorListingKeyPaths) {
  const std::string path = (fixtures_dir() / "many_errors.yaml").string();
  auto cfg = load_config(path);
  ASSERT_FALSE(cfg.ok());
  EXPECT_EQ(cfg.error().code, core::ErrorCode::Config);
  EXPECT_EQ(cfg.error().file, path);
  EXPECT_EQ(cfg.error().line, 5);
  EXPECT_EQ(cfg.error().column, 12);
  for (const char* k : {"inputs.clip.units (5:12)", "retarget.targts", "run.threads"})
    EXPECT_NE(cfg.error().message.find(k), std::string::npos) << k << " in " << cfg.error().message;
}

TEST(ConfigErrors, FormattedErrorsReadLikeCompilerOutput) {
  const auto loaded = load_config_file((fixtures_dir() / "many_errors.yaml").string());
  const std::string text = format_config_errors("many_errors.yaml", loaded.errors);
  EXPECT_NE(text.find("many_errors.yaml:13:12: error: run.threads: "), std::string::npos) << text;
  EXPECT_NE(text.find("[config]\n"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);
}

TEST(ConfigErrors, YamlSyntaxErrorHasAPosition) {
  const auto loaded = load_config_file((fixtures_dir() / "syntax_error.yaml").string());
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_EQ(loaded.errors[0].key_path, "");
  EXPECT_GT(loaded.errors[0].line, 1);
  EXPECT_NE(loaded.errors[0].message.find("YAML syntax"), std::string::npos);
}

TEST(ConfigErrors, EmptyOrMultiDocumentOrNonMappingConfigsAreErrors) {
  EXPECT_EQ(validate("").size(), 1u);
  EXPECT_EQ(validate("# only a comment\n").size(), 1u);
  const auto multi = validate(std::string(kHead) + "---\nrun: {threads: 1}\n");
  ASSERT_EQ(multi.size(), 1u) << dump(multi);
  EXPECT_EQ(multi[0].line, 7);
  const auto list = validate("- a\n- b\n");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].line, 1);
  const auto version = validate(std::string(kHead) + "version: 2\n");
  EXPECT_NE(only_error_for(version, "version"), nullptr);
}

TEST(ConfigErrors, UnreadableFileIsAnError) {
  const auto loaded = load_config_file((fixtures_dir() / "does_not_exist.yaml").string());
  ASSERT_EQ(loaded.errors.size(), 1u);
  auto cfg = load_config((fixtures_dir() / "does_not_exist.yaml").string());
  ASSERT_FALSE(cfg.ok());
  EXPECT_EQ(cfg.error().code, core::ErrorCode::Config);
}

TEST(ConfigErrors, GarbageInputNeverThrows) {
  // Every prefix of a valid config, and some hostile text, must end in errors or a config.
  const std::string text = read_text(configs_dir() / "demo.yaml");
  for (std::size_t n = 0; n < text.size(); n += 7) {
    RunConfig cfg;
    EXPECT_NO_THROW((void)validate_config_text(text.substr(0, n), "demo.yaml", &cfg));
  }
  for (const char* hostile : {"{{{{", "a: &x [*x]", "? [a, b]\n: c\n", "inputs: !!binary AAAA",
                              "\t\tinputs:", "retarget: {targets: [[[]]]}"}) {
    EXPECT_NO_THROW((void)validate(hostile)) << hostile;
    EXPECT_FALSE(validate(hostile).empty()) << hostile;
  }
}

TEST(CheckPaths, ReportsMissingRootsAndTargetFilesWithTheirLines) {
  RunConfig cfg;
  const auto errors = validate_config_text(
      "inputs:\n"
      "  roots: [no-such-folder]\n"
      "retarget:\n"
      "  targets:\n"
      "    - preset: uniform-60\n"
      "    - file: missing.bvh\n",
      (fixtures_dir() / "virtual.yaml").string(), &cfg);
  ASSERT_TRUE(errors.empty()) << dump(errors);
  const auto problems = check_paths(cfg);
  const ConfigError* root = only_error_for(problems, "inputs.roots[0]");
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(root->line, 2);
  const ConfigError* file = only_error_for(problems, "retarget.targets[1].file");
  ASSERT_NE(file, nullptr);
  EXPECT_EQ(file->line, 6);

  apply_cli_overrides(cfg, {fixtures_dir().string()}, "", std::nullopt);
  const auto after = check_paths(cfg);
  ASSERT_EQ(after.size(), 1u) << dump(after);  // only the target file is still missing
  EXPECT_EQ(after[0].key_path, "retarget.targets[1].file");

  RunConfig no_roots;
  ASSERT_TRUE(validate("retarget: {targets: [{preset: uniform-60}]}\n", &no_roots).empty());
  EXPECT_NE(only_error_for(check_paths(no_roots), "inputs.roots"), nullptr);
}

}  // namespace
}  // namespace footfall::pipeline

namespace footfall::pipeline {
namespace {

TEST(GlobMatch, IgnoresAsciiCaseForGlobsAndFileOverridesAlike) {
  EXPECT_TRUE(glob_match("**/*.bvh", "Walks/WALK.BVH"));
  EXPECT_TRUE(glob_match("**/75_*.BVH", "cmu/75_16.bvh"));
  EXPECT_FALSE(glob_match("**/*.bvh", "walk.amc"));
  RunConfig cfg;
  const auto errors = validate_config_text(
      "inputs:\n  roots: [.]\n  files:\n    - {match: \"**/walk*.bvh\", fps: 60}\n"
      "retarget:\n  targets: [{preset: identity}]\n",
      "", &cfg);
  ASSERT_TRUE(errors.empty());
  EXPECT_EQ(resolve_clip_settings(cfg.inputs, 0, "a/WALK_01.BVH").fps, 60.0);
}

}  // namespace
}  // namespace footfall::pipeline

namespace footfall::pipeline {
namespace {

TEST(HumanMl3dConfig, ACustomJointMapWithAMidpointReadsAndWritesBack) {
  std::string map = "{";
  for (std::size_t i = 0; i < core::kHumanMl3dJoints; ++i) {
    map += (i ? ", " : "") + std::string(core::kHumanMl3dJointNames[i]) + ": " +
           (i == 6 ? std::string("[Spine, Chest]") : "J" + std::to_string(i));
  }
  map += "}";
  RunConfig cfg;
  const auto errors = validate(std::string(kHead) + "outputs:\n  artefacts: [humanml3d]\n  humanml3d:\n    joint_map: " +
                                   map + "\n    split_seed: 9\n    test_fraction: 0.5\n",
                               &cfg);
  ASSERT_TRUE(errors.empty()) << dump(errors);
  ASSERT_TRUE(cfg.outputs.humanml3d.joint_map.has_value());
  EXPECT_EQ((*cfg.outputs.humanml3d.joint_map)[6], (core::HumanMl3dJointPoint{"Spine", "Chest"}));
  EXPECT_EQ((*cfg.outputs.humanml3d.joint_map)[21], (core::HumanMl3dJointPoint{"J21", ""}));
  EXPECT_EQ(cfg.outputs.humanml3d.split_seed, 9u);
  RunConfig back;
  ASSERT_TRUE(validate(to_yaml(cfg), &back).empty()) << to_yaml(cfg);
  EXPECT_EQ(back.outputs, cfg.outputs);
}

TEST(HumanMl3dConfig, StaysOutOfTheCanonicalYamlAndFingerprintUntilUsed) {
  RunConfig plain, listed;
  ASSERT_TRUE(validate(kHead, &plain).empty());
  ASSERT_TRUE(validate(std::string(kHead) + "outputs:\n  artefacts: [humanml3d]\n", &listed).empty());
  EXPECT_EQ(to_yaml(plain).find("humanml3d"), std::string::npos);
  EXPECT_NE(section_text(listed, "outputs").find("  humanml3d:\n    joint_map: auto\n"), std::string::npos)
      << to_yaml(listed);
  RunConfig seeded = plain;
  seeded.outputs.humanml3d.split_seed = 3;  // a setting that shapes the split changes the fingerprint
  EXPECT_NE(config_fingerprint(seeded), config_fingerprint(plain));
}

TEST(HumanMl3dConfig, ErrorsNameTheKey) {
  const std::string head = std::string(kHead) + "outputs:\n  humanml3d:\n";
  const auto unknown = validate(head + "    joint_map: cmu-bvx\n");
  const ConfigError* e = only_error_for(unknown, "outputs.humanml3d.joint_map");
  ASSERT_NE(e, nullptr);
  EXPECT_NE(e->message.find("did you mean 'cmu-bvh'"), std::string::npos) << e->message;
  EXPECT_EQ(e->line, 8);
  EXPECT_NE(only_error_for(validate(head + "    joint_map: {pelvis: Hips}\n"), "outputs.humanml3d.joint_map"), nullptr);
  EXPECT_NE(only_error_for(validate(head + "    proportions: uniform\n"), "outputs.humanml3d.skeleton"), nullptr);
  EXPECT_NE(only_error_for(validate(head + "    skeleton: body.bvh\n"), "outputs.humanml3d.skeleton"), nullptr);
  EXPECT_NE(only_error_for(validate(head + "    proportions: uniform\n    skeleton: body.txt\n"),
                           "outputs.humanml3d.skeleton"),
            nullptr);
  EXPECT_NE(only_error_for(validate(head + "    val_fraction: 0.6\n    test_fraction: 0.5\n"),
                           "outputs.humanml3d.test_fraction"),
            nullptr);
}

}  // namespace
}  // namespace footfall::pipeline
