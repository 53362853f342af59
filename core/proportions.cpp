#include "core/proportions.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <span>

#include "core/ascii.h"

namespace footfall::core {
namespace {

constexpr std::array<std::string_view, kSegmentCount> kSegmentNames = {
    "thigh", "shin", "foot", "toe", "pelvis_width", "spine", "neck_head", "upper_arm", "forearm", "hand", "uniform"};

size_t idx(Segment s) { return static_cast<size_t>(s); }

bool below_or_self(const Skeleton& s, int ancestor, int j) {
  for (int k = j; k >= 0; k = s.joints[static_cast<size_t>(k)].parent) {
    if (k == ancestor) return true;
  }
  return false;
}

bool legs_valid(const Skeleton& s, const LegChains& legs) {
  for (const LegChain& leg : legs.legs) {
    for (int j : {leg.hip, leg.knee, leg.ankle}) {
      if (j < 0 || j >= s.num_joints()) return false;
    }
    if (leg.toe >= s.num_joints() || leg.toe_tip >= s.num_joints()) return false;
  }
  return true;
}

int find_any(const Skeleton& s, std::span<const std::string_view> names, int below = -1) {
  for (std::string_view n : names) {
    const int j = s.find_case_insensitive(n);
    if (j >= 0 && (below < 0 || below_or_self(s, below, j))) return j;
  }
  return -1;
}

bool name_has_neck(const std::string& name) {
  return ascii_lowercase(name).find("neck") != std::string::npos;
}

int lowest_common_ancestor(const Skeleton& s, int a, int b) {
  for (int k = a; k >= 0; k = s.joints[static_cast<size_t>(k)].parent) {
    if (below_or_self(s, k, b)) return k;
  }
  return 0;
}

bool positive_finite(const std::optional<double>& v) { return !v || (std::isfinite(*v) && *v > 0.0); }

// ---- deterministic random numbers (see sample_proportions) ----
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// Irwin-Hall approximation of a standard normal, truncated to |z| <= k by rejection.
double truncated_normal(std::mt19937_64& g, double k) {
  for (;;) {
    double sum = 0.0;
    for (int i = 0; i < 12; ++i) sum += uniform01(g);
    const double z = sum - 6.0;
    if (std::abs(z) <= k) return z;
  }
}

}  // namespace

std::string_view segment_name(Segment segment) { return kSegmentNames[idx(segment)]; }

bool parse_segment(std::string_view name, Segment* out) {
  for (size_t i = 0; i < kSegmentNames.size(); ++i) {
    if (kSegmentNames[i] == name) {
      *out = static_cast<Segment>(i);
      return true;
    }
  }
  return false;
}

bool is_sided(Segment s) {
  return s == Segment::Thigh || s == Segment::Shin || s == Segment::Foot || s == Segment::Toe ||
         s == Segment::PelvisWidth || s == Segment::UpperArm || s == Segment::Forearm || s == Segment::Hand;
}

std::vector<BoneSegment> segment_bones(const Skeleton& s, const LegChains& legs) {
  const int n = s.num_joints();
  std::vector<BoneSegment> out(static_cast<size_t>(n));
  std::vector<char> done(static_cast<size_t>(n), 0);
  auto set = [&](int j, Segment seg, int side) {
    if (j <= 0 || j >= n || done[static_cast<size_t>(j)]) return;
    out[static_cast<size_t>(j)] = {seg, is_sided(seg) ? side : -1};
    done[static_cast<size_t>(j)] = 1;
  };
  if (!legs_valid(s, legs)) return out;

  // Legs first: they are found by the leg chains, not by name.
  for (int side = 0; side < 2; ++side) {
    const LegChain& leg = legs.legs[static_cast<size_t>(side)];
    set(leg.knee, Segment::Thigh, side);
    set(leg.ankle, Segment::Shin, side);
    for (int j = leg.ankle + 1; j < n; ++j) {
      if (leg.toe >= 0 && j != leg.toe && below_or_self(s, leg.toe, j)) set(j, Segment::Toe, side);
    }
    for (int j = leg.ankle + 1; j < n; ++j) {
      if (below_or_self(s, leg.ankle, j)) set(j, Segment::Foot, side);
    }
  }

  // Arms, by name.
  static constexpr std::string_view kForearm[2][6] = {
      {"LeftForeArm", "lradius", "lForeArm", "LeftElbow", "LowerArm_L", "LeftLowerArm"},
      {"RightForeArm", "rradius", "rForeArm", "RightElbow", "LowerArm_R", "RightLowerArm"}};
  static constexpr std::string_view kHand[2][5] = {{"LeftHand", "lwrist", "lHand", "LeftWrist", "Hand_L"},
                                                   {"RightHand", "rwrist", "rHand", "RightWrist", "Hand_R"}};
  for (int side = 0; side < 2; ++side) {
    const int fore = find_any(s, kForearm[static_cast<size_t>(side)]);
    if (fore <= 0) continue;
    set(fore, Segment::UpperArm, side);
    const int hand = find_any(s, kHand[static_cast<size_t>(side)], fore);
    if (hand < 0 || hand == fore) continue;
    for (int k = hand; k != fore; k = s.joints[static_cast<size_t>(k)].parent) set(k, Segment::Forearm, side);
    for (int j = hand + 1; j < n; ++j) {
      if (below_or_self(s, hand, j)) set(j, Segment::Hand, side);
    }
  }

  // Pelvis, spine, neck and head.
  const int pelvis = lowest_common_ancestor(s, legs.left().hip, legs.right().hip);
  for (int side = 0; side < 2; ++side) {
    for (int k = legs.legs[static_cast<size_t>(side)].hip; k > pelvis && k >= 0; k = s.joints[static_cast<size_t>(k)].parent) {
      set(k, Segment::PelvisWidth, side);
    }
  }
  int neck = -1;
  for (int j = pelvis + 1; j < n && neck < 0; ++j) {
    if (!done[static_cast<size_t>(j)] && below_or_self(s, pelvis, j) && name_has_neck(s.joints[static_cast<size_t>(j)].name)) {
      neck = j;
    }
  }
  if (neck >= 0) {
    for (int j = neck + 1; j < n; ++j) {
      if (below_or_self(s, neck, j)) set(j, Segment::NeckHead, -1);
    }
    for (int k = neck; k > pelvis && k >= 0; k = s.joints[static_cast<size_t>(k)].parent) set(k, Segment::Spine, -1);
  }
  return out;
}

double segment_length_m(const Skeleton& s, const std::vector<BoneSegment>& bones, Segment segment, int side) {
  double total = 0.0;
  for (size_t j = 1; j < bones.size() && j < s.joints.size(); ++j) {
    if (bones[j].segment == segment && (!is_sided(segment) || bones[j].side == side)) total += s.joints[j].offset.norm();
  }
  return total;
}

Result<Skeleton> apply_proportions(const Skeleton& source, const LegChains& legs, const BodyProportions& p) {
  if (!legs_valid(source, legs)) {
    return make_error(ErrorCode::LegNotFound, "", 0, 0, "proportions: a leg lacks a hip, knee or ankle joint");
  }
  for (size_t i = 0; i < static_cast<size_t>(kSegmentCount); ++i) {
    if (!positive_finite(p.factor[i]) || !positive_finite(p.right_factor[i]) || !positive_finite(p.length_m[i])) {
      return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                        "proportions '" + p.name + "': the " + std::string(kSegmentNames[i]) +
                            " factor or length must be a finite positive number");
    }
  }
  const std::vector<BoneSegment> bones = segment_bones(source, legs);

