// Retargeting a clip onto a skeleton of the same topology with other bone lengths.
//
// Four methods behind one entry point, retarget():
//   Copy        step a only: joint rotations and the root translation copied unchanged.
//   RootScale   steps a + c: rotations copied, root translation scaled by `scale` (Eq. 2).
//   LimbVector  all six steps of lower-limb-vector retargeting (Qu et al. 2012; see
//               /work/shared/ALGORITHM.md and docs/method.md).
//   ContactLock LimbVector, then each foot held still while the source has it planted
//               (beyond the paper; see "Contact-lock" below and docs/method.md).
// Every step is also a public function of its own, named after what it does, so it can be
// tested and reused alone; retarget() calls them in order.
//
// Spaces and units: clips arrive normalised (metres, Y up, the ground is the plane
// y = ground_height_m). Positions are world space in metres, rotations unit quaternions
// (local = relative to the parent joint, global = world).
//
// Root translation carriers: joint 0 is always one; any other joint with translation
// channels whose translation varies over the clip (by more than kCarrierTolerance_m) is one
// too, e.g. Bandai Namco's Hips below a static joint_Root. Carriers keep the source's
// translation in step a and have their *world* position scaled in step c, so the body
// moves the same way whichever joint carries the motion. Joints with static translation
// channels are ordinary bones.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/clip.h"
#include "core/contacts.h"
#include "core/error.h"
#include "core/kinematics.h"
#include "core/schema.h"
#include "core/leg_chain.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace footfall::core {

enum class RetargetMethod { Copy, RootScale, LimbVector, ContactLock };

// How step f (Eq. 6) compares toe heights.
//   Paper   delta = min_i(D_i) - min_i(D'_i), literally.
//   Robust  delta = Q_p(D) - Q_p(D'), Q_p the p-quantile (p = robust_percentile, linear
//           interpolation between order statistics). A few glitch frames (fewer than
//           p * frames) cannot move the whole clip up or down.
enum class GroundMatch { Paper, Robust };

// Spellings (configs, --method, --ground-match, output folders, the Python API): copy |
// root-scale | limb-vector | contact-lock; paper | robust. The one list of methods.
inline constexpr EnumName<RetargetMethod> kRetargetMethodNames[] = {{RetargetMethod::Copy, "copy"},
                                                                    {RetargetMethod::RootScale, "root-scale"},
                                                                    {RetargetMethod::LimbVector, "limb-vector"},
                                                                    {RetargetMethod::ContactLock, "contact-lock"}};
inline constexpr EnumName<GroundMatch> kGroundMatchNames[] = {{GroundMatch::Paper, "paper"},
                                                              {GroundMatch::Robust, "robust"}};
inline std::string_view method_name(RetargetMethod m) { return enum_name<RetargetMethod>(kRetargetMethodNames, m); }
inline std::string_view ground_match_name(GroundMatch g) { return enum_name<GroundMatch>(kGroundMatchNames, g); }
// Whether a method solves the legs (steps d-f), and so has a ground match (step f):
// limb-vector and contact-lock.
constexpr bool solves_legs(RetargetMethod m) {
  return m == RetargetMethod::LimbVector || m == RetargetMethod::ContactLock;
}

struct RetargetOptions {
  RetargetMethod method = RetargetMethod::LimbVector;
  GroundMatch ground_match = GroundMatch::Robust;
  double ground_height_m = 0.0;     // the constraint plane y = ground_height_m
  bool anchor_first_frame = false;  // scale horizontally about frame 0's root, not the origin
  // Robust ground rule: the quantile of the per-frame lowest toe heights that is matched,
  // as a fraction in [0, 1]. 0.05 = the 5th percentile: in a walk that is a stance height,
  // and up to ~5 % of the frames may glitch without effect. 0 is the Paper rule.
  double robust_percentile = 0.05;
  // ContactLock: frames over which a lock blends in before its contact phase and out after
  // it (see "contact-lock" below). 0 switches it on and off at once. At most
  // kMaxLockBlendFrames.
  int lock_blend_frames = 8;
};
inline constexpr int kMaxLockBlendFrames = 100000;

