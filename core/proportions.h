// Target body proportions: which target skeletons a clip is retargeted to.
//
// A BodyProportions names, per body segment, a length factor or an absolute length.
// apply_proportions() turns a source skeleton into a target of the same topology whose
// bone offsets keep their directions and change their lengths. Presets name a few useful
// bodies; sample_proportions() draws seeded random bodies for augmentation.
//
// Segments and their bones (a bone is the offset of the joint it ends at):
//   Thigh hip->knee; Shin knee->ankle; Foot every bone below the ankle that is not below
//   the toe (ankle->toe, or ankle->end site without a toe); Toe every bone below the toe
//   (toe->toe tip); PelvisWidth the bones from the pelvis (the joint where the two legs
//   branch) to each hip; Spine the bones from the pelvis up to and including the first
//   joint named *neck* (case-insensitive); NeckHead every bone below that neck joint;
//   UpperArm upper arm->forearm joint; Forearm forearm->hand joint; Hand every bone below
//   the hand joint. Arms are found by name, case-insensitive: forearm joints LeftForeArm
//   (CMU BVH), lradius (ASF), lForeArm (Daz), LeftElbow (3dsMax), LowerArm_L (Bandai),
//   LeftLowerArm, and hand joints LeftHand, lwrist, lHand, LeftWrist, Hand_L (right side
//   alike); the upper arm is the forearm joint's parent. Every other bone (clavicles, the
//   root's own offset, props) belongs to Uniform.
// Sided segments (legs, pelvis width, arms) are resolved per side.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/schema.h"
#include "core/leg_chain.h"
#include "core/skeleton.h"

namespace footfall::core {

enum class Segment { Thigh, Shin, Foot, Toe, PelvisWidth, Spine, NeckHead, UpperArm, Forearm, Hand, Uniform };
constexpr int kSegmentCount = 11;

// The names configs and specs use, in enum order.
inline constexpr std::array<std::string_view, kSegmentCount> kSegmentNames = {
    "thigh", "shin", "foot", "toe", "pelvis_width", "spine", "neck_head", "upper_arm", "forearm", "hand", "uniform"};
std::string_view segment_name(Segment segment);
// Parses those names; false on anything else.
bool parse_segment(std::string_view name, Segment* out);
// Whether a segment has a left and a right instance.
bool is_sided(Segment segment);

struct BodyProportions {
  std::string name;  // for reports, e.g. the preset name or "sample-<seed>-<index>"
  // Per segment (index = static_cast<int>(Segment)); all optional.
  //  length_m      absolute total length of the segment in metres (all its bones scaled
  //                by one factor; per side for sided segments). Wins over a factor.
  //  factor        length factor (1 = unchanged).
  //  right_factor  factor for the right side of a sided segment; unset = `factor`.
  // A segment with neither takes the Uniform factor (default 1).
  std::array<std::optional<double>, kSegmentCount> length_m;
  std::array<std::optional<double>, kSegmentCount> factor;
  std::array<std::optional<double>, kSegmentCount> right_factor;
  // When true, the Uniform factor is the target's mean leg length (thigh + shin, after
  // their own factors or lengths) over the source's: "every other bone scaled by the
  // leg-length ratio" (spec: uniform=leg-ratio). Thigh and shin without a value then keep
  // factor 1.
  bool uniform_from_leg_ratio = false;

