#include "core/floor.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace footfall::core {
namespace {

// Linear-interpolated percentile p in [0, 1] of v (v is reordered).
double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  const double t = pos - static_cast<double>(lo);
  return v[lo] + t * (v[hi] - v[lo]);
}

// The estimate from the height of joint j in frame f, height(f, j), for the given frames.
template <class Height>
FloorEstimate floor_from(int frames, const LegChains& legs, const FloorOptions& options, Height height) {
  FloorEstimate out;
  out.frames = frames;
  if (frames <= 0) return out;
  const double p = std::clamp(options.percentile, 0.0, 1.0);

  const std::vector<int> points = floor_points(legs);
  std::vector<double> frame_min(static_cast<size_t>(frames));
  std::array<std::vector<double>, 2> ankle, tip;
  for (int side = 0; side < 2; ++side) {
    ankle[static_cast<size_t>(side)].reserve(frame_min.size());
    tip[static_cast<size_t>(side)].reserve(frame_min.size());
  }
  double minimum = std::numeric_limits<double>::infinity();
  for (int f = 0; f < frames; ++f) {
    double low = std::numeric_limits<double>::infinity();
    for (int j : points) low = std::min(low, height(f, j));
    frame_min[static_cast<size_t>(f)] = low;
    minimum = std::min(minimum, low);
    for (int side = 0; side < 2; ++side) {
      const LegChain& c = legs.legs[static_cast<size_t>(side)];
      ankle[static_cast<size_t>(side)].push_back(height(f, c.ankle));
      tip[static_cast<size_t>(side)].push_back(height(f, c.toe_tip >= 0 ? c.toe_tip : c.ankle));
    }
  }
  out.height_m = percentile(frame_min, p);
  out.minimum_m = minimum;
  for (size_t side = 0; side < 2; ++side) {
    out.ankle_low_m[side] = percentile(ankle[side], p);
    out.toe_tip_low_m[side] = percentile(tip[side], p);
  }
  return out;
}

}  // namespace

std::vector<int> floor_points(const LegChains& legs) {
  std::vector<int> points;
  for (const LegChain& c : legs.legs) {
    for (int j : {c.ankle, c.toe, c.toe_tip}) {
      if (j >= 0 && std::find(points.begin(), points.end(), j) == points.end()) points.push_back(j);
    }
  }
  return points;
}

FloorEstimate estimate_floor(const Skeleton& skeleton, const GlobalPoses& poses, const LegChains& legs,
                             const FloorOptions& options) {
  assert(poses.num_joints == skeleton.num_joints());
  (void)skeleton;
  for (const LegChain& c : legs.legs) {
    assert(c.ankle >= 0 && c.ankle < poses.num_joints && c.toe_tip < poses.num_joints);
    (void)c;
  }
  return floor_from(poses.num_frames, legs, options, [&](int f, int j) { return poses.position(f, j).y(); });
}

FloorEstimate estimate_floor(const JointTracks& tracks, const LegChains& legs, const FloorOptions& options) {
  std::vector<int> slot_of;  // joint -> slot, for the floor points
  for (int j : floor_points(legs)) {
    if (static_cast<size_t>(j) >= slot_of.size()) slot_of.resize(static_cast<size_t>(j) + 1, -1);
    slot_of[static_cast<size_t>(j)] = tracks.slot(j);
    assert(slot_of[static_cast<size_t>(j)] >= 0);
  }
  return floor_from(tracks.num_frames, legs, options,
                    [&](int f, int j) { return tracks.position(f, slot_of[static_cast<size_t>(j)]).y(); });
}

double estimate_floor_height_m(const Skeleton& skeleton, const GlobalPoses& poses, const LegChains& legs) {
  return estimate_floor(skeleton, poses, legs).height_m;
}

}  // namespace footfall::core
