#include "core/metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace footfall::core {
namespace {

// Plain sqrt(x^2 + z^2): metres never come near overflow, and std::hypot's care costs
// about 30 instructions a call here.
double horizontal_norm(const Eigen::Vector3d& v) { return std::sqrt(v.x() * v.x() + v.z() * v.z()); }

// One joint's world positions over the frames, wherever they are stored: frame f at
// base[f * stride]. A GlobalPoses joint has stride num_joints, a JointTracks slot
// num_slots(); measure() reads only through these, so both give the same values.
struct Track {
  const Eigen::Vector3d* base = nullptr;
  size_t stride = 0;
  bool valid() const { return base != nullptr; }
  const Eigen::Vector3d& at(int frame) const { return base[static_cast<size_t>(frame) * stride]; }
};

// The joints measure() reads of one clip: the foot points (invalid where the joint is -1)
// and the pelvis.
struct ClipTracks {
  int num_frames = 0;
  std::array<std::array<Track, kNumFootPoints>, kNumFeet> foot{};
  Track pelvis;
};

// The tracks of the foot points and the pelvis; track(joint) gives one joint's (invalid for -1).
template <typename TrackOf>
ClipTracks clip_tracks(int num_frames, const FootPointJoints& joints, int pelvis, TrackOf track) {
  ClipTracks out;
  out.num_frames = num_frames;
  for (size_t fi = 0; fi < kNumFeet; ++fi) {
    for (size_t pi = 0; pi < kNumFootPoints; ++pi) out.foot[fi][pi] = track(joints[fi][pi]);
  }
  out.pelvis = track(pelvis);
  return out;
}

ClipTracks tracks_of(const GlobalPoses& poses, const FootPointJoints& joints, int pelvis) {
  return clip_tracks(poses.num_frames, joints, pelvis, [&](int joint) {
    Track t;
    if (joint >= 0 && joint < poses.num_joints && !poses.positions.empty()) {
      t.base = poses.positions.data() + joint;
      t.stride = static_cast<size_t>(poses.num_joints);
    }
    return t;
  });
}

ClipTracks tracks_of(const JointTracks& tracks, const FootPointJoints& joints, int pelvis) {
  return clip_tracks(tracks.num_frames, joints, pelvis, [&](int joint) {
    Track t;
    if (joint < 0) return t;
    const int slot = tracks.slot(joint);
    assert(slot >= 0 && "the tracks lack a joint the metrics read (metric_joints)");
    if (slot >= 0 && !tracks.positions.empty()) {
      t.base = tracks.positions.data() + slot;
      t.stride = static_cast<size_t>(tracks.num_slots());
    }
    return t;
  });
}

// joint_velocity (core/contacts.h) with the same arithmetic, inlined into the frame loop.
inline Eigen::Vector3d velocity(const Track& track, int num_frames, int frame, double frame_time_s,
                                int half_window_frames) {
  const int a = std::max(0, frame - half_window_frames);
  const int b = std::min(num_frames - 1, frame + half_window_frames);
  if (b <= a) return Eigen::Vector3d::Zero();
  return (track.at(b) - track.at(a)) / (static_cast<double>(b - a) * frame_time_s);
}

FlagStats flag_stats(int frames, int num_frames) {
  FlagStats s;
  s.frames = frames;
  s.share = num_frames > 0 ? static_cast<double>(frames) / static_cast<double>(num_frames) : 0.0;
  return s;
}

// Horizontal path length of a joint, sampled every stride frames (and at the last frame),
// so that millimetre jitter between neighbouring frames does not add up.
double horizontal_path_m(const Track& track, int num_frames, int stride) {
  double length = 0.0;
  int prev = 0;
  for (int f = stride; prev < num_frames - 1; f += stride) {
    const int cur = std::min(f, num_frames - 1);
    length += horizontal_norm(track.at(cur) - track.at(prev));
    prev = cur;
  }
  return length;
}

// What both measures share: the clip being judged ("judged": the source itself or the
// target), the source it is compared with, and the contact level of every point in the
// judged clip's world (scaled for a target).
struct Judgement {
  ClipTracks source;
  ClipTracks judged;
  const FootContacts* contacts = nullptr;
  double scale = 1.0;
  bool against_source = false;  // true: expected values follow the scaled source per frame
  std::array<std::array<double, kNumFootPoints>, kNumFeet> level_m{};  // contact level, judged world
};

// The per-frame sums of PhysDiff's Penetrate, Float and Skate (metres), which measure()
// gathers in its own frame loop so the poses are streamed once for them.
struct PhysDiffSums {
  double penetrate_m = 0.0;
  double float_m = 0.0;
  double skate_m = 0.0;
  double skate_leg_scaled_m = 0.0;  // Skate with the tolerance times the judgement's scale
  double skate_planted_m = 0.0;     // that Skate over points the source has in contact
};

// GMD foot-skating ratio on the toe joint (SMPL's "foot" joint), or the ankle, with height
// and speed thresholds height_m and speed_m_s. Precondition: at least two frames.
double foot_skating_ratio(const Judgement& j, double frame_time_s, double window_s, double height_m,
                          double speed_m_s, MetricsScratch* scratch) {
  const ClipTracks& poses = j.judged;
  const int pairs = poses.num_frames - 1;
  auto height = [&](int f, int foot, int p) {
    return poses.foot[static_cast<size_t>(foot)][static_cast<size_t>(p)].at(f).y() -
           j.level_m[static_cast<size_t>(foot)][static_cast<size_t>(p)];
  };
  const int window = std::max(1, static_cast<int>(std::lround(window_s / frame_time_s)));
  std::vector<double>& speed = scratch->speed_m_s;
  std::vector<std::uint8_t>& skating = scratch->skating;
  speed.resize(static_cast<size_t>(pairs));
  skating.assign(static_cast<size_t>(pairs), 0);
  for (int foot = 0; foot < kNumFeet; ++foot) {
    const auto& fj = poses.foot[static_cast<size_t>(foot)];
    const int p = fj[1].valid() ? 1 : 0;
    const Track& joint = fj[static_cast<size_t>(p)];
    if (!joint.valid()) continue;
    for (int i = 0; i < pairs; ++i) {
      speed[static_cast<size_t>(i)] = horizontal_norm(joint.at(i + 1) - joint.at(i)) / frame_time_s;
    }
    for (int i = 0; i < pairs; ++i) {
      if (height(i, foot, p) >= height_m || height(i + 1, foot, p) >= height_m) continue;
      if (speed[static_cast<size_t>(i)] <= speed_m_s) continue;
      // Centred moving average, like scipy's uniform_filter1d (shortened at the ends).
      const int lo = std::max(0, i - window / 2);
      const int hi = std::min(pairs - 1, i + (window - 1) / 2);
      double avg = 0.0;
      for (int k = lo; k <= hi; ++k) avg += speed[static_cast<size_t>(k)];
      avg /= (hi - lo + 1);
      if (avg > speed_m_s) skating[static_cast<size_t>(i)] = 1;
    }
  }
  int skating_pairs = 0;
  for (std::uint8_t s : skating) skating_pairs += s;
  return static_cast<double>(skating_pairs) / pairs;
}

PublishedMeasures published_measures(const Judgement& j, double frame_time_s, const MetricThresholds& t,
                                     const PhysDiffSums& sums, MetricsScratch* scratch) {
  PublishedMeasures out;
  const int n = j.judged.num_frames;
  if (n == 0) return out;

  // PhysDiff Penetrate / Float: the lowest foot point of each frame (UHC's implementation:
  // a 5 mm tolerance, mean over all frames including zeros).
  out.penetrate_mm = 1000.0 * sums.penetrate_m / n;
  out.float_mm = 1000.0 * sums.float_m / n;

  if (n >= 2) {
    const int pairs = n - 1;
    // PhysDiff Skate: foot points on the ground (within the tolerance) in two adjacent
    // frames; mean horizontal displacement of those points, zero for pairs without any.
    out.skate_mm = 1000.0 * sums.skate_m / pairs;
    out.skate_leg_scaled_mm = 1000.0 * sums.skate_leg_scaled_m / pairs;
    out.skate_planted_leg_scaled_mm = 1000.0 * sums.skate_planted_m / pairs;
    out.foot_skating_ratio =
        foot_skating_ratio(j, frame_time_s, t.skating_window_s, t.skating_height_m, t.skating_speed_m_s, scratch);
    out.foot_skating_ratio_leg_scaled =
        j.scale == 1.0 ? out.foot_skating_ratio
                       : foot_skating_ratio(j, frame_time_s, t.skating_window_s, j.scale * t.skating_height_m,
                                            j.scale * t.skating_speed_m_s, scratch);
  }
  out.phys_err_mm = out.penetrate_mm + out.float_mm + out.skate_mm;
  return out;
}

// Into *out, reusing its storage; every field is overwritten.
void measure(const Judgement& j, double frame_time_s, const MetricThresholds& t, ClipMetrics* out,
             MetricsScratch* scratch) {
  assert(frame_time_s > 0.0);
  const ClipTracks& src = j.source;
  const ClipTracks& dst = j.judged;
  const FootContacts& contacts = *j.contacts;
  const int n = dst.num_frames;
  assert(src.num_frames == n && contacts.num_frames == n);

  ClipMetrics& m = *out;
  m.num_frames = n;
  m.frame_time_s = frame_time_s;
  m.scale = j.scale;
  if (&m.contacts != &contacts) m.contacts = contacts;
  m.flags.assign(static_cast<size_t>(n), FrameFlags{});
  m.quantities.assign(static_cast<size_t>(n), FrameQuantities{});
  m.root_path_ratio.reset();
  m.foot_path_ratio.reset();
  const int k = velocity_half_window_frames(t.velocity_half_window_s, frame_time_s);
  const double s = j.scale;

  std::vector<double>& pen = scratch->penetration_m;
  std::vector<double>& flo = scratch->floating_m;
  std::vector<double>& sli = scratch->sliding_m_s;
  std::vector<double>& dri = scratch->drift_m;
  for (std::vector<double>* v : {&pen, &flo, &sli, &dri}) {
    v->clear();
    v->reserve(static_cast<size_t>(n));
  }
  int n_pen = 0, n_flo = 0, n_sli = 0, n_dri = 0, n_dis = 0;
  PhysDiffSums physdiff;
  const double tol = t.physdiff_tolerance_m;
  const double tol_leg = s * t.physdiff_tolerance_m;
  for (int f = 0; f < n; ++f) {
    FrameQuantities& q = m.quantities[static_cast<size_t>(f)];
    FrameFlags& flags = m.flags[static_cast<size_t>(f)];
    bool any_contact = false;
    double lowest = std::numeric_limits<double>::infinity();  // PhysDiff: lowest foot point
    double skate_sum = 0.0;  // PhysDiff Skate of the pair (f - 1, f)
    int skate_count = 0;
    double skate_leg_sum = 0.0;  // the same with the leg-scaled tolerance
    int skate_leg_count = 0;
    double skate_planted_sum = 0.0;  // and of those, over points in contact in both frames
    int skate_planted_count = 0;
    for (int foot = 0; foot < kNumFeet; ++foot) {
      const size_t fi = static_cast<size_t>(foot);
      double foot_float = std::numeric_limits<double>::infinity();
      double foot_slide = std::numeric_limits<double>::infinity();
      for (int p = 0; p < kNumFootPoints; ++p) {
        const size_t pi = static_cast<size_t>(p);
        const Track& joint = dst.foot[fi][pi];
        if (!joint.valid()) continue;
        const double y = joint.at(f).y();
        const double level = j.level_m[fi][pi];
        lowest = std::min(lowest, y - level);
        if (f > 0) {
          const double lift = std::max(joint.at(f - 1).y(), y) - level;
          if (!(lift > tol) || !(lift > tol_leg)) {
            const double step = horizontal_norm(joint.at(f) - joint.at(f - 1));
            if (!(lift > tol)) {
              skate_sum += step;
              ++skate_count;
            }
            if (!(lift > tol_leg)) {
              skate_leg_sum += step;
              ++skate_leg_count;
              if (contacts.point(f - 1, foot, p) && contacts.point(f, foot, p)) {
                skate_planted_sum += step;
                ++skate_planted_count;
              }
            }
          }
        }
        // Expected height this frame: the target's contact level plus the source's lift above
        // its own contact level, scaled; for a source on its own, the contact level.
        const double expected =
            j.against_source ? level + s * (src.foot[fi][pi].at(f).y() - contacts.contact_height_m[fi][pi]) : level;
        q.penetration_m = std::max(q.penetration_m, std::min(expected, level) - y);
        if (!contacts.point(f, foot, p)) continue;
        any_contact = true;
        foot_float = std::min(foot_float, y - expected);
        Eigen::Vector3d v = velocity(joint, n, f, frame_time_s, k);
        if (j.against_source) v -= s * velocity(src.foot[fi][pi], n, f, frame_time_s, k);
        foot_slide = std::min(foot_slide, horizontal_norm(v));
      }
      if (std::isfinite(foot_float)) q.floating_m = std::max(q.floating_m, foot_float);
      if (std::isfinite(foot_slide)) q.sliding_m_s = std::max(q.sliding_m_s, foot_slide);
    }
    if (std::isfinite(lowest)) {
      if (lowest < -tol) physdiff.penetrate_m += -lowest;
      if (lowest > tol) physdiff.float_m += lowest;
    }
    if (skate_count > 0) physdiff.skate_m += skate_sum / skate_count;
    if (skate_leg_count > 0) physdiff.skate_leg_scaled_m += skate_leg_sum / skate_leg_count;
    if (skate_planted_count > 0) physdiff.skate_planted_m += skate_planted_sum / skate_planted_count;
    if (j.against_source) {
      const Eigen::Vector3d moved = dst.pelvis.at(f) - dst.pelvis.at(0);
      const Eigen::Vector3d expected = s * (src.pelvis.at(f) - src.pelvis.at(0));
      q.drift_m = horizontal_norm(moved - expected);
      dri.push_back(q.drift_m);
    }
    pen.push_back(q.penetration_m);
    if (any_contact) {
      flo.push_back(q.floating_m);
      sli.push_back(q.sliding_m_s);
    }
    flags.penetration = q.penetration_m > t.penetration_m;
    flags.floating = q.floating_m > t.floating_m;
    flags.sliding = q.sliding_m_s > t.sliding_speed_m_s;
    flags.drift = q.drift_m > t.drift_m;
    n_pen += flags.penetration;
    n_flo += flags.floating;
    n_sli += flags.sliding;
    n_dri += flags.drift;
    n_dis += flags.distorted();
  }
  m.penetration = flag_stats(n_pen, n);
  m.floating = flag_stats(n_flo, n);
  m.sliding = flag_stats(n_sli, n);
  m.drift = flag_stats(n_dri, n);
  m.distorted = flag_stats(n_dis, n);
  m.penetration_m = summarise(&pen);
  m.floating_m = summarise(&flo);
  m.sliding_m_s = summarise(&sli);
  m.drift_m = summarise(&dri);
  m.published = published_measures(j, frame_time_s, t, physdiff, scratch);

  if (j.against_source && n >= 2) {
    const int stride = std::max(1, static_cast<int>(std::lround(0.1 / frame_time_s)));
    constexpr double kMinPathM = 0.01;
    const double src_root = horizontal_path_m(src.pelvis, n, stride);
    if (src_root >= kMinPathM) m.root_path_ratio = horizontal_path_m(dst.pelvis, n, stride) / src_root;
    double ratio_sum = 0.0;
    int feet = 0;
    for (size_t foot = 0; foot < kNumFeet; ++foot) {
      const Track& ankle = src.foot[foot][0];
      if (!ankle.valid()) continue;
      const double src_foot = horizontal_path_m(ankle, n, stride);
      if (src_foot < kMinPathM) continue;
      ratio_sum += horizontal_path_m(dst.foot[foot][0], n, stride) / src_foot;
      ++feet;
    }
    if (feet > 0) m.foot_path_ratio = ratio_sum / feet;
  }
}

// measure_foot_scale on tracks.
double foot_scale_of(const ClipTracks& source, const ClipTracks& target, double fallback) {
  if (source.num_frames == 0 || target.num_frames == 0) return fallback;
  double sum = 0.0;
  int feet = 0;
  for (size_t foot = 0; foot < kNumFeet; ++foot) {
    const Track& ankle = source.foot[foot][0];
    const Track& end = source.foot[foot][2].valid() ? source.foot[foot][2] : source.foot[foot][1];
    const size_t e = source.foot[foot][2].valid() ? 2 : 1;
    if (!ankle.valid() || !end.valid()) continue;
    const double src_len = (end.at(0) - ankle.at(0)).norm();
    if (src_len < 1e-6) continue;
    sum += (target.foot[foot][e].at(0) - target.foot[foot][0].at(0)).norm() / src_len;
    ++feet;
  }
  return feet > 0 ? sum / feet : fallback;
}

// measure_retarget_into on tracks of either layout.
void measure_against(const ClipTracks& source, const FootContacts& source_contacts, const ClipTracks& target,
                     double frame_time_s, const RetargetReference& reference, const MetricThresholds& thresholds,
                     ClipMetrics* out, MetricsScratch* scratch) {
  MetricsScratch local;
  if (scratch == nullptr) scratch = &local;
  assert(source.num_frames == target.num_frames);
  assert(reference.scale > 0.0);
  Judgement j;
  j.source = source;
  j.judged = target;
  j.contacts = &source_contacts;
  j.scale = reference.scale;
  j.against_source = true;
  const double g = reference.ground_height_m;
  const double floor_s = source_contacts.floor_height_m;
  const double floor_t = g + reference.scale * (floor_s - g);
  const double foot_scale = reference.foot_scale ? *reference.foot_scale : foot_scale_of(source, target, reference.scale);
  for (size_t fi = 0; fi < kNumFeet; ++fi) {
    for (size_t pi = 0; pi < kNumFootPoints; ++pi) {
      j.level_m[fi][pi] = floor_t + foot_scale * (source_contacts.contact_height_m[fi][pi] - floor_s);
    }
  }
  measure(j, frame_time_s, thresholds, out, scratch);
}

}  // namespace

