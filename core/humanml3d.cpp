// HumanML3D's process_file, recover_from_ric and mean/variance step (see the header).
//
// HumanML3D computes in a mix of float64 (numpy) and float32 (its quaternion helpers convert
// every argument to float32 torch tensors). Where it rounds to float32 this code does too, and
// it evaluates each float32 formula as HumanML3D's torch code does (the standard quaternion
// product, v + 2 (w (u x v) + u x (u x v)) for rotating v, qbetween as
// normalise(|a||b| + a.b, a x b); the fused multiply-adds of torch's cross product and norm),
// so that the foot contacts, which compare a float32 sum with the threshold, fall on the same
// side of it, and the rest agrees to float32 rounding (bit for bit on the clips measured in
// docs/humanml3d.md). Quaternions are (w, x, y, z).
#include "core/humanml3d.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <string>

namespace footfall::core {
namespace {

using V3 = std::array<float, 3>;
using Q4 = std::array<float, 4>;

constexpr int kJ = kHumanMl3dJoints;
constexpr int kF = kHumanMl3dFeatures;

// HumanML3D's skeleton (t2m_kinematic_chain, t2m_raw_offsets): the kinematic chains, each
// starting at a joint whose rotation is taken as the root's, and each joint's rest direction.
struct Chain {
  int size = 0;
  std::array<int, 6> joints{};
};
constexpr std::array<Chain, 5> kChains = {{{5, {0, 2, 5, 8, 11}},
                                           {5, {0, 1, 4, 7, 10}},
                                           {6, {0, 3, 6, 9, 12, 15}},
                                           {5, {9, 14, 17, 19, 21}},
                                           {5, {9, 13, 16, 18, 20}}}};
constexpr std::array<int, kJ> kParents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
constexpr std::array<V3, kJ> kRestDirections = {{{0, 0, 0},  {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},  {0, -1, 0}, {0, -1, 0},
                                                 {0, 1, 0},  {0, -1, 0}, {0, -1, 0}, {0, 1, 0},  {0, 0, 1},  {0, 0, 1},
                                                 {0, 1, 0},  {1, 0, 0},  {-1, 0, 0}, {0, 0, 1},  {0, -1, 0}, {0, -1, 0},
                                                 {0, -1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0}}};
constexpr int kLeftHip = 1, kRightHip = 2, kLeftShoulder = 16, kRightShoulder = 17;
constexpr std::array<int, 4> kFootJoints = {7, 10, 8, 11};  // the contact columns' order
constexpr int kLegJoint1 = 5, kLegJoint2 = 8;               // uniform_skeleton's leg length
constexpr double kFacingSigmaFrames = 20.0;                 // Gaussian smoothing of the facing

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
// As torch.cross computes it (its vectorised CPU kernels): each component a fused
// multiply-add, fma(a_i, b_j, -(a_j * b_i)).
V3 cross(const V3& a, const V3& b) {
  return {std::fma(a[1], b[2], -(a[2] * b[1])), std::fma(a[2], b[0], -(a[0] * b[2])),
          std::fma(a[0], b[1], -(a[1] * b[0]))};
}
float sum_squares(const V3& a) { return a[0] * a[0] + a[1] * a[1] + a[2] * a[2]; }
V3 normalised(const V3& a) {
  const float n = std::sqrt(sum_squares(a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

Q4 qinv(const Q4& q) { return {q[0], -q[1], -q[2], -q[3]}; }
Q4 qmul(const Q4& q, const Q4& r) {
  return {r[0] * q[0] - r[1] * q[1] - r[2] * q[2] - r[3] * q[3],
          r[0] * q[1] + r[1] * q[0] - r[2] * q[3] + r[3] * q[2],
          r[0] * q[2] + r[1] * q[3] + r[2] * q[0] - r[3] * q[1],
          r[0] * q[3] - r[1] * q[2] + r[2] * q[1] + r[3] * q[0]};
}
V3 qrot(const Q4& q, const V3& v) {
  const V3 u = {q[1], q[2], q[3]};
  const V3 uv = cross(u, v);
  const V3 uuv = cross(u, uv);
  return {v[0] + 2.0f * (q[0] * uv[0] + uuv[0]), v[1] + 2.0f * (q[0] * uv[1] + uuv[1]),
          v[2] + 2.0f * (q[0] * uv[2] + uuv[2])};
}
// The rotation taking direction a to direction b (NaN when they are exactly opposite).
Q4 qbetween(const V3& a, const V3& b) {
  const V3 v = cross(a, b);
  const float w = std::sqrt(sum_squares(a) * sum_squares(b)) + (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
  const float n = std::sqrt(w * w + v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {w / n, v[0] / n, v[1] / n, v[2] / n};
}
// Columns 0 and 1 of the rotation matrix of q.
std::array<float, 6> cont6d(const Q4& q) {
  const float r = q[0], i = q[1], j = q[2], k = q[3];
  const float two_s = 2.0f / (r * r + i * i + j * j + k * k);
  return {1.0f - two_s * (j * j + k * k), two_s * (i * j + k * r), two_s * (i * k - j * r),
          two_s * (i * j - k * r),        1.0f - two_s * (i * i + k * k), two_s * (j * k + i * r)};
}

float to_float(double v) { return static_cast<float>(v); }
V3 to_float(const Eigen::Vector3d& v) { return {to_float(v.x()), to_float(v.y()), to_float(v.z())}; }
const V3 kForward = {0.0f, 0.0f, 1.0f};

// The facing direction from a left-right axis: Y x across, in float64 as numpy computes it.
Eigen::Vector3d facing(const V3& across) {
  return {static_cast<double>(across[2]), 0.0, -static_cast<double>(across[0])};
}
Eigen::Vector3d unit(const Eigen::Vector3d& v) {
  const double n = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
  return v / n;
}

// scipy.ndimage.gaussian_filter1d(values, sigma, mode='nearest') (truncate 4): the kernel
// exp(-x^2 / (2 sigma^2)) normalised over |x| <= round(4 sigma), edges repeated, summed as
// scipy sums a symmetric kernel (centre, then the pairs from the outermost in).
std::vector<Eigen::Vector3d> gaussian_nearest(const std::vector<Eigen::Vector3d>& values, double sigma) {
  const int radius = static_cast<int>(4.0 * sigma + 0.5);
  std::vector<double> w(static_cast<size_t>(radius) + 1);
  double total = 0.0;
  for (int x = -radius; x <= radius; ++x) total += std::exp(-0.5 / (sigma * sigma) * static_cast<double>(x * x));
  for (int x = 0; x <= radius; ++x) {
    w[static_cast<size_t>(x)] = std::exp(-0.5 / (sigma * sigma) * static_cast<double>(x * x)) / total;
  }
  const int n = static_cast<int>(values.size());
  auto at = [&](int i) -> const Eigen::Vector3d& { return values[static_cast<size_t>(std::clamp(i, 0, n - 1))]; };
  std::vector<Eigen::Vector3d> out(values.size());
  for (int t = 0; t < n; ++t) {
    Eigen::Vector3d s = at(t) * w[0];
    for (int k = radius; k >= 1; --k) s += (at(t - k) + at(t + k)) * w[static_cast<size_t>(k)];
    out[static_cast<size_t>(t)] = s;
  }
  return out;
}

// Frame-major float32 positions, [frame * 22 + joint].
using Poses = std::vector<V3>;
size_t at(int frame, int joint) { return static_cast<size_t>(frame) * kJ + static_cast<size_t>(joint); }

// HumanML3D's Skeleton.inverse_kinematics_np: per frame and joint, the rotation (float32,
// [frame * 22 + joint]). The root's is the rotation about Y turning the facing direction
// (from hips and shoulders, optionally smoothed over time) to +Z, identity at frame 0; every
// other joint's is the swing from its rest direction to its bone, relative to the rotation
// accumulated along its chain, which starts from the root's rotation for every chain.
std::vector<Q4> inverse_kinematics(const Poses& p, int frames, bool smooth_forward) {
  std::vector<Eigen::Vector3d> forward(static_cast<size_t>(frames));
  for (int t = 0; t < frames; ++t) {
    // HumanML3D unpacks its face joints here as (l_hip, r_hip, ...) = (2, 1, ...), so the hip
    // term is left minus right while the shoulder term is right minus left (kept as is).
    const V3 across1 = sub(p[at(t, kLeftHip)], p[at(t, kRightHip)]);
    const V3 across2 = sub(p[at(t, kRightShoulder)], p[at(t, kLeftShoulder)]);
    const V3 across = normalised({across1[0] + across2[0], across1[1] + across2[1], across1[2] + across2[2]});
    forward[static_cast<size_t>(t)] = facing(across);
  }
  if (smooth_forward) forward = gaussian_nearest(forward, kFacingSigmaFrames);
  std::vector<Q4> q(static_cast<size_t>(frames) * kJ, Q4{0, 0, 0, 0});
  for (int t = 0; t < frames; ++t) {
    const Q4 root = t == 0 ? Q4{1, 0, 0, 0} : qbetween(to_float(unit(forward[static_cast<size_t>(t)])), kForward);
    q[at(t, 0)] = root;
    for (const Chain& chain : kChains) {
      Q4 r = root;
      for (int j = 0; j + 1 < chain.size; ++j) {
        const int parent = chain.joints[static_cast<size_t>(j)];
        const int child = chain.joints[static_cast<size_t>(j) + 1];
        const V3 bone = normalised(sub(p[at(t, child)], p[at(t, parent)]));
        const Q4 local = qmul(qinv(r), qbetween(kRestDirections[static_cast<size_t>(child)], bone));
        q[at(t, child)] = local;
        r = qmul(r, local);
      }
    }
  }
  return q;
}

// HumanML3D's uniform_skeleton: the clip's IK rotations on the target offsets, its root path
// scaled by the ratio of leg lengths. In float64, as HumanML3D returns it.
std::vector<Eigen::Vector3d> uniform_skeleton(std::span<const float> joints_m, int frames,
                                              const HumanMl3dOffsets& target) {
  Poses src(static_cast<size_t>(frames) * kJ);
  for (size_t i = 0; i < src.size(); ++i) src[i] = {joints_m[3 * i], joints_m[3 * i + 1], joints_m[3 * i + 2]};
  const HumanMl3dOffsets src_offsets = humanml3d_offsets(joints_m.first(3 * kJ));
  auto leg_length = [](const HumanMl3dOffsets& o) {
    return o[kLegJoint1].cwiseAbs().maxCoeff() + o[kLegJoint2].cwiseAbs().maxCoeff();
  };
  const float scale = leg_length(target) / leg_length(src_offsets);
  const std::vector<Q4> q = inverse_kinematics(src, frames, false);
  std::vector<Eigen::Vector3d> out(src.size());
  for (int t = 0; t < frames; ++t) {
    const V3& root = src[at(t, 0)];
    out[at(t, 0)] = Eigen::Vector3d(root[0] * scale, root[1] * scale, root[2] * scale);
    for (const Chain& chain : kChains) {
      Q4 r = q[at(t, 0)];
      for (int i = 1; i < chain.size; ++i) {
        const int joint = chain.joints[static_cast<size_t>(i)];
        r = qmul(r, q[at(t, joint)]);
        const Eigen::Vector3f& o = target[static_cast<size_t>(joint)];
        const V3 d = qrot(r, {o.x(), o.y(), o.z()});
        out[at(t, joint)] = Eigen::Vector3d(d[0], d[1], d[2]) + out[at(t, chain.joints[static_cast<size_t>(i) - 1])];
      }
    }
  }
  return out;
}

bool all_finite(std::span<const float> v, size_t* first_bad) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      *first_bad = i;
      return false;
    }
  }
  return true;
}

}  // namespace

HumanMl3dOffsets humanml3d_offsets(std::span<const float> frame_m) {
  assert(frame_m.size() == 3 * kJ);
  HumanMl3dOffsets out;
  out[0] = Eigen::Vector3f::Zero();
  for (int j = 1; j < kJ; ++j) {
    const size_t c = 3 * static_cast<size_t>(j), p = 3 * static_cast<size_t>(kParents[static_cast<size_t>(j)]);
    // torch.norm's order: x^2, then y and z added by fused multiply-adds.
    const V3 b = {frame_m[c] - frame_m[p], frame_m[c + 1] - frame_m[p + 1], frame_m[c + 2] - frame_m[p + 2]};
    const float length = std::sqrt(std::fma(b[2], b[2], std::fma(b[1], b[1], b[0] * b[0])));
    const V3& d = kRestDirections[static_cast<size_t>(j)];
    out[static_cast<size_t>(j)] = Eigen::Vector3f(length * d[0], length * d[1], length * d[2]);
  }
  return out;
}

Result<HumanMl3dMotion> compute_humanml3d(std::span<const float> joints_m, int num_frames,
                                          const HumanMl3dOptions& options) {
  if (num_frames < 2) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                      "HumanML3D features need at least 2 frames, got " + std::to_string(num_frames));
  }
  const int T = num_frames;
  if (joints_m.size() != static_cast<size_t>(T) * 3 * kJ) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                      "expected " + std::to_string(T) + " x 22 x 3 joint positions, got " +
                          std::to_string(joints_m.size()) + " values");
  }
  size_t bad = 0;
  if (!all_finite(joints_m, &bad)) {
    return make_error(ErrorCode::NonFinite, "", 0, 0,
                      "joint position of frame " + std::to_string(bad / (3 * kJ)) + ", joint " +
                          std::to_string(bad / 3 % kJ) + " is not finite");
  }

  // Uniform skeleton (optional); float64 from here, as numpy holds it.
  std::vector<Eigen::Vector3d> pos;
  if (options.uniform_skeleton) {
    pos = uniform_skeleton(joints_m, T, *options.uniform_skeleton);
  } else {
    pos.resize(static_cast<size_t>(T) * kJ);
    for (size_t i = 0; i < pos.size(); ++i) pos[i] = {joints_m[3 * i], joints_m[3 * i + 1], joints_m[3 * i + 2]};
  }

  // Put on the floor: the lowest joint of the whole clip at y = 0.
  double floor = pos[0].y();
  for (const Eigen::Vector3d& p : pos) floor = std::min(floor, p.y());
  for (Eigen::Vector3d& p : pos) p.y() -= floor;
  // Frame 0's root at the XZ origin.
  const std::vector<Eigen::Vector3d> frame0(pos.begin(), pos.begin() + kJ);
  for (Eigen::Vector3d& p : pos) {
    p.x() -= frame0[0].x();
    p.z() -= frame0[0].z();
  }
  // Frame 0 faces +Z: its facing from (right hip - left hip) + (right shoulder - left shoulder).
  const Eigen::Vector3d across_init = unit((frame0[kRightHip] - frame0[kLeftHip]) +
                                           (frame0[kRightShoulder] - frame0[kLeftShoulder]));
  const Eigen::Vector3d forward_init = unit(Eigen::Vector3d(across_init.z(), 0.0, -across_init.x()));
  const Q4 turn = qbetween(to_float(forward_init), kForward);
  Poses g(pos.size());  // HumanML3D's global_positions, float32 from here on
  for (size_t i = 0; i < pos.size(); ++i) g[i] = qrot(turn, to_float(pos[i]));

  const std::vector<Q4> q = inverse_kinematics(g, T, true);

  HumanMl3dMotion out;
  out.num_rows = T - 1;
  out.features.assign(static_cast<size_t>(T - 1) * kF, 0.0f);
  for (int t = 0; t + 1 < T; ++t) {
    float* row = out.features.data() + static_cast<size_t>(t) * kF;
    const Q4& r_rot = q[at(t, 0)];
    const Q4& r_next = q[at(t + 1, 0)];
    // Root rotation velocity and root velocity on XZ, in frame t + 1's facing.
    const Q4 r_velocity = qmul(r_next, qinv(r_rot));
    row[kHumanMl3dRootRotVel] = std::asin(r_velocity[2]);
    const V3 velocity = qrot(r_next, sub(g[at(t + 1, 0)], g[at(t, 0)]));
    row[kHumanMl3dRootLinVel] = velocity[0];
    row[kHumanMl3dRootLinVel + 1] = velocity[2];
    const V3& root = g[at(t, 0)];
    row[kHumanMl3dRootY] = qrot(r_rot, {0.0f, root[1], 0.0f})[1];
    for (int j = 1; j < kJ; ++j) {
      const V3& p = g[at(t, j)];
      const V3 ric = qrot(r_rot, {p[0] - root[0], p[1], p[2] - root[2]});
      std::copy(ric.begin(), ric.end(), row + kHumanMl3dRic + 3 * (j - 1));
      const std::array<float, 6> rot = cont6d(q[at(t, j)]);
      std::copy(rot.begin(), rot.end(), row + kHumanMl3dRot + 6 * (j - 1));
    }
    for (int j = 0; j < kJ; ++j) {
      const V3 v = qrot(r_rot, sub(g[at(t + 1, j)], g[at(t, j)]));
      std::copy(v.begin(), v.end(), row + kHumanMl3dLocalVel + 3 * j);
    }
    for (size_t f = 0; f < kFootJoints.size(); ++f) {
      const V3 d = sub(g[at(t + 1, kFootJoints[f])], g[at(t, kFootJoints[f])]);
      const float d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      row[kHumanMl3dFootContact + static_cast<int>(f)] = static_cast<double>(d2) < options.feet_threshold_m2 ? 1.0f : 0.0f;
    }
  }
  if (!all_finite(out.features, &bad)) {
    return make_error(ErrorCode::NonFinite, "", 0, 0,
                      "HumanML3D features undefined at frame " + std::to_string(bad / kF) +
                          ": coincident joints, cancelling hip and shoulder axes, a bone exactly opposite its "
                          "rest direction or frame 0 facing exactly -Z");
  }
  out.new_joints_m = recover_humanml3d_joints(out.features, out.num_rows);
  return out;
}

