// The run configuration of `footfall run`: what to read, how to retarget, what to write.
//
// RunConfig is plain data with its defaults in code (the member initialisers below).
// configs/reference.yaml documents every key with its default, and a test keeps the two
// equal. A YAML config is validated as a whole before any work starts:
// validate_config_text() collects every problem, each naming its key path in the form
// `retarget.targets[2].segments.thigh` and the 1-based line and column in the YAML text.
//
// Paths. Every relative path in a config file (input roots, target skeleton files, ASF
// skeletons, the output folder) resolves against the folder of the config file, never
// against the working directory, so `inputs.roots: [../data]` in configs/demo.yaml works
// from anywhere. After loading, every such path in RunConfig is absolute and lexically
// normal. Paths given on the command line (apply_cli_overrides) resolve against the
// working directory, as a shell user expects. Globs and file-override patterns are not
// paths: they match a file's path relative to its input root, with '/' separators.
//
// "auto" means "no opinion here": detect from the file, or inherit from a less specific
// level (see ClipSettings).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/clip.h"
#include "core/contacts.h"
#include "core/error.h"
#include "core/humanml3d_joint_map.h"
#include "core/leg_chain.h"
#include "core/proportions.h"
#include "core/raw_clip.h"
#include "core/retarget.h"
#include "core/schema.h"
#include "io/exr/exr_options.h"
#include "io/exr/motion_tensor.h"

namespace footfall::pipeline {

// ---------------------------------------------------------------------------------------
// Inputs

// Per-clip reading and normalisation settings. The same struct appears at three levels:
// inputs.clip (every clip), an input root (the clips under it) and a file override (the
// clips its pattern matches). The most specific level that is not "auto" wins, setting by
// setting; joint maps merge role by role (see resolve_clip_settings).
struct ClipSettings {
  // Metres per file length unit. nullopt = auto: the unit the file states (ASF), else a
  // guess from the skeleton's size. YAML: m, cm, mm, inch, ft, cmu (CMU ASF units:
  // 1/0.45 inch = 0.05644 m) or a positive number of metres per unit.
  std::optional<double> unit_m;
  // The file's up axis. nullopt = auto (file-stated, else detected). YAML: y z -y -z x -x.
  std::optional<core::UpAxis> up_axis;
  // Capture frame rate in frames per second, overriding the file's frame time (CMU
  // subjects 60, 75, 87, 88 say 120 but are 60). nullopt = auto (the file's header).
  std::optional<double> fps;
  // Joint-name overrides, role -> joint name. Roles: left.hip, left.knee, left.ankle,
  // left.toe, left.toe_tip and the same for right.*. Roles not given are detected by name.
  core::LegJointMap joint_map;
  // Leading converter frames (T-pose etc.) to drop. nullopt = auto (detected), else a count.
  std::optional<int> trim_converter_frames;
  // How translation channels combine with OFFSETs (YAML: auto | add | replace).
  core::TranslationConvention translation = core::TranslationConvention::Auto;
  // The ASF skeleton of AMC files (absolute after loading). Empty = auto: the .asf beside
  // the .amc named by its subject prefix (02_01.amc -> 02.asf), else the only .asf there.
  std::string asf_skeleton;

  bool operator==(const ClipSettings&) const = default;
};

// A folder to scan, with settings for every clip below it.
struct InputRoot {
  std::string path;        // absolute after loading; YAML: a string, or a mapping with `path`
  ClipSettings settings;   // "auto" everywhere = inherit inputs.clip

  bool operator==(const InputRoot&) const = default;
};

// Settings for the files whose path (relative to their root) matches a glob.
struct FileOverride {
  std::string match;      // glob: '*' and '?' within one path segment, '**' any segments
  ClipSettings settings;

  bool operator==(const FileOverride&) const = default;
};

struct InputsConfig {
  std::vector<InputRoot> roots;  // no default; `--input` replaces them
  std::vector<std::string> globs{"**/*.bvh", "**/*.amc"};
  std::vector<core::SourceFormat> formats{core::SourceFormat::Bvh, core::SourceFormat::AsfAmc};  // core::kSourceFormatNames
  ClipSettings clip;                     // settings for every clip
  std::vector<FileOverride> files;       // applied in order; later matches win

