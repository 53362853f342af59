// HumanML3D features (core/humanml3d.h): properties of the 263-value rows on synthetic
// clips. The comparison with HumanML3D's own scripts is tests/python/test_humanml3d.py.
#include "core/humanml3d.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace footfall::core {
namespace {

constexpr int kJ = kHumanMl3dJoints;
constexpr int kF = kHumanMl3dFeatures;

// A standing body in HumanML3D's joint order: facing +Z, its left on +X, feet on y = 0.
const std::array<Eigen::Vector3d, kJ> kRest = {{
    {0.0, 0.95, 0.0},    {0.09, 0.88, 0.0},   {-0.09, 0.88, 0.0},  {0.0, 1.05, 0.0},    {0.09, 0.50, 0.01},
    {-0.09, 0.50, 0.01}, {0.0, 1.18, 0.0},    {0.09, 0.08, -0.02}, {-0.09, 0.08, -0.02}, {0.0, 1.30, 0.0},
    {0.09, 0.0, 0.12},   {-0.09, 0.0, 0.12},  {0.0, 1.50, 0.0},    {0.07, 1.42, 0.0},   {-0.07, 1.42, 0.0},
    {0.0, 1.62, 0.03},   {0.18, 1.42, 0.0},   {-0.18, 1.42, 0.0},  {0.20, 1.15, 0.0},   {-0.20, 1.15, 0.0},
    {0.22, 0.90, 0.02},  {-0.22, 0.90, 0.02}}};

using PoseFn = std::function<Eigen::Vector3d(int frame, int joint)>;

std::vector<float> clip_of(int frames, const PoseFn& pose) {
  std::vector<float> out;
  for (int t = 0; t < frames; ++t) {
    for (int j = 0; j < kJ; ++j) {
      const Eigen::Vector3d p = pose(t, j);
      out.insert(out.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
    }
  }
  return out;
}

Eigen::Vector3d yawed(const Eigen::Vector3d& p, double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()) * p;
}

// A walk-like clip: the body drifts forward, bobs and turns slowly, the feet and hands
// swing. Frame 0 faces +Z exactly (hips and shoulders along X).
Eigen::Vector3d walk(int t, int j) {
  const double s = 0.1 * t;
  Eigen::Vector3d p = kRest[static_cast<size_t>(j)];
  if (j == 7 || j == 10) p.z() += 0.15 * std::sin(s);
  if (j == 8 || j == 11) p.z() -= 0.15 * std::sin(s);
  if (j >= 18) p.z() += 0.05 * std::sin(s + static_cast<double>(j));  // elbows, wrists
  p.y() += 0.02 * std::cos(2.0 * s);
  return yawed(p, 0.3 * std::sin(0.02 * t)) + Eigen::Vector3d(0.01 * t, 0.0, 0.04 * t);
}

HumanMl3dMotion features_of(const std::vector<float>& clip, const HumanMl3dOptions& options = {}) {
  auto r = compute_humanml3d(clip, static_cast<int>(clip.size() / (3 * kJ)), options);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r).value() : HumanMl3dMotion{};
}

float max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float d = 0.0f;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(HumanMl3d, GivesOneRowOf263ValuesPerPairOfFrames) {
  const HumanMl3dMotion m = features_of(clip_of(60, walk));
  EXPECT_EQ(m.num_rows, 59);
  EXPECT_EQ(m.features.size(), 59u * 263u);
  EXPECT_EQ(m.new_joints_m.size(), 59u * 22u * 3u);
  int group_total = 0;
  for (const HumanMl3dFeatureGroup& g : kHumanMl3dFeatureGroups) {
    EXPECT_EQ(g.begin, group_total);
    group_total += g.size;
  }
  EXPECT_EQ(group_total, kF);
}

TEST(HumanMl3d, RootRotationVelocityIsMinusHalfTheYawStepOfALeftTurn) {
  // Spinning in place at +omega about +Y (towards +X: the body's left), less than half a
  // turn. Away from the clip's ends the smoothed facing turns at the same rate.
  const double omega = 0.01;
  const HumanMl3dMotion m = features_of(
      clip_of(300, [&](int t, int j) -> Eigen::Vector3d { return yawed(kRest[static_cast<size_t>(j)], omega * t); }));
  for (int t = 90; t < 210; ++t) {
    const float* row = m.features.data() + static_cast<size_t>(t) * kF;
    EXPECT_NEAR(row[kHumanMl3dRootRotVel], -omega / 2.0, 1e-6) << "row " << t;
    EXPECT_NEAR(row[kHumanMl3dRootLinVel], 0.0, 1e-6);
    EXPECT_NEAR(row[kHumanMl3dRootLinVel + 1], 0.0, 1e-6);
  }
}