std::vector<float> recover_humanml3d_joints(std::span<const float> features, int num_rows) {
  assert(features.size() == static_cast<size_t>(num_rows) * kF);
  std::vector<float> out(static_cast<size_t>(num_rows) * 3 * kJ);
  // Cumulative sums as torch.cumsum on the CPU forms them: a float64 running sum, stored as
  // float32 at each step.
  double angle_sum = 0.0;
  std::array<double, 3> root_sum = {0.0, 0.0, 0.0};
  for (int t = 0; t < num_rows; ++t) {
    const float* row = features.data() + static_cast<size_t>(t) * kF;
    const float* prev = row - kF;
    if (t > 0) angle_sum += prev[kHumanMl3dRootRotVel];
    const float angle = static_cast<float>(angle_sum);
    const Q4 inv = qinv({std::cos(angle), 0.0f, std::sin(angle), 0.0f});
    const V3 step = t > 0 ? qrot(inv, {prev[kHumanMl3dRootLinVel], 0.0f, prev[kHumanMl3dRootLinVel + 1]})
                          : qrot(inv, {0.0f, 0.0f, 0.0f});
    for (size_t a = 0; a < 3; ++a) root_sum[a] += step[a];
    const V3 root = {static_cast<float>(root_sum[0]), row[kHumanMl3dRootY], static_cast<float>(root_sum[2])};
    float* joints = out.data() + static_cast<size_t>(t) * 3 * kJ;
    std::copy(root.begin(), root.end(), joints);
    for (int j = 1; j < kJ; ++j) {
      const float* ric = row + kHumanMl3dRic + 3 * (j - 1);
      const V3 p = qrot(inv, {ric[0], ric[1], ric[2]});
      joints[3 * j] = p[0] + root[0];
      joints[3 * j + 1] = p[1];
      joints[3 * j + 2] = p[2] + root[2];
    }
  }
  return out;
}