  bool operator==(const InputsConfig&) const = default;
};

// ---------------------------------------------------------------------------------------
// Normalisation

struct NormaliseConfig {
  // Resample every clip to this frame rate (frames per second). nullopt = keep each clip's
  // own rate. YAML: none | a number in (0, 1000].
  std::optional<double> resample_fps;

  bool operator==(const NormaliseConfig&) const = default;
};

// ---------------------------------------------------------------------------------------
// Retargeting

enum class TargetKind { File, Segments, Preset, Sample };

// One entry of retarget.targets: exactly one of file, segments, preset, sample.
struct TargetConfig {
  TargetKind kind = TargetKind::Preset;
  // Optional; names output files, so [A-Za-z0-9._-] only and unique. Empty = derived
  // (see target_name).
  std::string name;
  // kind File: a .bvh or .asf skeleton (absolute after loading). Its segment lengths,
  // measured with its own leg chains, are the target's.
  std::string file;
  std::optional<double> file_unit_m;      // kind File: `units` of the file (nullopt = auto)
  core::LegJointMap file_joint_map;       // kind File: `joint_map` of the file
  // kind Segments: the target-spec language of core/proportions.h (`segments:` is the
  // SEGMENT=VALUE list as a mapping; a value is the segment's own factor, not x uniform).
  core::BodyProportions segments;
  std::string preset;                     // kind Preset: one of core::proportion_presets()
  core::SampleSpec sample;                // kind Sample (core/proportions.h)

  bool operator==(const TargetConfig&) const = default;
};

struct RetargetConfig {
  std::vector<TargetConfig> targets;  // required, at least one
  std::vector<core::RetargetMethod> methods{core::RetargetMethod::LimbVector};  // core::kRetargetMethodNames
  // Step f variants to run; methods that do not match the ground (copy, root-scale) run once.
  std::vector<core::GroundMatch> ground_match{core::GroundMatch::Robust};  // core::kGroundMatchNames
  // Height of the ground plane in metres after normalisation (Y up). nullopt = auto: the
  // per-clip floor estimate (lowest foot point). YAML: a number or auto.
  std::optional<double> ground_height_m = 0.0;
  // Scale the root path horizontally about frame 0's root instead of the origin.
  bool anchor_first_frame = false;

  bool operator==(const RetargetConfig&) const = default;
};

// ---------------------------------------------------------------------------------------
// Outputs and run control

// The registered artefact writers (pipeline/artefacts.h) that are on by default, in
// registration order: the default of outputs.artefacts.
std::vector<std::string> default_artefacts();

// Where a clip's artefacts go (docs/formats.md, "Output layouts"):
//   PerClip  one file per artefact and clip with every target x method inside:
//            OUT/<id>/motion.exr and OUT/<id>/trajectory.exr hold one set of named parts
//            per target x method ("<target>/<method>/joints", ...), OUT/<id>/stats.json one
//            record each. The BVH stays a file per target x method
//            (OUT/<id>/<target>/<method>/retargeted.bvh): BVH holds one motion.
//   PerItem  one file per artefact, target and method: OUT/<id>/<target>/<method>/<file>.
enum class OutputLayout { PerClip, PerItem };
// Spellings (configs `outputs.layout`): per-clip | per-item.
inline constexpr core::EnumName<OutputLayout> kOutputLayoutNames[] = {{OutputLayout::PerClip, "per-clip"},
                                                                      {OutputLayout::PerItem, "per-item"}};

// The humanml3d artefact's settings (outputs.humanml3d; docs/python.md, "The humanml3d
// artefact").
// Proportions of the feature rows: each target's own (HumanML3D's uniform_skeleton step
// skipped), or every clip put on one skeleton as HumanML3D does.
enum class HumanMl3dProportions { Own, Uniform };
// Spellings (outputs.humanml3d.proportions): own | uniform.
inline constexpr core::EnumName<HumanMl3dProportions> kHumanMl3dProportionsNames[] = {
    {HumanMl3dProportions::Own, "own"}, {HumanMl3dProportions::Uniform, "uniform"}};

struct HumanMl3dConfig {
  // The 22 SMPL joints: "auto" (per clip, the first preset of core::kHumanMl3dJointMapPresets
  // whose joints the skeleton has) or a preset's name. A mapping in the config (SMPL joint
  // name -> joint name, or a list of two joints for their midpoint) sets joint_map instead.
  std::string joint_map_preset = "auto";
  std::optional<core::HumanMl3dJointMap> joint_map;
  HumanMl3dProportions proportions = HumanMl3dProportions::Own;  // kHumanMl3dProportionsNames
  // proportions uniform: the skeleton every clip is put on (absolute after loading; YAML
  // none = unset, the default): a .bvh
  // or .asf (its bone lengths, through the joint map), or a .npy of joints (frames x 22 x 3;
  // frame 0, as HumanML3D takes its clip 000021's).
  std::string skeleton;
  // The split by source clip: a clip goes to test with probability test_fraction, to val
  // with val_fraction, else to train, by a hash of the seed and its clip id.
  std::uint64_t split_seed = 0;
  double val_fraction = 0.05;
  double test_fraction = 0.15;

