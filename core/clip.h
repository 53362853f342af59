// Clip: a validated skeleton and motion, with what is known about where it came from.
//
// build_clip() is the one gate from raw file data to trusted data: it checks counts and
// finiteness, converts Euler channels to quaternions and applies the root-translation
// convention. Code downstream of a Clip never re-checks it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/motion.h"
#include "core/raw_clip.h"
#include "core/skeleton.h"

namespace footfall::core {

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
// for NaN/inf values or offsets, FrameTime for a non-positive frame time, Hierarchy for a
// skeleton without joints or with a parent after its child.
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
