// Normalisation of a clip to metres and Y-up.
//
// A clip is built in file units with the file's up axis. normalise() scales it to metres and
// rotates it so +Y is up, choosing each of the two from, in priority order: an explicit
// option, what the file states (RawClip::stated_unit_m / stated_up, e.g. ASF
// ":units length 0.45" -> 0.0254/0.45 m per unit), and detection from the skeleton and
// motion. See docs/conventions.md for the traps (the 1/128-scaled Daz file needs an
// override).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/clip.h"
#include "core/error.h"
#include "core/leg_chain.h"
#include "core/raw_clip.h"

namespace footfall::core {

// Where a normalisation value came from.
enum class ValueSource { Option, File, Detected };
std::string_view value_source_name(ValueSource source);  // "option", "file", "detected"

struct NormaliseOptions {
  std::optional<double> unit_m;    // metres per file length unit; must be finite and > 0
  std::optional<UpAxis> up_axis;   // the file's up axis
};

// Typical adult leg (hip to ankle, thigh + shin) and the range detection calls plausible.
constexpr double kTypicalLegLengthM = 0.85;
constexpr double kPlausibleLegMinM = 0.5;
constexpr double kPlausibleLegMaxM = 1.1;

// Candidate units for detection, metres per unit.
constexpr double kCmuUnitM = 0.0254 / 0.45;  // CMU ASF "length 0.45": 1 unit = 1/0.45 inch

// Named length units (configs `units:`, --units): metres per unit.
struct NamedUnit {
  std::string_view name;
  double metres;
};
inline constexpr NamedUnit kNamedUnits[] = {{"m", 1.0},       {"cm", 0.01},     {"mm", 0.001},
                                            {"inch", 0.0254}, {"ft", 0.3048},   {"cmu", kCmuUnitM}};
// Metres per unit of a name above, nullopt for other names.
constexpr std::optional<double> named_unit_m(std::string_view name) {
  for (const NamedUnit& u : kNamedUnits)
    if (u.name == name) return u.metres;
  return std::nullopt;
}

struct UnitGuess {
  double unit_m = 1.0;        // metres per file unit
  std::string unit_name;      // "m", "cm", "mm", "inch", "cmu", "ft", or "stated"/"option"
  ValueSource source = ValueSource::Detected;
  double leg_length_units = 0.0;  // mean thigh + shin in file units (the detection input)
  bool plausible = true;      // leg_length_units * unit_m within the plausible range
};

// Detects the unit from the mean rest leg length (thigh + shin from OFFSET norms, so any rest
// pose works): of the candidates m, cm, mm, inch, cmu (0.0254/0.45 m) and ft, picks the one
// that puts the leg closest to kTypicalLegLengthM on a log scale. plausible = false when even
// the best is outside [kPlausibleLegMinM, kPlausibleLegMaxM] (a child, a giant, or a wrongly
// scaled file: override the unit). Expected: CMU BVH/3dsMax (leg ~14.5) -> cmu; Bandai and
// Daz (~80 cm) -> cm; the 1/128-scaled Daz (0.64) -> m, which is wrong (its true unit is
// 1.28 m): it needs an override.
UnitGuess detect_unit(const Skeleton& skeleton, const LegChains& legs);

// Resolves the unit by priority: option, then stated, then detect_unit(). An option or
// stated value that is not finite and > 0 -> ErrorCode::InvalidArgument.
Result<UnitGuess> resolve_unit(const Skeleton& skeleton, const LegChains& legs,
                               const NormaliseOptions& options, std::optional<double> stated_unit_m);

struct UpAxisGuess {
  UpAxis axis = UpAxis::Y;
  ValueSource source = ValueSource::Detected;
  // Mean over frames of the unit "up" vector's component on the chosen axis, in [0, 1]:
  // 1 = the body stood straight along it in every frame. 0 when not detected.
  double agreement = 0.0;
};

// Detects the up axis from the animated poses (forward kinematics of every frame, not the
// rest pose: Bandai rest offsets run along local X). Per frame, the "up" vector is the hip
// midpoint minus the ankle midpoint, normalised; the mean over frames decides the axis and
// sign with the largest component. A clip with no frames, or whose up vectors cancel out,
// returns Y with agreement 0.
UpAxisGuess detect_up_axis(const Clip& clip, const LegChains& legs);

// The fixed rotation taking the given up axis to +Y (identity for Y). Z -> +Y is a rotation
// of -90 degrees about X (x, y, z) -> (x, z, -y), the usual Z-up to Y-up conversion; -Z uses
// +90 degrees about X; -Y 180 degrees about X; X +90 degrees about Z; -X -90 degrees about Z.
Eigen::Quaterniond up_axis_to_y(UpAxis up);
std::string_view up_axis_name(UpAxis up);  // "Y", "Z", "-Y", "-Z", "X", "-X"

struct NormaliseReport {
  UnitGuess unit;
  UpAxisGuess up;
};

// Converts clip (in file units, file up axis) to metres and Y-up, in place:
//   offsets, translations (and so every FK position) scale by unit_m; then with R =
//   up_axis_to_y(up): offsets and translations become R * v, every joint's local rotation
//   and ASF axis_rotation become R * q * R^-1. Forward kinematics afterwards gives
//   positions R * unit_m * (positions before), global rotations R * G * R^-1.
// Fills clip.info.unit_m, up_axis and normalised. Errors (clip left unchanged):
// InvalidArgument when the clip is already normalised or an option/stated unit is not
// finite and > 0. Detection never fails; check report.unit.plausible.
Result<NormaliseReport> normalise(Clip& clip, const LegChains& legs, const NormaliseOptions& options,
                                  std::optional<double> stated_unit_m = std::nullopt,
                                  std::optional<UpAxis> stated_up = std::nullopt);

// The same conversion with both values given (no detection); unit_m > 0 (asserted).
void apply_normalisation(Clip& clip, double unit_m, UpAxis up);

}  // namespace footfall::core