double measure_foot_scale(const GlobalPoses& source, const GlobalPoses& target, const FootPointJoints& joints,
                          double fallback) {
  return foot_scale_of(tracks_of(source, joints, -1), tracks_of(target, joints, -1), fallback);
}

QuantityStats summarise(std::vector<double>* samples) {
  QuantityStats s;
  if (samples->empty()) return s;
  s.samples = static_cast<int>(samples->size());
  double sum = 0.0;
  for (double v : *samples) sum += v;
  s.mean = sum / static_cast<double>(samples->size());
  s.max = *std::max_element(samples->begin(), samples->end());
  s.p99 = percentile_in_place(samples, 99.0);  // reorders
  return s;
}

int pelvis_joint(const Skeleton& skeleton, const LegChains& legs) {
  const int a = legs.left().hip;
  const int b = legs.right().hip;
  if (a < 0 || b < 0) return 0;
  std::vector<std::uint8_t> ancestor(static_cast<size_t>(skeleton.num_joints()), 0);
  for (int j = a; j >= 0; j = skeleton.joints[static_cast<size_t>(j)].parent) ancestor[static_cast<size_t>(j)] = 1;
  // The hips themselves are not "the pelvis"; start above the right hip.
  for (int j = skeleton.joints[static_cast<size_t>(b)].parent; j >= 0; j = skeleton.joints[static_cast<size_t>(j)].parent) {
    if (ancestor[static_cast<size_t>(j)] && j != a) return j;
  }
  return 0;
}