  // Resolved factor per segment and side.
  std::array<std::array<double, 2>, kSegmentCount> f{};
  const bool leg_ratio = p.uniform_from_leg_ratio;
  const double uniform_given = p.factor[idx(Segment::Uniform)].value_or(1.0);
  auto resolve = [&](Segment seg, double fallback) -> Result<bool> {
    const size_t i = idx(seg);
    const int sides = is_sided(seg) ? 2 : 1;
    for (int side = 0; side < sides; ++side) {
      double v = fallback;
      if (p.length_m[i]) {
        const double len = segment_length_m(source, bones, seg, side);
        if (!(len > 0.0)) {
          return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                            "proportions '" + p.name + "': cannot set the length of the " +
                                std::string(kSegmentNames[i]) + ", which has zero length in the source");
        }
        v = *p.length_m[i] / len;
      } else if (side == 1 && p.right_factor[i]) {
        v = *p.right_factor[i];
      } else if (p.factor[i]) {
        v = *p.factor[i];
      }
      f[i][static_cast<size_t>(side)] = v;
    }
    if (sides == 1) f[i][1] = f[i][0];
    return true;
  };
  for (Segment seg : {Segment::Thigh, Segment::Shin}) {
    if (auto r = resolve(seg, leg_ratio ? 1.0 : uniform_given); !r.ok()) return r.error();
  }
  double uniform = uniform_given;
  if (leg_ratio) {
    double src = 0.0, tgt = 0.0;
    for (int side = 0; side < 2; ++side) {
      for (Segment seg : {Segment::Thigh, Segment::Shin}) {
        const double len = segment_length_m(source, bones, seg, side);
        src += len;
        tgt += len * f[idx(seg)][static_cast<size_t>(side)];
      }
    }
    if (!(src > 0.0)) {
      return make_error(ErrorCode::InvalidArgument, "", 0, 0, "proportions: the source legs have zero length");
    }
    uniform = tgt / src;
  }
  f[idx(Segment::Uniform)] = {uniform, uniform};
  for (int i = 0; i < kSegmentCount; ++i) {
    const Segment seg = static_cast<Segment>(i);
    if (seg == Segment::Thigh || seg == Segment::Shin || seg == Segment::Uniform) continue;
    if (auto r = resolve(seg, uniform); !r.ok()) return r.error();
  }

  Skeleton out = source;
  out.joints[0].offset *= uniform;
  for (size_t j = 1; j < out.joints.size(); ++j) {
    const BoneSegment& b = bones[j];
    out.joints[j].offset *= f[idx(b.segment)][b.side == 1 ? 1 : 0];
  }
  return out;
}

