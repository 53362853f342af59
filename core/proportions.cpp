#include "core/proportions.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <random>
#include <span>

#include "core/ascii.h"

namespace footfall::core {
namespace {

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

namespace {

constexpr ProportionPreset kPresets[] = {
    {"identity", "uniform=1", "every bone unchanged"},
    {"paper-table1", "thigh=0.195m,shin=0.341m,uniform=leg-ratio",
     "thigh 0.195 m, shin 0.341 m (the paper's Table 1), the rest by the leg-length ratio"},
    {"uniform-60", "uniform=0.6", "every bone x 0.6 (the paper's Fig. 2)"},
    {"uniform-80", "uniform=0.8", "every bone x 0.8"},
    {"uniform-120", "uniform=1.2", "every bone x 1.2"},
    {"long-legs", "thigh=1.15,shin=1.15", "thigh and shin x 1.15, the rest unchanged"},
    {"short-legs", "thigh=0.85,shin=0.85", "thigh and shin x 0.85, the rest unchanged"},
    {"long-shins", "thigh=0.9,shin=1.15", "thigh x 0.9, shin x 1.15: the thigh:shin ratio changes"},
    {"child", "uniform=0.7,thigh=0.62,shin=0.62,pelvis_width=0.65,neck_head=0.85",
     "a rough 7-year-old from an adult"},
};

Error invalid_spec(std::string message) { return make_error(ErrorCode::InvalidArgument, "", 0, 0, std::move(message)); }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string shortest(double v) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("?");
}

std::string segment_list() {
  std::string out;
  for (std::string_view n : kSegmentNames) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

Result<BodyProportions> parse_segment_list(std::string_view spec) {
  BodyProportions out;
  out.name = std::string(spec);
  std::array<std::array<bool, 2>, kSegmentCount> seen{};
  size_t start = 0;
  while (start <= spec.size()) {
    const size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string_view item = trim(spec.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) {
      if (comma >= spec.size()) break;
      return invalid_spec("empty item in target spec '" + std::string(spec) + "'");
    }
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos) return invalid_spec("target spec item '" + std::string(item) + "' is not SEGMENT=VALUE");
    std::string name = ascii_lowercase(trim(item.substr(0, eq)));
    std::replace(name.begin(), name.end(), '-', '_');
    const bool right = name.ends_with(".right");
    if (right) name.resize(name.size() - 6);
    Segment segment{};
    if (!parse_segment(name, &segment)) {
      return invalid_spec("unknown segment '" + name + "' in target spec (" + segment_list() + ")");
    }
    if (right && !is_sided(segment)) return invalid_spec("segment '" + name + "' has no right side");
    auto value = parse_segment_value(segment, trim(item.substr(eq + 1)));
    if (!value.ok()) return value.error();
    bool& once = seen[idx(segment)][right ? 1 : 0];
    if (once) return invalid_spec("segment '" + name + (right ? ".right" : "") + "' given twice in target spec");
    once = true;
    if (right) {
      if (value->kind != SegmentValue::Kind::Factor) return invalid_spec("'" + name + ".right' takes a factor");
      out.right_factor[idx(segment)] = value->value;
    } else if (auto st = set_segment_value(segment, *value, &out); !st.ok()) {
      return st.error();
    }
    if (comma >= spec.size()) break;
  }
  return out;
}

}  // namespace

Result<SegmentValue> parse_segment_value(Segment segment, std::string_view text) {
  const std::string name(segment_name(segment));
  text = trim(text);
  if (segment == Segment::Uniform && ascii_lowercase(text) == "leg-ratio") {
    return SegmentValue{SegmentValue::Kind::LegRatio, 1.0};
  }
  const bool metres = !text.empty() && (text.back() == 'm' || text.back() == 'M');
  std::string_view number = metres ? text.substr(0, text.size() - 1) : text;
  if (!number.empty() && number.front() == '+') number.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
  if (number.empty() || ec != std::errc() || ptr != number.data() + number.size() || !std::isfinite(v)) {
    return invalid_spec("segment '" + name + "' needs a factor (0.6)" +
                        std::string(segment == Segment::Uniform ? " or leg-ratio" : " or a length in metres (0.195m)") +
                        ", got '" + std::string(text) + "'");
  }
  const SegmentValue out{metres ? SegmentValue::Kind::LengthM : SegmentValue::Kind::Factor, v};
  BodyProportions check;
  if (auto st = set_segment_value(segment, out, &check); !st.ok()) return st.error();
  return out;
}

Status set_segment_value(Segment segment, const SegmentValue& v, BodyProportions* p) {
  const std::string name(segment_name(segment));
  switch (v.kind) {
    case SegmentValue::Kind::LegRatio:
      if (segment != Segment::Uniform) return invalid_spec("leg-ratio applies to uniform only, not " + name);
      p->uniform_from_leg_ratio = true;
      p->factor[idx(segment)].reset();
      return Ok{};
    case SegmentValue::Kind::LengthM:
      if (segment == Segment::Uniform) return invalid_spec("uniform takes a factor or leg-ratio, not a length in metres");
      if (!(v.value > 0.0 && v.value <= kMaxSegmentLength_m)) {
        return invalid_spec("the length of " + name + " must be " + range_text(0.0, kMaxSegmentLength_m, true) +
                            " metres, got " + shortest(v.value));
      }
      p->set_length_m(segment, v.value);
      return Ok{};
    case SegmentValue::Kind::Factor:
      if (!(v.value > 0.0 && v.value <= kMaxSegmentFactor)) {
        return invalid_spec("the factor of " + name + " must be " + range_text(0.0, kMaxSegmentFactor, true) +
                            ", got " + shortest(v.value));
      }
      p->set_factor(segment, v.value);
      if (segment == Segment::Uniform) p->uniform_from_leg_ratio = false;
      return Ok{};
  }
  return Ok{};
}

Result<BodyProportions> parse_proportion_spec(std::string_view spec) {
  spec = trim(spec);
  if (spec.empty()) return invalid_spec("empty target spec");
  if (spec.find('=') == std::string_view::npos) {
    auto preset = proportion_preset(spec);
    if (preset.ok()) return preset;
    return invalid_spec("unknown target '" + std::string(spec) + "': not a preset (" + proportion_preset_list() +
                        "), not SEGMENT=VALUE pairs, not a .bvh/.asf file");
  }
  return parse_segment_list(spec);
}

std::string format_proportion_spec(const BodyProportions& p) {
  std::string out;
  auto add = [&](std::string item) { out += (out.empty() ? "" : ",") + item; };
  for (int i = 0; i < kSegmentCount; ++i) {
    const Segment seg = static_cast<Segment>(i);
    const std::string name(segment_name(seg));
    if (seg == Segment::Uniform) {
      if (p.uniform_from_leg_ratio) add("uniform=leg-ratio");
      else if (p.factor[idx(seg)]) add("uniform=" + shortest(*p.factor[idx(seg)]));
      continue;
    }
    if (p.length_m[idx(seg)]) add(name + "=" + shortest(*p.length_m[idx(seg)]) + "m");
    else if (p.factor[idx(seg)]) add(name + "=" + shortest(*p.factor[idx(seg)]));
    if (p.right_factor[idx(seg)]) add(name + ".right=" + shortest(*p.right_factor[idx(seg)]));
  }
  return out.empty() ? "uniform=1" : out;
}

std::span<const ProportionPreset> proportion_presets() { return kPresets; }

Result<BodyProportions> proportion_preset(std::string_view name) {
  for (const ProportionPreset& preset : kPresets) {
    if (preset.name != name) continue;
    auto p = parse_segment_list(preset.spec);
    assert(p.ok() && "every preset is a valid spec");
    p->name = std::string(name);
    return p;
  }
  return invalid_spec("unknown proportions preset '" + std::string(name) + "' (known: " + proportion_preset_list() + ")");
}

std::string proportion_preset_list() {
  std::string names;
  for (const ProportionPreset& p : kPresets) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return names;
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

Status validate_sample_spec(const SampleSpec& spec) {
  if (spec.count < 1 || spec.count > kMaxSampleCount) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                      "sample: count must be from 1 to " + std::to_string(kMaxSampleCount) + ", got " +
                          std::to_string(spec.count));
  }
  for (const NumberField<SampleSpec>& f : kSampleSpecNumbers) {
    if (!in_range(f, spec.*f.member)) {
      return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                        "sample: " + std::string(f.name) + " must be " + range_text(f.min, f.max, f.min_open) +
                            ", got " + shortest(spec.*f.member));
    }
  }
  if (spec.uniform_max < spec.uniform_min) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                      "sample: uniform_max must be at least uniform_min (" + shortest(spec.uniform_min) + "), got " +
                          shortest(spec.uniform_max));
  }
  return Ok{};
}

