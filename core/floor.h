// Floor estimate: the height of the ground a clip's feet stand on.
//
// Input is a normalised clip's global poses (metres, Y-up). The foot points are each leg's
// ankle, toe (when there is one) and toe tip. The estimate is a low percentile (default the
// 2nd) of the per-frame minimum foot-point height, not the minimum, so a few glitch frames
// (a foot popping below the floor) do not drag it down.
//
// What it measures is the level the lowest foot points reach, which is not exactly the
// physical floor: in CMU clips one foot's toe tip can sit 4-6 cm below the other's contact
// height (marker placement), and the estimate follows the lower one; Bandai Namco toe end
// sites have zero length (the tip is the toe joint, inside the foot) and never come within
// about 5.7 cm of the floor, so there the estimate is that much above the sole. The method
// (step f) compares source and target the same way, so the offset cancels there; a caller
// that needs the true floor sets it in the configuration.
#pragma once

#include <array>
#include <vector>

#include "core/kinematics.h"
#include "core/leg_chain.h"
#include "core/skeleton.h"

namespace footfall::core {

struct FloorOptions {
  double percentile = 0.02;  // in [0, 1]; 0 = the minimum
};

struct FloorEstimate {
  double height_m = 0.0;      // the estimate (the chosen percentile of per-frame minima)
  double minimum_m = 0.0;     // the lowest foot point over the whole clip, for comparison
  // Per side (indexed by Side), the same percentile of each point's own height: how low
  // the ankle and the toe tip get. Shows e.g. one CMU toe tip sitting lower than the other.
  std::array<double, 2> ankle_low_m{0.0, 0.0};
  std::array<double, 2> toe_tip_low_m{0.0, 0.0};
  int frames = 0;
};

// Preconditions: poses.num_joints == skeleton.num_joints(), chain indices valid (asserted).
// A clip with no frames gives all zeros. percentile is clamped to [0, 1]. Percentiles
// interpolate linearly between sorted values, so with fewer than about 1/percentile frames
// the estimate approaches the minimum.
FloorEstimate estimate_floor(const Skeleton& skeleton, const GlobalPoses& poses, const LegChains& legs,
                             const FloorOptions& options = {});

// The same from tracks of the foot points only (forward_kinematics_tracks or gather_tracks of
// floor_points(legs)), without a whole clip's poses: bit for bit the estimate of the poses
// the tracks come from. Precondition: tracks has a slot for every floor point (asserted).
FloorEstimate estimate_floor(const JointTracks& tracks, const LegChains& legs, const FloorOptions& options = {});

// The foot points the estimate reads: each leg's ankle, toe and toe tip, where present, distinct.
std::vector<int> floor_points(const LegChains& legs);

// estimate_floor(...).height_m with the default options.
double estimate_floor_height_m(const Skeleton& skeleton, const GlobalPoses& poses, const LegChains& legs);

}  // namespace footfall::core