std::vector<std::string_view> proportion_preset_names() {
  return {"identity", "paper-table1", "uniform-60", "long-legs", "short-legs", "long-shins", "child"};
}

Result<BodyProportions> proportion_preset(std::string_view name) {
  BodyProportions p;
  p.name = std::string(name);
  if (name == "identity") return p;
  if (name == "paper-table1") {
    p.set_length_m(Segment::Thigh, 0.195).set_length_m(Segment::Shin, 0.341);
    p.uniform_from_leg_ratio = true;
    return p;
  }
  if (name == "uniform-60") {
    p.set_factor(Segment::Uniform, 0.6);
    return p;
  }
  if (name == "long-legs" || name == "short-legs" || name == "long-shins") {
    const double thigh = name == "long-legs" ? 1.15 : name == "short-legs" ? 0.85 : 0.9;
    const double shin = name == "short-legs" ? 0.85 : 1.15;
    p.set_factor(Segment::Thigh, thigh).set_factor(Segment::Shin, shin);
    return p;
  }
  if (name == "child") {
    p.set_factor(Segment::Uniform, 0.70)
        .set_factor(Segment::Thigh, 0.62)
        .set_factor(Segment::Shin, 0.62)
        .set_factor(Segment::PelvisWidth, 0.65)
        .set_factor(Segment::NeckHead, 0.85);
    return p;
  }
  std::string names;
  for (std::string_view n : proportion_preset_names()) names += (names.empty() ? "" : ", ") + std::string(n);
  return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                    "unknown proportions preset '" + std::string(name) + "' (known: " + names + ")");
}

Status validate_sampling_spec(const SamplingSpec& spec) {
  const double k = spec.truncate_sigmas;
  if (!std::isfinite(k) || !(k > 0.0)) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0, "sampling: truncate_sigmas must be a positive number");
  }
  for (size_t i = 0; i < spec.sigma.size(); ++i) {
    const double s = spec.sigma[i];
    if (!std::isfinite(s) || s < 0.0 || !(k * s < 1.0)) {
      return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                        "sampling: sigma of " + std::string(kSegmentNames[i]) +
                            " must be >= 0 with truncate_sigmas * sigma < 1");
    }
  }
  if (!std::isfinite(spec.min_leg_factor) || !std::isfinite(spec.max_leg_factor) || !(spec.min_leg_factor > 0.0) ||
      spec.min_leg_factor > spec.max_leg_factor) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                      "sampling: need 0 < min_leg_factor <= max_leg_factor");
  }
  return Ok{};
}