  BodyProportions& set_factor(Segment s, double f) { factor[static_cast<size_t>(s)] = f; return *this; }
  BodyProportions& set_length_m(Segment s, double m) { length_m[static_cast<size_t>(s)] = m; return *this; }
  bool operator==(const BodyProportions&) const = default;
};

// Segment and side of the bone that ends at each joint (index = joint). Side: 0 left,
// 1 right, -1 unsided. Joint 0 (no bone) is Uniform.
struct BoneSegment {
  Segment segment = Segment::Uniform;
  int side = -1;
};
std::vector<BoneSegment> segment_bones(const Skeleton& skeleton, const LegChains& legs);

// Total rest length (sum of |offset|) of a segment's bones on one side (side ignored for
// unsided segments), in skeleton units.
double segment_length_m(const Skeleton& skeleton, const std::vector<BoneSegment>& bones, Segment segment,
                        int side);

// The target skeleton: source with each bone's offset scaled so its segment gets the
// factor or length. Offset directions are kept.
// Errors: LegNotFound when a leg lacks hip, knee or ankle; InvalidArgument for a factor or
// length that is not a finite positive number, or an absolute length asked of a segment
// whose source length is zero.
Result<Skeleton> apply_proportions(const Skeleton& source, const LegChains& legs, const BodyProportions& proportions);

// ---------------------------------------------------------------------------------------
// The target-spec language: one meaning on the command line, in configs and in Python
// (docs/method.md, "Target bodies").
//
// A spec is a preset name or a comma-separated list SEGMENT=VALUE:
//   SEGMENT  a segment_name() ('-' may stand for '_'), case-insensitive;
//   VALUE    a factor of the SOURCE's segment length ("0.6"), or a length in metres with an
//            "m" suffix ("0.195m"). uniform takes a factor, or "leg-ratio": the target's
//            mean leg length (thigh + shin) over the source's.
// A segment's value is its own: `thigh=0.5,uniform=0.6` makes the thigh half the
// source's thigh, not 0.5 x 0.6. Segments not given take the uniform factor (default 1).
// A config's `segments:` mapping is the same list: `{thigh: 0.5, uniform: 0.6}` (a value
// may also be `0.195m`, `{factor: F}` or `{length_m: L}`).
inline constexpr double kMaxSegmentFactor = 10.0;   // factors lie in (0, 10]
inline constexpr double kMaxSegmentLength_m = 5.0;  // lengths lie in (0, 5] metres

// One segment's value as typed.
struct SegmentValue {
  enum class Kind { Factor, LengthM, LegRatio };
  Kind kind = Kind::Factor;
  double value = 1.0;  // factor or metres; unused for LegRatio
};

// Parses "0.6", "0.195m" or (uniform only) "leg-ratio". Errors (InvalidArgument, no file):
// not a number, not finite, out of range, a length or leg-ratio where it does not apply.
Result<SegmentValue> parse_segment_value(Segment segment, std::string_view text);
// Checks v's range for segment and sets it on p (a factor, a length or, for Uniform,
// uniform_from_leg_ratio). Errors as parse_segment_value.
Status set_segment_value(Segment segment, const SegmentValue& v, BodyProportions* p);

// A preset name or a SEGMENT=VALUE list (above); name = the spec text as given (trimmed).
// Errors (InvalidArgument, no file): unknown preset or segment, a missing '=', a bad
// value, a segment given twice, an empty spec.
Result<BodyProportions> parse_proportion_spec(std::string_view spec);

// The canonical spec of p in the language above (segments in enum order, shortest
// round-trip numbers): parse_proportion_spec(format_proportion_spec(p)) gives p's values
// back. right_factor values are written as "<segment>.right=F". "uniform=1" for identity.
std::string format_proportion_spec(const BodyProportions& p);

// Presets: named specs of the same language, so a preset is exactly its spec.
struct ProportionPreset {
  std::string_view name;
  std::string_view spec;
  std::string_view description;
};
//   identity      every bone unchanged
//   paper-table1  thigh 0.195 m, shin 0.341 m (the paper's Table 1 target); every other
//                 bone by the leg-length ratio (0.536 m / source leg length)
//   uniform-60 / uniform-80 / uniform-120   every bone at 60 / 80 / 120 % (the paper's
//                 Fig. 2: same proportions)
//   long-legs     thigh and shin x 1.15, the rest unchanged
//   short-legs    thigh and shin x 0.85, the rest unchanged
//   long-shins    thigh x 0.9, shin x 1.15: the thigh:shin ratio changes
//   child         a rough 7-year-old from an adult: uniform 0.70, thigh and shin 0.62,
//                 pelvis width 0.65, neck and head 0.85
std::span<const ProportionPreset> proportion_presets();
// The preset's proportions (name = the preset's name). InvalidArgument for other names,
// listing the known ones.
Result<BodyProportions> proportion_preset(std::string_view name);
// "identity, paper-table1, ..." (messages, --help).
std::string proportion_preset_list();

// Seeded random bodies for augmentation.
// For each target: a body size s = 1 + sigma[Uniform] * z0, and per segment
// factor = s * (1 + sigma[seg] * z) (right side with its own z when !symmetric); the
// Uniform factor is s. Each z is a standard normal approximated by the Irwin-Hall sum of
// 12 uniforms minus 6 (mean 0, variance 1), truncated to |z| <= truncate_sigmas by
// rejection. So every factor lies within
//   [(1 - k sigma[Uniform]) (1 - k sigma[seg]), (1 + k sigma[Uniform]) (1 + k sigma[seg])]
// with k = truncate_sigmas, and thigh and shin factors also lie within
// [min_leg_factor, max_leg_factor] (a target is redrawn, up to 64 times, then clamped),
// which bounds the leg-length ratio to the same interval for any source.
struct SamplingSpec {
  // Relative standard deviation per segment; Uniform is the overall body size.
  std::array<double, kSegmentCount> sigma{0.06, 0.06, 0.05, 0.05, 0.06, 0.06, 0.04, 0.05, 0.05, 0.04, 0.08};
  double truncate_sigmas = 2.0;
  bool symmetric = true;  // left and right share each factor
  double min_leg_factor = 0.7;
  double max_leg_factor = 1.3;
};

// InvalidArgument unless every sigma is finite and >= 0, truncate_sigmas is finite and > 0,
// k * sigma < 1 for every segment (factors stay positive), 0 < min_leg_factor <=
// max_leg_factor, finite.
Status validate_sampling_spec(const SamplingSpec& spec);

// count targets from seed. Target i depends only on (seed, i), not on count, and is the
// same on every platform: values come from std::mt19937_64 raw outputs (seeded with
// SplitMix64 of seed and i) through IEEE-754 adds, multiplies and divides only.
// Returns an empty vector when count <= 0 or the spec is invalid (validate it first).
std::vector<BodyProportions> sample_proportions(std::uint64_t seed, int count, const SamplingSpec& spec);

// The sample spec of configs and Python (`sample: {count, seed, ...}`): `count` bodies
// from `seed`. The body size s lies in [uniform_min, uniform_max] (a truncated normal about
// c = (uniform_min + uniform_max) / 2 with sigma (uniform_max - uniform_min) / (4 c),
// |z| <= 2); every other segment's factor is s * (1 + segment_sigma z) (segment_sigma
// capped at 0.49 so factors stay positive), and thigh and shin factors are kept within
// [uniform_min * segment_min, uniform_max * segment_max]. symmetric: left and right share
// one draw. Body i depends only on (seed, i).
struct SampleSpec {
  int count = 0;  // 1 .. kMaxSampleCount
  std::uint64_t seed = 0;
  double uniform_min = 0.8;
  double uniform_max = 1.2;
  double segment_sigma = 0.05;
  double segment_min = 0.8;
  double segment_max = 1.2;
  bool symmetric = true;