// Relative translations below this (metres) count as static when finding carriers.
constexpr double kCarrierTolerance_m = 1e-6;

// Outcome of step d for one leg in one frame.
struct LegFrameState {
  bool reachable = true;            // false: the leg vector had to be clamped (d'_i out of reach)
  double requested_length_m = 0.0;  // d'_i = scale * d_i (Eq. 3); 0 for Copy and RootScale
  double achieved_length_m = 0.0;   // the clamped length the leg was given
  // ContactLock (0 / false for the other methods):
  double lock_weight = 0.0;    // how far the foot is locked: 0 = limb-vector's pose, 1 = held
  double lock_turn_deg = 0.0;  // angle between this leg vector (hip -> ankle) and limb-vector's
  bool lock_released = false;  // the locked foot was out of the leg's reach: limb-vector's pose kept
};

struct RetargetResult {
  Skeleton skeleton;   // the target skeleton (same topology as the source)
  Motion motion;       // the retargeted motion on `skeleton`
  double scale = 1.0;  // Eq. 1, computed for every method
  double ground_delta_m = 0.0;  // Eq. 6 delta added to the root height (LimbVector only)
  // Per frame, indexed by Side. Copy and RootScale do not solve legs: all reachable.
  std::vector<std::array<LegFrameState, 2>> legs;
  int unreachable_frames = 0;   // frames with at least one unreachable leg
  int lock_released_frames = 0;  // ContactLock: frames with at least one lock released
  std::vector<int> root_carriers;  // see find_root_carriers

  bool reachable(int frame, Side side) const {
    return legs[static_cast<size_t>(frame)][static_cast<size_t>(side)].reachable;
  }
};

// Retargets source onto target.
// target: same topology as source.skeleton (same joint count, parents, end sites and
// channel lists, in the same order; names are not compared), other offsets.
// legs: the leg chains of that topology (indices valid in both skeletons).
// Errors (InvalidArgument unless noted): topology mismatch; a leg joint missing
// (LegNotFound) or not chained hip -> knee -> ankle by direct parenthood, a toe tip not
// below its ankle, the two legs sharing joints; a leg of zero length (thigh + shin) on
// either skeleton; a non-finite ground height, a percentile outside [0, 1], a lock blend
// outside [0, kMaxLockBlendFrames].
// Unreachable legs are not errors: see RetargetResult::legs.
Result<RetargetResult> retarget(const Clip& source, const LegChains& legs, const Skeleton& target,
                                const RetargetOptions& options = {});

// A run of frames [begin, end) in which a foot point of the source is in contact.
struct ContactPhase {
  int begin = 0;
  int end = 0;
  bool operator==(const ContactPhase&) const = default;
};

// Contact phases of one foot: of its heel (the ankle point, FootPoint::Ankle) and of its
// toe (the toe joint, or the toe tip where the leg has none; toe_joint, -1 if neither).
struct FootPhases {
  std::vector<ContactPhase> heel, toe;
  int toe_joint = -1;
  bool operator==(const FootPhases&) const = default;
};

// What steps d-f need of a source clip whatever the target: the source side of the
// method's kinematics. prepare_limb_vector_source computes it once per clip, so a clip
// retargeted to many targets pays for the source's forward kinematics once (as its contacts
// are detected once). World space, metres. (The hinge hints for straight legs are not here:
// retarget_into sums them from the source motion only if some leg needs one: solve_leg_ik
// in core/leg_ik.h asks for its hint only for a straight leg.)
struct LimbVectorSource {
  int num_frames = 0;
  std::vector<int> root_carriers;                  // find_root_carriers
  std::vector<std::array<Eigen::Vector3d, 2>> leg_vector_m;     // [frame][side]: ankle - hip
  std::vector<std::array<Eigen::Quaterniond, 2>> ankle_global;  // [frame][side]
  std::vector<double> lowest_toe_y_m;  // [frame]: the lower toe point's y (D + ground height)
  // ContactLock's share, from the source's contacts (set_contact_phases). Without it,
  // retarget_into detects the contacts itself (see ContactLock below).
  bool has_contact_phases = false;
  std::array<FootPhases, 2> contact_phases;  // indexed by Side
};

