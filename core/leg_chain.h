// Leg chains: for each side, the hip, knee, ankle and toe joints and the toe tip.
//
// The lower-limb vector of the method runs from the hip to the ankle (the ankle stands for
// the heel). The toe tip is the end site below the toe joint, or the toe joint itself when
// it has no end site; skeletons without a toe joint use the ankle's end site.
#pragma once

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/skeleton.h"

namespace footfall::core {

enum class Side { Left = 0, Right = 1 };

struct LegChain {
  int hip = -1;      // thigh root (BVH LeftUpLeg, ASF lfemur)
  int knee = -1;     // BVH LeftLeg, ASF ltibia
  int ankle = -1;    // BVH LeftFoot, ASF lfoot
  int toe = -1;      // BVH LeftToeBase, ASF ltoes; -1 when the skeleton has none
  int toe_tip = -1;  // end site below the toe (or the toe, or the ankle's end site)
};

struct LegChains {
  std::array<LegChain, 2> legs;  // indexed by Side
  const LegChain& left() const { return legs[0]; }
  const LegChain& right() const { return legs[1]; }
  const LegChain& leg(Side side) const { return legs[static_cast<size_t>(side)]; }
};

// Joint-name overrides: role ("left.hip", "left.knee", "left.ankle", "left.toe",
// "left.toe_tip", "right.hip", ...) to joint name. Roles not given are detected by name.
// "left.toe" (or "right.toe") mapped to the empty string says the leg has no toe joint.
using LegJointMap = std::map<std::string, std::string>;
// Every role a LegJointMap may name (configs' `joint_map:` keys, --map ROLE=JOINT).
inline constexpr std::array<std::string_view, 10> kLegJointRoles = {
    "left.hip",  "left.knee",  "left.ankle",  "left.toe",  "left.toe_tip",
    "right.hip", "right.knee", "right.ankle", "right.toe", "right.toe_tip"};

// Finds hip, knee, ankle, toe and toe tip on each side.
//
// Detection by name: each joint name is split into lower-case tokens (at '_', '-', '.',
// ' ', digits and camelCase boundaries; anything up to a ':' or '|' namespace separator is
// dropped). Side markers are "left"/"l"/"lft"/"lt" and "right"/"r"/"rgt"/"rt", as their
// own token or glued to the front of a part word ("lfemur", "rfoot", "leftupleg"). Part
// words (one token, or adjacent tokens read together, e.g. "Up"+"Leg" = "upleg"):
//   hip:   upleg, upperleg, thigh, femur, hip, legupper
//   knee:  leg, lowerleg, lowleg, shin, knee, tibia, calf, shank, leglower
//   ankle: foot, ankle
//   toe:   toe, toes, toebase, ball
// The longest part word in a name decides its role, so "LeftUpLeg" is a hip, not a knee.
// Names with "end", "nub", "twist", "roll", "ik", "pole", "target" or "helper" never take a
// role; nor do end sites (except as toe tips).
// Topology: a chain is accepted when knee is a child of hip, ankle a child of knee and toe
// (when present) a child of ankle, all on the same side. That rejects pelvis joints such as
// CMU's LHipJoint (whose child is the thigh, not a knee) or Daz's lButtock.
// Toe tip: the first end-site child of the toe, else the toe itself; with no toe, the first
// end-site child of the ankle, else the ankle.
//
// Mapped roles are taken as given (a name not in the skeleton -> ErrorCode::Mapping naming
// it; an unknown role key -> Mapping). Roles left unmapped are inferred from the mapped ones
// along the hierarchy (knee = parent of a mapped ankle, ankle = the ankle-named or only
// child of a mapped knee, ...) or, failing that, taken from name detection. A mapped chain
// only needs each joint to be a descendant of the previous one (twist joints in between are
// allowed). Failure -> ErrorCode::LegNotFound with a message saying which side and role was
// not found.
Result<LegChains> find_leg_chains(const Skeleton& skeleton, const LegJointMap& map = {});

// Rest lengths of one leg in skeleton units, from OFFSET norms summed along the hierarchy,
// so they do not depend on the rest pose pointing along any axis (Bandai Namco offsets run
// along each joint's local X).
struct LegLengths {
  double thigh = 0.0;  // hip -> knee
  double shin = 0.0;   // knee -> ankle
  double foot = 0.0;   // ankle -> toe tip (through the toe), or ankle -> toe; 0 if neither
  double leg() const { return thigh + shin; }
};
// Precondition: chain indices valid for skeleton, each joint a descendant of the previous
// (as find_leg_chains returns them); asserted.
LegLengths leg_lengths(const Skeleton& skeleton, const LegChain& chain);
// Mean of the left and right thigh + shin lengths (the method's l, Eq. 1).
double mean_leg_length(const Skeleton& skeleton, const LegChains& legs);

// The tokens detection reads from a name ("LeftUpLeg" -> {"left", "up", "leg"}); exposed
// for tests and for the conventions document.
std::vector<std::string> tokenize_joint_name(std::string_view name);

}  // namespace footfall::core