ClipMetrics measure_source(const GlobalPoses& source, double frame_time_s, const LegChains& legs,
                           double floor_height_m, const MetricThresholds& thresholds) {
  const FootContacts contacts = detect_contacts(source, frame_time_s, legs, floor_height_m, thresholds);
  Judgement j;
  j.source = tracks_of(source, contacts.joints, 0);
  j.judged = j.source;
  j.contacts = &contacts;
  j.against_source = false;
  j.level_m = contacts.contact_height_m;
  ClipMetrics m;
  MetricsScratch scratch;
  measure(j, frame_time_s, thresholds, &m, &scratch);
  return m;
}

ClipMetrics measure_retarget(const GlobalPoses& source, const FootContacts& source_contacts,
                             const GlobalPoses& target, double frame_time_s, int pelvis,
                             const RetargetReference& reference,
                             const MetricThresholds& thresholds) {
  ClipMetrics m;
  measure_retarget_into(source, source_contacts, target, frame_time_s, pelvis, reference, thresholds, &m);
  return m;
}

std::vector<int> metric_joints(const FootContacts& source_contacts, int pelvis) {
  std::vector<int> out{pelvis};
  for (const auto& foot : source_contacts.joints) {
    for (int j : foot) {
      if (j >= 0) out.push_back(j);
    }
  }
  return out;
}

void measure_retarget_into(const GlobalPoses& source, const FootContacts& source_contacts,
                           const GlobalPoses& target, double frame_time_s, int pelvis,
                           const RetargetReference& reference, const MetricThresholds& thresholds,
                           ClipMetrics* out, MetricsScratch* scratch) {
  assert(source.num_joints == target.num_joints);
  measure_against(tracks_of(source, source_contacts.joints, pelvis), source_contacts,
                  tracks_of(target, source_contacts.joints, pelvis), frame_time_s, reference, thresholds, out,
                  scratch);
}

void measure_retarget_into(const JointTracks& source, const FootContacts& source_contacts,
                           const JointTracks& target, double frame_time_s, int pelvis,
                           const RetargetReference& reference, const MetricThresholds& thresholds,
                           ClipMetrics* out, MetricsScratch* scratch) {
  measure_against(tracks_of(source, source_contacts.joints, pelvis), source_contacts,
                  tracks_of(target, source_contacts.joints, pelvis), frame_time_s, reference, thresholds, out,
                  scratch);
}

}  // namespace footfall::core
