// The statistics of one clip retargeted onto one target body by one method: the record
// `footfall run` writes as OUT/<id>/<target>/<method>/stats.json (and keeps in clip.json
// for incremental runs, and summarises in summary.csv and report.md), `footfall retarget
// --stats` writes, and `footfall results` tabulates. Plain data, built here from the
// retargeting's result and metrics; io/report/stats_json.h defines its JSON form
// (docs/formats.md, "stats.json"). Units: metres, seconds, degrees where named.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "core/leg_chain.h"
#include "core/metrics.h"
#include "core/retarget.h"
#include "core/retarget_invariants.h"
#include "core/skeleton.h"

namespace footfall::core {

// The per-clip statistics of ClipMetrics: everything but the per-frame vectors.
struct MetricsSummary {
  int num_frames = 0;
  double frame_time_s = 0.0;
  double scale = 1.0;  // 1 for a source measured on its own
  FlagStats penetration, floating, sliding, drift;
  FlagStats distorted;  // frames with any flag
  QuantityStats penetration_m, floating_m, sliding_m_s, drift_m;
  PublishedMeasures published;
  std::optional<double> root_path_ratio;  // unset for a source, or a source path under 1 cm
  std::optional<double> foot_path_ratio;
  std::array<int, 2> contact_frames{};  // source frames with the foot planted, indexed by Side
};

MetricsSummary summarise_metrics(const ClipMetrics& metrics);

// Which clip went onto which body, named by the caller.
struct StatsSubject {
  std::string clip;          // clip id (`footfall run`: OUT/<id>); else the input's file stem
  std::string input;         // the source file: relative to its input root (run), as given (CLI)
  std::string input_sha256;  // of the source file's bytes
  std::string target_name;   // `footfall run`: the target's folder name
  std::string target_spec;   // how the target was given or resolved ("preset uniform-80: ...")
};

// What ContactLock's locks did over a clip (RetargetResult::legs): the lock's cost against
// limb-vector. Turn: the angle between a leg vector (hip -> ankle) and limb-vector's.
struct LockSummary {
  int leg_frames = 0;           // leg-frames with a lock (weight above 0)
  int held_leg_frames = 0;      // of those, fully held (weight 1)
  int released_frames = 0;      // frames with at least one lock released (foot out of reach)
  int released_leg_frames = 0;
  double max_turn_deg = 0.0;    // over the leg-frames with a lock; 0 elsewhere by construction
  double p99_turn_deg = 0.0;    // 99th percentile over those leg-frames (linear interpolation)
};

LockSummary summarise_lock(const RetargetResult& result);

struct RetargetStats {
  StatsSubject subject;
  RetargetMethod method = RetargetMethod::LimbVector;
  std::optional<GroundMatch> ground_match;  // step f's rule: methods that solve the legs, unset otherwise
  double ground_height_m = 0.0;  // the plane retargeting and metrics scaled about
  double scale = 1.0;            // Eq. 1: target leg length / source leg length
  double ground_delta_m = 0.0;   // Eq. 6 delta added to the root height (limb-vector only)
  int unreachable_frames = 0;    // frames with at least one leg clamped in step d
  double source_leg_m = 0.0;     // mean of left and right thigh + shin, source skeleton
  double target_leg_m = 0.0;     // the same on the retargeted skeleton
  MetricsSummary source;         // the source on its own, against its floor
  MetricsSummary retarget;       // the result against the scaled source
  InvariantSummary invariants;
  std::optional<LockSummary> lock;  // ContactLock only
};

// The record of one retargeting. subject names it. options: those the result was made
// with (method, ground match for the methods that solve the legs, ground height). source and legs: the source skeleton and its leg chains (result.skeleton has
// its topology). source_metrics: the source on its own; metrics: the result against the
// scaled source; invariants: measure_invariants(...).summary of the result.
RetargetStats summarise_retarget(StatsSubject subject, const RetargetOptions& options, const Skeleton& source,
                                 const LegChains& legs, const RetargetResult& result,
                                 const ClipMetrics& source_metrics, const ClipMetrics& metrics,
                                 const InvariantSummary& invariants);

// The method's label in summary.csv and report.md, as `footfall run` names its method
// folders: the method, then "-<ground match>" when it has one (limb-vector-robust, copy).
std::string method_label(RetargetMethod method, std::optional<GroundMatch> ground_match);
std::string method_label(const RetargetStats& stats);

}  // namespace footfall::core