Result<HumanMl3dStats> compute_humanml3d_stats(std::span<const std::span<const float>> clips) {
  HumanMl3dStats out;
  std::vector<double> sum(kF, 0.0);
  std::vector<std::span<const float>> used;
  for (size_t c = 0; c < clips.size(); ++c) {
    const std::span<const float> clip = clips[c];
    if (clip.size() % kF != 0) {
      return make_error(ErrorCode::InvalidArgument, "", 0, 0,
                        "clip " + std::to_string(c) + " has " + std::to_string(clip.size()) +
                            " values, not a whole number of 263-value rows");
    }
    if (std::any_of(clip.begin(), clip.end(), [](float v) { return std::isnan(v); })) {
      out.skipped_clips.push_back(static_cast<int>(c));
      continue;
    }
    used.push_back(clip);
    out.num_rows += static_cast<int>(clip.size() / kF);
  }
  if (out.num_rows == 0) {
    return make_error(ErrorCode::InvalidArgument, "", 0, 0, "no feature rows to compute HumanML3D's Mean/Std over");
  }
  for (const std::span<const float> clip : used) {
    for (size_t i = 0; i < clip.size(); ++i) sum[i % kF] += clip[i];
  }
  const double n = out.num_rows;
  std::vector<double> mean(kF), var(kF, 0.0);
  for (int d = 0; d < kF; ++d) mean[static_cast<size_t>(d)] = sum[static_cast<size_t>(d)] / n;
  for (const std::span<const float> clip : used) {
    for (size_t i = 0; i < clip.size(); ++i) {
      const double e = clip[i] - mean[i % kF];
      var[i % kF] += e * e;
    }
  }
  out.mean.resize(kF);
  out.std.resize(kF);
  for (int d = 0; d < kF; ++d) out.mean[static_cast<size_t>(d)] = static_cast<float>(mean[static_cast<size_t>(d)]);
  for (const HumanMl3dFeatureGroup& group : kHumanMl3dFeatureGroups) {
    double group_sum = 0.0;
    for (int d = group.begin; d < group.begin + group.size; ++d) group_sum += std::sqrt(var[static_cast<size_t>(d)] / n);
    const float group_std = static_cast<float>(group_sum / group.size);
    for (int d = group.begin; d < group.begin + group.size; ++d) out.std[static_cast<size_t>(d)] = group_std;
  }
  return out;
}

}  // namespace footfall::core