TEST(HumanMl3d, RootRotationVelocityFlipsSignWhereTheFacingPassesMinusZAsInHumanMl3d) {
  // HumanML3D takes r_rot as the shortest rotation to +Z without making it continuous, so
  // the row in which the facing crosses -Z (half a turn from frame 0) gets +omega/2.
  const double omega = 0.02;
  const HumanMl3dMotion m = features_of(
      clip_of(300, [&](int t, int j) -> Eigen::Vector3d { return yawed(kRest[static_cast<size_t>(j)], omega * t); }));
  const int crossing = static_cast<int>(std::numbers::pi / omega);  // frame 157
  int flipped = 0;
  for (int t = 90; t < 210; ++t) {
    const float v = m.features[static_cast<size_t>(t) * kF + kHumanMl3dRootRotVel];
    if (v > 0.0f) {
      ++flipped;
      EXPECT_EQ(t, crossing);
      EXPECT_NEAR(v, omega / 2.0, 1e-4);
    }
  }
  EXPECT_EQ(flipped, 1);
}

TEST(HumanMl3d, PlantedFootHasContactAndAFootMovingFasterThanTheThresholdHasNone) {
  // Everything still except the right foot, which slides 5 cm per frame along X
  // (0.0025 m^2 > 0.002); then right foot steps just below and above sqrt(0.002).
  const auto slide = [](double step_m) {
    return [step_m](int t, int j) -> Eigen::Vector3d {
      Eigen::Vector3d p = kRest[static_cast<size_t>(j)];
      if (j == 8 || j == 11) p.x() -= step_m * t;
      return p;
    };
  };
  for (const auto& [step, expected] : {std::pair{0.05, 0.0f}, std::pair{0.999 * std::sqrt(0.002), 1.0f},
                                       std::pair{1.001 * std::sqrt(0.002), 0.0f}}) {
    const HumanMl3dMotion m = features_of(clip_of(30, slide(step)));
    for (int t = 0; t < m.num_rows; ++t) {
      const float* c = m.features.data() + static_cast<size_t>(t) * kF + kHumanMl3dFootContact;
      EXPECT_EQ(c[0], 1.0f) << "left ankle, row " << t;
      EXPECT_EQ(c[1], 1.0f) << "left foot, row " << t;
      EXPECT_EQ(c[2], expected) << "right ankle, step " << step << ", row " << t;
      EXPECT_EQ(c[3], expected) << "right foot, step " << step << ", row " << t;
    }
  }
}

TEST(HumanMl3d, FeaturesDoNotDependOnWhereOrWhichWayTheClipStarts) {
  const std::vector<float> base = clip_of(120, walk);
  const HumanMl3dMotion a = features_of(base);
  const HumanMl3dMotion shifted = features_of(
      clip_of(120, [](int t, int j) -> Eigen::Vector3d { return walk(t, j) + Eigen::Vector3d(2.5, 0.75, -1.25); }));
  EXPECT_LT(max_abs_diff(a.features, shifted.features), 2e-5f);
  EXPECT_LT(max_abs_diff(a.new_joints_m, shifted.new_joints_m), 2e-5f);
  const HumanMl3dMotion turned = features_of(clip_of(120, [](int t, int j) -> Eigen::Vector3d { return yawed(walk(t, j), 1.0); }));
  EXPECT_LT(max_abs_diff(a.features, turned.features), 2e-5f);
  // ... but they do depend on the motion.
  const HumanMl3dMotion faster =
      features_of(clip_of(120, [](int t, int j) -> Eigen::Vector3d { return walk(t, j) + Eigen::Vector3d(0.0, 0.0, 0.01 * t); }));
  EXPECT_GT(max_abs_diff(a.features, faster.features), 5e-3f);
}

TEST(HumanMl3d, NewJointsAreTheClipOnTheFloorAtTheOriginFacingPlusZ) {
  // Lift the clip, move it and turn it; new_joints undo all three.
  const int frames = 80;
  const HumanMl3dMotion m = features_of(clip_of(frames, [](int t, int j) -> Eigen::Vector3d {
    return yawed(walk(t, j), -2.0) + Eigen::Vector3d(4.0, 0.3, 7.0);
  }));
  // The reference: the walk's own frames, moved so frame 0's root is at the XZ origin and
  // its lowest joint on y = 0 (walk() starts facing +Z).
  double floor = 1e9;
  for (int t = 0; t < frames; ++t) {
    for (int j = 0; j < kJ; ++j) floor = std::min(floor, walk(t, j).y());
  }
  const Eigen::Vector3d origin(walk(0, 0).x(), floor, walk(0, 0).z());
  double worst = 0.0;
  for (int t = 0; t < m.num_rows; ++t) {
    for (int j = 0; j < kJ; ++j) {
      const float* p = m.new_joints_m.data() + (static_cast<size_t>(t) * kJ + static_cast<size_t>(j)) * 3;
      worst = std::max(worst, (Eigen::Vector3d(p[0], p[1], p[2]) - (walk(t, j) - origin)).norm());
    }
  }
  EXPECT_LT(worst, 1e-4);
  // Row 3 is the pelvis height above the floor.
  EXPECT_NEAR(m.features[kHumanMl3dRootY], walk(0, 0).y() - floor, 1e-6);
}

