#include "core/normalise.h"

#include <array>
#include <cmath>
#include <vector>

#include "core/kinematics.h"

namespace footfall::core {
namespace {

struct UnitCandidate {
  const char* name;
  double unit_m;
};
constexpr UnitCandidate kUnitCandidates[] = {
    {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"inch", 0.0254}, {"cmu", kCmuUnitM}, {"ft", 0.3048},
};

bool valid_unit(double u) { return std::isfinite(u) && u > 0.0; }

bool plausible_leg(double leg_m) { return leg_m >= kPlausibleLegMinM && leg_m <= kPlausibleLegMaxM; }

}  // namespace

std::string_view value_source_name(ValueSource source) {
  switch (source) {
    case ValueSource::Option: return "option";
    case ValueSource::File: return "file";
    case ValueSource::Detected: return "detected";
  }
  return "?";
}

std::string_view up_axis_name(UpAxis up) {
  // The display form of kUpAxisNames' spelling, upper-cased: one spelling of each axis.
  static const std::array<std::string, std::size(kUpAxisNames)> kUpper = [] {
    std::array<std::string, std::size(kUpAxisNames)> out;
    for (const EnumName<UpAxis>& e : kUpAxisNames) {
      std::string name(e.name);
      for (char& c : name) c = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
      out[static_cast<size_t>(e.value)] = std::move(name);
    }
    return out;
  }();
  const auto i = static_cast<size_t>(up);
  return i < kUpper.size() ? std::string_view(kUpper[i]) : std::string_view("?");
}

UnitGuess detect_unit(const Skeleton& skeleton, const LegChains& legs) {
  UnitGuess best;
  best.leg_length_units = mean_leg_length(skeleton, legs);
  best.source = ValueSource::Detected;
  if (!(best.leg_length_units > 0.0)) {
    // Zero-length legs: nothing to measure; metres, flagged implausible.
    best.unit_m = 1.0;
    best.unit_name = "m";
    best.plausible = false;
    return best;
  }
  double best_score = INFINITY;
  for (const UnitCandidate& c : kUnitCandidates) {
    // Log-scale distance from the typical leg: a factor of 2 too long counts like a factor
    // of 2 too short.
    const double score = std::abs(std::log(best.leg_length_units * c.unit_m / kTypicalLegLengthM));
    if (score < best_score) {
      best_score = score;
      best.unit_m = c.unit_m;
      best.unit_name = c.name;
    }
  }
  best.plausible = plausible_leg(best.leg_length_units * best.unit_m);
  return best;
}

Result<UnitGuess> resolve_unit(const Skeleton& skeleton, const LegChains& legs,
                               const NormaliseOptions& options, std::optional<double> stated_unit_m) {
  UnitGuess guess;
  guess.leg_length_units = mean_leg_length(skeleton, legs);
  if (options.unit_m) {
    if (!valid_unit(*options.unit_m)) {
      return make_error(ErrorCode::InvalidArgument, "", 0, 0, "the unit option must be a positive number of metres");
    }
    guess.unit_m = *options.unit_m;
    guess.unit_name = "option";
    guess.source = ValueSource::Option;
  } else if (stated_unit_m) {
    if (!valid_unit(*stated_unit_m)) {
      return make_error(ErrorCode::InvalidArgument, "", 0, 0, "the file states a unit that is not a positive length");
    }
    guess.unit_m = *stated_unit_m;
    guess.unit_name = "stated";
    guess.source = ValueSource::File;
  } else {
    return detect_unit(skeleton, legs);
  }
  guess.plausible = plausible_leg(guess.leg_length_units * guess.unit_m);
  return guess;
}

UpAxisGuess detect_up_axis(const Clip& clip, const LegChains& legs) {
  UpAxisGuess out;
  out.source = ValueSource::Detected;
  const int n = clip.skeleton.num_joints();
  if (clip.motion.num_frames <= 0 || n <= 0) return out;
  std::vector<Eigen::Vector3d> pos(static_cast<size_t>(n));
  std::vector<Eigen::Quaterniond> rot(static_cast<size_t>(n));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int counted = 0;
  const LegChain& l = legs.left();
  const LegChain& r = legs.right();
  for (int f = 0; f < clip.motion.num_frames; ++f) {
    forward_kinematics_frame(clip.skeleton, clip.motion, f, pos.data(), rot.data());
    const Eigen::Vector3d up = 0.5 * (pos[static_cast<size_t>(l.hip)] + pos[static_cast<size_t>(r.hip)]) -
                               0.5 * (pos[static_cast<size_t>(l.ankle)] + pos[static_cast<size_t>(r.ankle)]);
    const double len = up.norm();
    if (!(len > 0.0) || !std::isfinite(len)) continue;
    sum += up / len;
    ++counted;
  }
  if (counted == 0) return out;
  const Eigen::Vector3d mean = sum / counted;
  int axis = 0;
  mean.cwiseAbs().maxCoeff(&axis);
  const bool negative = mean[axis] < 0.0;
  out.agreement = std::abs(mean[axis]);
  if (!(out.agreement > 1e-9)) {
    out.agreement = 0.0;
    return out;
  }
  constexpr std::array<UpAxis, 3> kPositive = {UpAxis::X, UpAxis::Y, UpAxis::Z};
  constexpr std::array<UpAxis, 3> kNegative = {UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ};
  out.axis = negative ? kNegative[static_cast<size_t>(axis)] : kPositive[static_cast<size_t>(axis)];
  return out;
}

Eigen::Quaterniond up_axis_to_y(UpAxis up) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  switch (up) {
    case UpAxis::Y: return Eigen::Quaterniond::Identity();
    case UpAxis::Z: return Eigen::Quaterniond(AngleAxisd(-kPi / 2, Vector3d::UnitX()));
    case UpAxis::NegZ: return Eigen::Quaterniond(AngleAxisd(kPi / 2, Vector3d::UnitX()));
    case UpAxis::NegY: return Eigen::Quaterniond(AngleAxisd(kPi, Vector3d::UnitX()));
    case UpAxis::X: return Eigen::Quaterniond(AngleAxisd(kPi / 2, Vector3d::UnitZ()));
    case UpAxis::NegX: return Eigen::Quaterniond(AngleAxisd(-kPi / 2, Vector3d::UnitZ()));
  }
  return Eigen::Quaterniond::Identity();
}