Result<std::vector<BodyProportions>> sample_bodies(const SampleSpec& spec, std::string_view name) {
  if (auto st = validate_sample_spec(spec); !st.ok()) return st.error();
  // SamplingSpec draws truncated normals (|z| <= 2) about 1; scaling every factor by the
  // centre c keeps the body size within [uniform_min, uniform_max].
  constexpr double kTruncate = 2.0;
  const double centre = 0.5 * (spec.uniform_min + spec.uniform_max);
  SamplingSpec s;
  s.truncate_sigmas = kTruncate;
  s.symmetric = spec.symmetric;
  for (double& sigma : s.sigma) sigma = std::min(spec.segment_sigma, 0.49);
  s.sigma[idx(Segment::Uniform)] = (spec.uniform_max - spec.uniform_min) / (2.0 * kTruncate * centre);
  s.min_leg_factor = spec.uniform_min * spec.segment_min / centre;
  s.max_leg_factor = spec.uniform_max * spec.segment_max / centre;
  if (auto st = validate_sampling_spec(s); !st.ok()) return st.error();
  std::vector<BodyProportions> bodies = sample_proportions(spec.seed, spec.count, s);
  for (size_t i = 0; i < bodies.size(); ++i) {
    BodyProportions& b = bodies[i];
    b.name = std::string(name) + "-" + std::to_string(i);
    for (auto& f : b.factor)
      if (f) *f *= centre;
    for (auto& f : b.right_factor)
      if (f) *f *= centre;
    if (!b.factor[idx(Segment::Uniform)]) b.set_factor(Segment::Uniform, centre);
  }
  return bodies;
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
