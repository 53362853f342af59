#include "core/clip_stats.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace footfall::core {

MetricsSummary summarise_metrics(const ClipMetrics& m) {
  MetricsSummary s;
  s.num_frames = m.num_frames;
  s.frame_time_s = m.frame_time_s;
  s.scale = m.scale;
  s.penetration = m.penetration;
  s.floating = m.floating;
  s.sliding = m.sliding;
  s.drift = m.drift;
  s.distorted = m.distorted;
  s.penetration_m = m.penetration_m;
  s.floating_m = m.floating_m;
  s.sliding_m_s = m.sliding_m_s;
  s.drift_m = m.drift_m;
  s.published = m.published;
  s.root_path_ratio = m.root_path_ratio;
  s.foot_path_ratio = m.foot_path_ratio;
  // Default-constructed metrics (no frames) have no contact storage to count.
  if (m.contacts.num_frames > 0) s.contact_frames = {m.contacts.foot_frames(0), m.contacts.foot_frames(1)};
  return s;
}

LockSummary summarise_lock(const RetargetResult& result) {
  LockSummary s;
  s.released_frames = result.lock_released_frames;
  std::vector<double> turns;
  for (const auto& frame : result.legs) {
    for (const LegFrameState& leg : frame) {
      s.released_leg_frames += leg.lock_released ? 1 : 0;
      if (!(leg.lock_weight > 0.0)) continue;
      ++s.leg_frames;
      s.held_leg_frames += leg.lock_weight == 1.0 ? 1 : 0;
      turns.push_back(leg.lock_turn_deg);
    }
  }
  if (!turns.empty()) {
    s.max_turn_deg = *std::max_element(turns.begin(), turns.end());
    s.p99_turn_deg = percentile_in_place(&turns, 99.0);
  }
  return s;
}

RetargetStats summarise_retarget(StatsSubject subject, const RetargetOptions& options, const Skeleton& source,
                                 const LegChains& legs, const RetargetResult& result,
                                 const ClipMetrics& source_metrics, const ClipMetrics& metrics,
                                 const InvariantSummary& invariants) {
  RetargetStats s;
  s.subject = std::move(subject);
  s.method = options.method;
  if (solves_legs(options.method)) s.ground_match = options.ground_match;
  if (options.method == RetargetMethod::ContactLock) s.lock = summarise_lock(result);
  s.ground_height_m = options.ground_height_m;
  s.scale = result.scale;
  s.ground_delta_m = result.ground_delta_m;
  s.unreachable_frames = result.unreachable_frames;
  s.source_leg_m = mean_leg_length(source, legs);
  s.target_leg_m = mean_leg_length(result.skeleton, legs);
  s.source = summarise_metrics(source_metrics);
  s.retarget = summarise_metrics(metrics);
  s.invariants = invariants;
  return s;
}

std::string method_label(RetargetMethod method, std::optional<GroundMatch> ground_match) {
  std::string label(method_name(method));
  if (ground_match) label += "-" + std::string(ground_match_name(*ground_match));
  return label;
}

std::string method_label(const RetargetStats& stats) { return method_label(stats.method, stats.ground_match); }

}  // namespace footfall::core