  bool operator==(const HumanMl3dConfig&) const = default;
};

struct OutputsConfig {
  std::string dir = "out";  // absolute after loading (relative to the config file's folder)
  // Artefact writers to run, by name (pipeline/artefacts.h: tensor, trajectory, bvh, stats;
  // opt-in: npz, humanml3d).
  std::vector<std::string> artefacts = default_artefacts();
  OutputLayout layout = OutputLayout::PerClip;                       // kOutputLayoutNames
  io::ExrPixelType exr_pixel_type = io::ExrPixelType::Float;         // io::kExrPixelTypeNames
  io::ExrCompression exr_compression = io::ExrCompression::Zip;      // io::kExrCompressionNames
  io::TensorLayout tensor_layout = io::TensorLayout::TimeRows;       // io::kTensorLayoutNames
  HumanMl3dConfig humanml3d;

  bool operator==(const OutputsConfig&) const = default;
};

struct RunOptions {
  int threads = 0;                 // worker threads; 0 = all hardware threads
  int max_clips_in_flight = 8;     // memory bound: clips between scan and record, >= 1
  bool fail_fast = false;          // stop at the first failed clip (exit 1)
  bool incremental = false;        // skip clips whose inputs and config hash are unchanged

  bool operator==(const RunOptions&) const = default;
};

// `limits:` what a clip may take before the run gives up on it and reports it failed
// (stage "limits"), so that a pathological clip is a failure, not a stall. 0 = no limit.
// Not part of the config fingerprint: they decide whether a clip is converted, never what
// a converted clip's outputs hold.
struct LimitsConfig {
  std::int64_t frames_per_clip = 0;  // source frames after trimming and resampling
  // Wall seconds from the start of the clip's parse. Checked before each target x method
  // and before the clip's files are written: a step already running is not interrupted.
  double seconds_per_clip = 0.0;