  bool operator==(const SampleSpec&) const = default;
};
inline constexpr int kMaxSampleCount = 100000;
inline constexpr NumberField<SampleSpec> kSampleSpecNumbers[] = {
    {"uniform_min", &SampleSpec::uniform_min, 0.0, 10.0, true},
    {"uniform_max", &SampleSpec::uniform_max, 0.0, 10.0, true},
    {"segment_sigma", &SampleSpec::segment_sigma, 0.0, 1.0},
    {"segment_min", &SampleSpec::segment_min, 0.0, 1.0, true},
    {"segment_max", &SampleSpec::segment_max, 1.0, 10.0},
};
// InvalidArgument naming the field: count out of range, a number out of its range,
// uniform_max < uniform_min.
Status validate_sample_spec(const SampleSpec& spec);
// The spec's bodies, named "<name>-<i>" (i from 0). Errors: validate_sample_spec's.
Result<std::vector<BodyProportions>> sample_bodies(const SampleSpec& spec, std::string_view name);

// The proportions that turn `source` into `target` (same body plan, possibly another
// naming: segments are found on each skeleton with its own legs): per segment the ratio
// of target to source segment length (right_factor where the sides differ); the Uniform
// factor is the ratio of the unmatched bones' total lengths, or the leg-length ratio when
// either skeleton has none. Segments missing on either skeleton are left unset.
// Errors: LegNotFound for a leg without hip, knee or ankle; InvalidArgument for a source
// leg of zero length.
Result<BodyProportions> proportions_from_skeleton(const Skeleton& source, const LegChains& source_legs,
                                                  const Skeleton& target, const LegChains& target_legs);

}  // namespace footfall::core