// Fills *out for source and legs, reusing its storage.
// Precondition: validate_retarget_input(source.skeleton, <any target>, legs) passes.
void prepare_limb_vector_source(const Clip& source, const LegChains& legs, LimbVectorSource* out);
// The same from the source's global poses that the caller already has (the pipeline computes
// them once per clip for the contacts and the metrics), so the source's forward kinematics
// is not done twice; the result equals the other overload's bit for bit (same arithmetic).
// Precondition: source_poses = forward_kinematics(source.skeleton, source.motion).
void prepare_limb_vector_source(const Clip& source, const LegChains& legs, const GlobalPoses& source_poses,
                                LimbVectorSource* out);
// The same from packed tracks of those poses (gather_tracks or forward_kinematics_tracks),
// holding at least limb_vector_source_joints(legs) (asserted): the same result bit for bit,
// reading contiguous memory (see JointTracks).
void prepare_limb_vector_source(const Clip& source, const LegChains& legs, const JointTracks& source_tracks,
                                LimbVectorSource* out);
// The joints whose globals prepare_limb_vector_source and measure_invariants_into
// (core/retarget_invariants.h) read: both hips, ankles and toe points (the toe tip, or the
// ankle where a leg has none), then both knees.
std::vector<int> limb_vector_source_joints(const LegChains& legs);

// Caller-owned scratch for retarget_into: buffers kept between calls. Contents are
// meaningless between calls; one per thread.
// ContactLock's working values for one leg in one frame (RetargetScratch).
struct LockFrame {
  bool in_phase = false;                              // in a heel or toe phase of this foot
  bool in_window = false;                             // in a phase of this foot or its blend
  Eigen::Vector3d ankle_m = Eigen::Vector3d::Zero();  // limb-vector's ankle, world
  Eigen::Vector3d foot_m = Eigen::Vector3d::Zero();   // limb-vector's toe - ankle, world
  double heel_weight = 0.0, toe_weight = 0.0, yaw_weight = 0.0;  // each lock's weight
  Eigen::Vector2d heel_move_m = Eigen::Vector2d::Zero();  // the heel lock's move (x, z), weighted
  Eigen::Vector2d toe_move_m = Eigen::Vector2d::Zero();   // the toe lock's move (x, z), weighted
  double yaw_rad = 0.0;                               // the lock's turn of the foot about +Y
  Eigen::Vector2d shift_m = Eigen::Vector2d::Zero();  // the ankle's move (x, z), both locks
  double weight = 0.0;                                // LegFrameState::lock_weight
};

struct RetargetScratch {
  LimbVectorSource source;  // used when no prepared source is given
  std::vector<double> source_heights_m;
  std::vector<double> target_heights_m;
  std::vector<double> quantile;
  std::vector<Eigen::Vector3d> pose_increments_m;  // see retarget_into's tracks
  std::vector<std::array<LockFrame, 2>> lock;       // ContactLock, [frame][side]
  std::array<FootPhases, 2> phases;                 // ContactLock without prepared phases
};

// retarget() into a caller-owned result, for a worker that retargets many clips or targets:
// the storage of *out (and of *scratch, when given) is reused, so once it has held a clip of
// this size no call allocates per frame. prepared: prepare_limb_vector_source(source, legs)
// made by the caller and shared by all targets of the clip (read only, so threads may share
// it), or null to compute it here. The result equals retarget()'s exactly (same steps, same
// arithmetic: steps d, e and f run as one pass over the frames). On error *out is left in an
// unspecified but valid state. out must not be null; scratch may be.
// tracks (optional): also fills it with forward_kinematics_tracks(out->skeleton, out->motion,
// tracked_joints, tracks), bit for bit, mostly from transforms the pass computes anyway: for
// measure_retarget_into, pass metric_joints (core/metrics.h).
// ContactLock: the limb-vector pass, then the lock's pass over the frames of contact phases
// (see "contact-lock" below); frames outside every phase are limb-vector's bit for bit.
Status retarget_into(const Clip& source, const LegChains& legs, const Skeleton& target,
                     const RetargetOptions& options, RetargetResult* out,
                     RetargetScratch* scratch = nullptr, const LimbVectorSource* prepared = nullptr,
                     std::span<const int> tracked_joints = {}, JointTracks* tracks = nullptr);