void apply_normalisation(Clip& clip, double unit_m, UpAxis up) {
  assert(valid_unit(unit_m));
  const Eigen::Quaterniond r = up_axis_to_y(up);
  const Eigen::Quaterniond r_inv = r.conjugate();
  const bool rotate = up != UpAxis::Y;
  for (Joint& j : clip.skeleton.joints) {
    j.offset = unit_m * j.offset;
    if (rotate) {
      j.offset = r * j.offset;
      j.axis_rotation = (r * j.axis_rotation * r_inv).normalized();
    }
  }
  for (Eigen::Vector3d& t : clip.motion.translations) {
    t = unit_m * t;
    if (rotate) t = r * t;
  }
  if (rotate) {
    // Conjugating every local rotation keeps FK consistent: by induction from the root,
    // G' = R G R^-1 and P' = R P (P'_c = R P_p + R G_p R^-1 R t_c = R (P_p + G_p t_c)).
    for (Eigen::Quaterniond& q : clip.motion.rotations) q = (r * q * r_inv).normalized();
  }
  clip.info.unit_m = unit_m;
  clip.info.up_axis = up;
  clip.info.normalised = true;
}

Result<NormaliseReport> normalise(Clip& clip, const LegChains& legs, const NormaliseOptions& options,
                                  std::optional<double> stated_unit_m, std::optional<UpAxis> stated_up) {
  if (clip.info.normalised) {
    return make_error(ErrorCode::InvalidArgument, clip.info.source_path, 0, 0, "the clip is already normalised");
  }
  Result<UnitGuess> unit = resolve_unit(clip.skeleton, legs, options, stated_unit_m);
  if (!unit) {
    Error e = unit.error();
    e.file = clip.info.source_path;
    return e;
  }
  NormaliseReport report;
  report.unit = *unit;
  if (options.up_axis) {
    report.up.axis = *options.up_axis;
    report.up.source = ValueSource::Option;
  } else if (stated_up) {
    report.up.axis = *stated_up;
    report.up.source = ValueSource::File;
  } else {
    report.up = detect_up_axis(clip, legs);
  }
  apply_normalisation(clip, report.unit.unit_m, report.up.axis);
  return report;
}

}  // namespace footfall::core
