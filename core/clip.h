// Clip: a validated skeleton and motion, with what is known about where it came from.
//
// build_clip() is the one gate from raw file data to trusted data: it checks counts and
// finiteness, converts Euler channels to quaternions and applies the root-translation
// convention. Code downstream of a Clip never re-checks it.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/motion.h"
#include "core/raw_clip.h"
#include "core/skeleton.h"

namespace footfall::core {

// What a motion file may hold. Beyond these limits a number is corrupt data, not motion (a
// capture volume is tens of metres, Euler angles stay within thousands of degrees, capture
// rates within thousands of frames per second), and letting it through would turn into
// infinite statistics downstream. Every reader and build_clip check them, with one message
// (implausible_value), so every command accepts and refuses the same files:
//   * every number a file gives in its own units (OFFSET components, channel values, ASF
//     positions, lengths, directions and axes): finite and |v| <= kMaxAbsValue;
//   * every length after scaling to metres (pipeline::load_clip): |v| <= kMaxAbsValue m;
//   * the frame time: kMinFrameTimeS <= t <= kMaxFrameTimeS.
inline constexpr double kMaxAbsValue = 1e6;
inline constexpr double kMinFrameTimeS = 1.0 / kMaxAbsValue;
inline constexpr double kMaxFrameTimeS = kMaxAbsValue;

// True when v is finite and |v| <= kMaxAbsValue (false for NaN).
inline bool plausible_value(double v) { return std::abs(v) <= kMaxAbsValue; }
inline bool plausible_frame_time(double t) { return t >= kMinFrameTimeS && t <= kMaxFrameTimeS; }

// The error for a value plausible_value refuses: NonFinite for NaN or infinity, ValueRange
// beyond the limit. what names the value ("frame 7, Hips Xposition"), text is the number
// as the file writes it ("" = print value).
Error implausible_value(double value, std::string file, int line, int column, std::string_view what,
                        std::string_view text = {});

// "Hips Xposition": the joint and channel of a column of RawClip::values ("column N" when
// out of range).
std::string channel_label(const std::vector<RawJoint>& joints, int column);

// How translation channels combine with a joint's OFFSET. Files disagree: most add the
// channels to the OFFSET, some (Bandai Namco) write the full translation in the channels.
enum class TranslationConvention { Auto, AddToOffset, ReplaceOffset };
// Spellings (configs, inspect): auto | add | replace.
inline constexpr EnumName<TranslationConvention> kTranslationConventionNames[] = {
    {TranslationConvention::Auto, "auto"},
    {TranslationConvention::AddToOffset, "add"},
    {TranslationConvention::ReplaceOffset, "replace"}};

struct ClipInfo {
  std::string source_path;
  std::string skeleton_path;
  SourceFormat format = SourceFormat::Bvh;
  std::int64_t declared_frames = 0;
  double declared_frame_time_s = 0.0;
  TranslationConvention translation_convention = TranslationConvention::AddToOffset;
  // Filled by normalise(): metres per source length unit, and the source's up axis.
  double unit_m = 1.0;
  UpAxis up_axis = UpAxis::Y;
  bool normalised = false;
  // Filled by trimming: frames removed from the start as converter frames (not motion).
  int trimmed_leading_frames = 0;
};

struct Clip {
  Skeleton skeleton;
  Motion motion;
  ClipInfo info;
};

struct BuildOptions {
  TranslationConvention translation_convention = TranslationConvention::Auto;
  std::optional<double> frame_time_s;   // overrides the file's frame time
};

// Validates raw and builds a Clip in file units (normalise() converts to metres, Y-up).
// Errors: FrameCount when the value count does not match the declared frames, NonFinite
// for NaN/inf values or offsets and ValueRange for values or offsets beyond kMaxAbsValue
// (the readers refuse both at the number first; this is the gate for any other RawClip),
// FrameTime for a frame time (the file's or options.frame_time_s) outside
// [kMinFrameTimeS, kMaxFrameTimeS], Hierarchy for a skeleton without joints or with a
// parent after its child. A clip with no frames is valid here (a skeleton-only file);
// pipeline::load_clip refuses it for motion.
Result<Clip> build_clip(const RawClip& raw, const BuildOptions& options = {});

// Decides AddToOffset vs ReplaceOffset for a raw clip (see TranslationConvention): when
// the translation channels of joints with a non-zero OFFSET sit at that OFFSET throughout,
// the file writes full translations.
TranslationConvention detect_translation_convention(const RawClip& raw);

// The inverse of build_clip for BVH-style output: per-frame channel values (frames x
// skeleton.num_channels(), angles in degrees) that reproduce motion on skeleton. Euler
// angles follow each joint's rotation order and stay continuous from frame to frame.
// Translation channels are written as offset-relative (AddToOffset).
std::vector<double> motion_to_channels(const Skeleton& skeleton, const Motion& motion);

}  // namespace footfall::core