// The checks retarget() makes on its skeletons and legs, as a Status (file = "" ).
Status validate_retarget_input(const Skeleton& source, const Skeleton& target, const LegChains& legs);

// ---- the steps ------------------------------------------------------------------------

// Root translation carriers of a clip, ascending (joint 0 first; see the file comment).
std::vector<int> find_root_carriers(const Skeleton& skeleton, const Motion& motion);

// Step a: the source's local rotations on the target skeleton. Carriers keep the source
// translation; every other joint takes the target's offset (plus any static difference
// the source had between its translation and its own offset).
// Precondition: same topology (validate_retarget_input).
Motion copy_rotations(const Skeleton& source_skeleton, const Motion& source, const Skeleton& target,
                      std::span<const int> carriers);

// Rest length of a leg: |knee offset| + |ankle offset| (thigh + shin), skeleton units.
double leg_length_m(const Skeleton& skeleton, const LegChain& leg);

// Step b, Eq. 1: scale = l_target / l_source with l the mean of the left and right leg
// lengths. Precondition: the source legs have non-zero length (else returns 0).
double compute_scale(const Skeleton& source, const Skeleton& target, const LegChains& legs);

// Step c, Eq. 2 (which telescopes to r'_i = scale * r_i): every carrier's world position
// is scaled about the anchor (x_a, ground_height_m, z_a); (x_a, z_a) = (0, 0), or the
// first frame's root (the deepest carrier of the chain from joint 0) with
// anchor_first_frame. The floor stays the floor. Rotations are untouched.
void scale_root_translation(const Skeleton& skeleton, std::span<const int> carriers, double scale,
                            const RetargetOptions& options, Motion* motion);

// Step d, Eq. 3-5: per frame and leg, the target ankle is put at h'_i + scale * L_i with
// L_i = source ankle - source hip and h'_i the hip of `motion` (after steps a and c), by
// solve_leg_ik with the copied knee as the pole. The hinge hint for straight legs is the
// source's mean knee hinge axis in the thigh's frame. Only hip and knee locals change.
std::vector<std::array<LegFrameState, 2>> solve_leg_vectors(const Skeleton& source_skeleton,
                                                            const Motion& source,
                                                            const Skeleton& target,
                                                            const LegChains& legs, double scale,
                                                            Motion* motion);

// Step e: each ankle's local rotation is set so its global rotation equals the source
// ankle's in the same frame. Toes and other children of the ankle keep their locals.
void restore_foot_orientation(const Skeleton& source_skeleton, const Motion& source,
                              const Skeleton& target, const LegChains& legs, Motion* motion);

// D_i of Eq. 6: per frame, the lowest height above the ground (y - ground_height_m,
// signed: negative below the plane) of the two toe tips (LegChain::toe_tip, or the ankle
// when a leg has no toe tip).
std::vector<double> lowest_toe_heights_m(const Skeleton& skeleton, const Motion& motion,
                                         const LegChains& legs, double ground_height_m);

// Eq. 6 delta from D (source) and D' (target) per frame; see GroundMatch. Empty input: 0.
// percentile is clamped to [0, 1]; Paper ignores it.
double ground_delta_m(std::span<const double> source_heights_m, std::span<const double> target_heights_m,
                      GroundMatch rule, double percentile);