std::vector<BodyProportions> sample_proportions(std::uint64_t seed, int count, const SamplingSpec& spec) {
  std::vector<BodyProportions> out;
  if (count <= 0 || !validate_sampling_spec(spec).ok()) return out;
  out.reserve(static_cast<size_t>(count));
  const double k = spec.truncate_sigmas;
  for (int i = 0; i < count; ++i) {
    std::mt19937_64 gen(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(i))));
    BodyProportions p;
    p.name = "sample-" + std::to_string(seed) + "-" + std::to_string(i);
    for (int attempt = 0; attempt < 64; ++attempt) {
      const double size = 1.0 + spec.sigma[idx(Segment::Uniform)] * truncated_normal(gen, k);
      p.factor[idx(Segment::Uniform)] = size;
      bool legs_ok = true;
      for (int s = 0; s < kSegmentCount; ++s) {
        const Segment seg = static_cast<Segment>(s);
        if (seg == Segment::Uniform) continue;
        const double sigma = spec.sigma[static_cast<size_t>(s)];
        p.factor[static_cast<size_t>(s)] = size * (1.0 + sigma * truncated_normal(gen, k));
        p.right_factor[static_cast<size_t>(s)].reset();
        if (!spec.symmetric && is_sided(seg)) {
          p.right_factor[static_cast<size_t>(s)] = size * (1.0 + sigma * truncated_normal(gen, k));
        }
        if (seg == Segment::Thigh || seg == Segment::Shin) {
          for (const auto& v : {p.factor[static_cast<size_t>(s)], p.right_factor[static_cast<size_t>(s)]}) {
            if (v && (*v < spec.min_leg_factor || *v > spec.max_leg_factor)) legs_ok = false;
          }
        }
      }
      if (legs_ok) break;
      if (attempt == 63) {
        for (Segment seg : {Segment::Thigh, Segment::Shin}) {
          for (auto* v : {&p.factor[idx(seg)], &p.right_factor[idx(seg)]}) {
            if (*v) *v = std::clamp(**v, spec.min_leg_factor, spec.max_leg_factor);
          }
        }
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

Result<BodyProportions> proportions_from_skeleton(const Skeleton& source, const LegChains& source_legs,
                                                  const Skeleton& target, const LegChains& target_legs) {
  if (!legs_valid(source, source_legs) || !legs_valid(target, target_legs)) {
    return make_error(ErrorCode::LegNotFound, "", 0, 0, "proportions: a leg lacks a hip, knee or ankle joint");
  }
  const std::vector<BoneSegment> sb = segment_bones(source, source_legs);
  const std::vector<BoneSegment> tb = segment_bones(target, target_legs);
  BodyProportions p;
  p.name = "from-skeleton";
  double src_leg = 0.0, tgt_leg = 0.0;
  for (int side = 0; side < 2; ++side) {
    for (Segment seg : {Segment::Thigh, Segment::Shin}) {
      src_leg += segment_length_m(source, sb, seg, side);
      tgt_leg += segment_length_m(target, tb, seg, side);
    }
  }
  if (!(src_leg > 0.0)) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0, "proportions: the source legs have zero length");
  }
  // Unmatched bones: their own length ratio where both skeletons have some, else the leg ratio.
  const double src_uniform = segment_length_m(source, sb, Segment::Uniform, -1);
  const double tgt_uniform = segment_length_m(target, tb, Segment::Uniform, -1);
  p.factor[idx(Segment::Uniform)] =
      src_uniform > 0.0 && tgt_uniform > 0.0 ? tgt_uniform / src_uniform : tgt_leg / src_leg;
  for (int s = 0; s < kSegmentCount; ++s) {
    const Segment seg = static_cast<Segment>(s);
    if (seg == Segment::Uniform) continue;
    std::array<double, 2> ratio{0.0, 0.0};
    bool have[2] = {false, false};
    for (int side = 0; side < (is_sided(seg) ? 2 : 1); ++side) {
      const double a = segment_length_m(source, sb, seg, side);
      const double b = segment_length_m(target, tb, seg, side);
      if (a > 0.0 && b > 0.0) {
        ratio[static_cast<size_t>(side)] = b / a;
        have[side] = true;
      }
    }
    if (have[0]) p.factor[static_cast<size_t>(s)] = ratio[0];
    if (have[1] && (!have[0] || std::abs(ratio[1] - ratio[0]) > 1e-12 * ratio[0])) {
      p.right_factor[static_cast<size_t>(s)] = ratio[1];
      if (!have[0]) p.factor[static_cast<size_t>(s)] = ratio[1];
    }
  }
  return p;
}

}  // namespace footfall::core