  bool operator==(const LimitsConfig&) const = default;
};

// Where a loaded config came from; not part of the settings.
struct SourceMark {
  int line = 0, column = 0;  // 1-based
};
struct ConfigSource {
  std::string path;                            // as given to load_config / validate_config_text
  std::string dir;                             // absolute folder relative paths resolved against
  std::map<std::string, SourceMark> key_marks;  // key path -> position of its value
};

struct RunConfig {
  int version = 1;  // YAML `version`: optional, must be 1
  InputsConfig inputs;
  NormaliseConfig normalise;
  RetargetConfig retarget;
  // `metrics:` sets the thresholds of core::kMetricThresholdFields; the others keep core's
  // defaults.
  core::MetricThresholds metrics;
  OutputsConfig outputs;
  RunOptions run;
  LimitsConfig limits;
  ConfigSource source;
};

// ---------------------------------------------------------------------------------------
// Loading and validation

struct ConfigError {
  std::string key_path;  // e.g. "retarget.targets[2].segments.thigh"; "" for the document
  int line = 0, column = 0;  // 1-based position in the YAML text; 0 = none
  std::string message;       // one sentence
};

struct LoadedConfig {
  RunConfig config;
  std::vector<ConfigError> errors;  // empty = valid
};

// Validates a whole YAML config and fills *out (when non-null) with every value that was
// valid, defaults elsewhere. path names the config in messages and fixes the folder that
// relative paths resolve against (the working directory when path is empty). Returns every
// error, in document order: YAML syntax, unknown keys (with a "did you mean" suggestion),
// duplicate keys, wrong types, out-of-range numbers, unknown enum values, missing required
// keys, and targets that are not exactly one of file, segments, preset, sample. Never throws.
std::vector<ConfigError> validate_config_text(std::string_view yaml, const std::string& path,
                                              RunConfig* out);

// Reads and validates the config file at path. Errors: a LoadedConfig with an error for an
// unreadable file (key path "", line 0) or the validation errors.
LoadedConfig load_config_file(const std::string& path);

// As load_config_file, as a Result: Error code Config, file = path, line and column of the
// first problem, and a message listing every problem as "key.path (line:col): message".
core::Result<RunConfig> load_config(const std::string& path);

// Compiler-style lines, one per error: "path:line:col: error: key.path: message [config]".
std::string format_config_errors(const std::string& path, const std::vector<ConfigError>& errors);

// Command-line overrides: a non-empty `inputs` replaces the input roots (each root keeps
// no per-root settings), a non-empty out_dir replaces outputs.dir, threads (when given,
// >= 0) replaces run.threads. Relative paths resolve against the working directory.
void apply_cli_overrides(RunConfig& config, const std::vector<std::string>& inputs,
                         const std::string& out_dir, std::optional<int> threads);

// A path given on the command line as the run records it: absolute (against the working
// directory) and lexically normal.
std::string absolute_path(const std::string& path);

// Checks what validation of the text cannot: at least one input root, every root an
// existing folder, every target file and explicit ASF skeleton an existing file. Call
// after apply_cli_overrides and before the run starts. Positions come from
// config.source.key_marks (0 for paths given on the command line).
std::vector<ConfigError> check_paths(const RunConfig& config);

// The effective settings of the clip at path_in_root (relative to its root, '/'
// separators) under inputs.roots[root_index]: inputs.clip, then the root's settings, then
// every matching file override in order; a later non-auto setting replaces an earlier one,
// joint-map roles merge. root_index must be < roots.size() (asserted).
ClipSettings resolve_clip_settings(const InputsConfig& inputs, std::size_t root_index,
                                   std::string_view path_in_root);

// Glob match of a '/'-separated relative path: '*' any run of characters within one
// segment, '?' one character other than '/', "**/" zero or more whole segments, a final
// "**" everything. Letters match ignoring ASCII case (WALK.BVH matches **/*.bvh), for
// inputs.globs and inputs.files patterns alike.
bool glob_match(std::string_view pattern, std::string_view path);

// The target's name: its `name`, else derived: the file's stem, the preset name,
// "segments-<index>", "sample-<index>" (index = position in retarget.targets).
std::string target_name(const TargetConfig& target, std::size_t index);

// The config as canonical YAML: every key in schema order with its value, paths absolute,
// "auto"/"none" where unset. validate_config_text() of the result gives back an equal
// config (the `source` aside). For logs, `footfall run --print-config`, and hashing.
std::string to_yaml(const RunConfig& config);

// 16 hex digits (FNV-1a 64 of the canonical YAML) identifying the settings that shape a
// clip's outputs: everything except input root paths, outputs.dir, run and source. For
// `run.incremental`: equal fingerprints and unchanged inputs mean the outputs would not
// change.
std::string config_fingerprint(const RunConfig& config);

// ---------------------------------------------------------------------------------------
// Schema facts (for docs, tests and `--help`)

// Every key path the loader knows, with "[]" for list entries, e.g.
// "retarget.targets[].segments.thigh". The forms of a segment value, the same for every
// segment, appear once as "retarget.targets[].segments.<segment>.factor" / ".length_m".
// Sorted.
std::vector<std::string> known_key_paths();

std::string_view to_string(TargetKind v);

}  // namespace footfall::pipeline