// Step f: computes D and D', the delta, and adds it to the root height (joint 0's
// translation y) in every frame. Returns the delta in metres.
double match_ground(const Skeleton& source_skeleton, const Motion& source, const Skeleton& target,
                    const LegChains& legs, const RetargetOptions& options, Motion* motion);

// ---- contact-lock (beyond the paper) ----------------------------------------------------
//
// Limb-vector keeps the source's heel path, scaled, and so its foot skating too. ContactLock
// runs limb-vector, then holds each foot still while the source has it planted:
//  - Phases: per foot, the runs of frames in which the source's heel (ankle point) is in
//    contact and those in which its toe is, by the contact rule of core/contacts.h; a foot
//    phase is a run of frames in which either is.
//  - Three locks per foot, each a value held over each of its phases:
//      yaw:  over a foot phase, the foot's global orientation is turned about +Y, about the
//            ankle, to the phase's mean heading (the direction of the sum of the horizontal
//            ankle -> toe vectors; heading = the horizontal direction of ankle -> toe);
//      heel: over a heel phase, the ankle is held in the ground plane (x, z) at the mean of
//            limb-vector's ankle over the phase;
//      toe:  over a toe phase, the toe likewise, at the mean of limb-vector's toe after the yaw.
//    Heights stay limb-vector's, so a lock cannot push a foot into the floor or lift it.
//  - A lock's move in frame f of a phase is held - value(f). Over the R blend frames after
//    the phase (k = 1..R frames past its last frame, u = k / (R + 1)) the move is
//    m (1 - lock_blend_weight(u)) + (R + 1) d u (1 - u)^2, with m the move in the phase's
//    last frame and d its change over the last two frames (the lock's weight there is
//    1 - lock_blend_weight(u)); before the phase the same from its first two frames.
//    R = lock_blend_frames. Phases of a lock at most R frames apart are one phase (the foot
//    that leaves the ground for so short a time is held through), so a blend never reaches
//    into another phase; blends of two phases may overlap. Move and velocity are continuous
//    where a blend meets its phase (the blend weight has zero slope at both ends), so the
//    foot has no step in position or velocity; its catching up with limb-vector falls after
//    the source's contact ends (or before it begins), when the foot is off the ground.
//    Outside every phase and blend the pose is limb-vector's, bit for bit; so is a clip
//    whose planted feet do not move (every move is 0).
//  - Where heel and toe are both held (a flat foot), with weights w_h, w_t and weighted moves
//    m_h, m_t, the ankle moves by (1 - (1 - w_h)(1 - w_t)) (m_h + m_t) / (w_h + w_t): the
//    mean of the two moves when both are held, either one alone, C1 between.
//  - The leg reaches the moved ankle by solve_leg_ik from limb-vector's leg (its knee is the
//    pole, so the knee stays in the plane the source's knee bent in); the ankle's local
//    rotation gives the foot the turned orientation. The root is untouched (steps c and f
//    are limb-vector's).
//  - A moved ankle out of the leg's reach: the lock gives way as far as the leg needs (the
//    ankle goes as far towards the held position as the leg reaches, on the line from
//    limb-vector's ankle), and the frame is flagged (LegFrameState::lock_released).
// Contacts: LimbVectorSource::contact_phases when the prepared source has them (the
// pipeline sets them from the contacts its metrics use); otherwise retarget_into detects
// them on the source with the default MetricThresholds against estimate_floor's floor, as
// pipeline::load_clip and the metrics do by default. Phases of a point are ascending and
// disjoint (as contact_phases gives them).

// The contact phases of both feet (indexed by Side) from a source's contacts.
std::array<FootPhases, 2> contact_phases(const FootContacts& contacts);
// Sets source->contact_phases = contact_phases(contacts) and has_contact_phases.
void set_contact_phases(const FootContacts& contacts, LimbVectorSource* source);

// The blend of a lock: S(u) = 6u^5 - 15u^4 + 10u^3 for u in [0, 1], 0 below, 1 above. C2:
// value, slope and curvature continuous, slope and curvature 0 at both ends.
double lock_blend_weight(double u);

}  // namespace footfall::core