TEST(HumanMl3d, UniformSkeletonOnOwnOffsetsChangesNothingAndOnDoubledOffsetsDoublesTheJoints) {
  const auto rigid = [](int t, int j) -> Eigen::Vector3d {
    return yawed(kRest[static_cast<size_t>(j)], 0.01 * t) + Eigen::Vector3d(0.0, 0.0, 0.03 * t);
  };
  const std::vector<float> clip = clip_of(60, rigid);
  const HumanMl3dMotion own = features_of(clip);
  HumanMl3dOptions options;
  options.uniform_skeleton = humanml3d_offsets(std::span<const float>(clip).first(3 * kJ));
  EXPECT_LT(max_abs_diff(own.features, features_of(clip, options).features), 2e-5f);

  for (Eigen::Vector3f& o : *options.uniform_skeleton) o *= 2.0f;
  const HumanMl3dMotion doubled = features_of(clip, options);
  std::vector<float> twice = own.new_joints_m;
  for (float& v : twice) v *= 2.0f;
  EXPECT_LT(max_abs_diff(doubled.new_joints_m, twice), 5e-5f);
}

TEST(HumanMl3d, OffsetsFollowHumanMl3dsRestDirections) {
  const std::vector<float> clip = clip_of(1, walk);
  const HumanMl3dOffsets o = humanml3d_offsets(clip);
  EXPECT_EQ(o[0], Eigen::Vector3f::Zero());
  // Left knee (4): its rest direction is -Y, its length the thigh's.
  const float thigh = static_cast<float>((kRest[4] - kRest[1]).norm());
  EXPECT_NEAR(o[4].y(), -thigh, 1e-6f);
  EXPECT_EQ(o[4].x(), 0.0f);
  // Left hip (1): +X.
  EXPECT_NEAR(o[1].x(), static_cast<float>((kRest[1] - kRest[0]).norm()), 1e-6f);
}

TEST(HumanMl3d, RefusesWhatItCannotEncode) {
  const std::vector<float> one = clip_of(1, walk);
  EXPECT_EQ(compute_humanml3d(one, 1).error().code, ErrorCode::InvalidArgument);
  std::vector<float> two = clip_of(2, walk);
  EXPECT_EQ(compute_humanml3d(two, 3).error().code, ErrorCode::InvalidArgument);
  two[10] = std::nanf("");
  EXPECT_EQ(compute_humanml3d(two, 2).error().code, ErrorCode::NonFinite);
  // HumanML3D writes NaN for these; Footfall refuses them.
  // The left knee on the left hip: a bone of zero length.
  const std::vector<float> coincident = clip_of(5, [](int, int j) -> Eigen::Vector3d { return kRest[static_cast<size_t>(j == 4 ? 1 : j)]; });
  EXPECT_EQ(compute_humanml3d(coincident, 5).error().code, ErrorCode::NonFinite);
  const std::vector<float> backwards = clip_of(5, [](int, int j) -> Eigen::Vector3d {
    const Eigen::Vector3d& p = kRest[static_cast<size_t>(j)];
    return Eigen::Vector3d(-p.x(), p.y(), -p.z());
  });
  const auto r = compute_humanml3d(backwards, 5);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::NonFinite);
  EXPECT_NE(r.error().message.find("frame 0"), std::string::npos) << r.error().message;
}

TEST(HumanMl3dStats, AveragesTheStdWithinEachGroupAndSkipsClipsWithNaN) {
  // Two clips, three rows: dim d holds d * row in clip A (rows 0, 1) and d * 2 in clip B.
  std::vector<float> a(2 * kF), b(kF), bad(kF, 0.0f);
  for (int d = 0; d < kF; ++d) {
    a[static_cast<size_t>(d)] = 0.0f;
    a[static_cast<size_t>(kF + d)] = static_cast<float>(d);
    b[static_cast<size_t>(d)] = static_cast<float>(2 * d);
  }
  bad[5] = std::nanf("");
  const std::vector<std::span<const float>> clips = {a, bad, b};
  const auto r = compute_humanml3d_stats(clips);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->num_rows, 3);
  EXPECT_EQ(r->skipped_clips, std::vector<int>{1});
  // Per dim: values 0, d, 2d: mean d, population std d * sqrt(2/3).
  const double k = std::sqrt(2.0 / 3.0);
  for (int d = 0; d < kF; ++d) EXPECT_FLOAT_EQ(r->mean[static_cast<size_t>(d)], static_cast<float>(d));
  for (const HumanMl3dFeatureGroup& g : kHumanMl3dFeatureGroups) {
    const double mean_d = g.begin + (g.size - 1) / 2.0;
    for (int d = g.begin; d < g.begin + g.size; ++d) {
      EXPECT_NEAR(r->std[static_cast<size_t>(d)], mean_d * k, 1e-4 * (1.0 + mean_d)) << "dim " << d;
    }
  }
  const std::vector<float> ragged(kF + 1);
  const std::vector<std::span<const float>> bad_size = {ragged};
  EXPECT_EQ(compute_humanml3d_stats(bad_size).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(compute_humanml3d_stats({}).error().code, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace footfall::core
