// Retargeting speed for docs/bench-retarget.md (issue 3, "Speed"): the bundled CMU broad
// jump data/cmu-bvh/16_05.bvh, loaded as every command loads it (pipeline::load_clip), onto
// the paper's Table 1 body (proportion_preset("paper-table1")), tiled 1x, 2x, 4x ... 64x.
// No I/O inside the timed loops.
//
//   cmake --preset bench && cmake --build --preset bench -j2
//   taskset -c 1 build/bench/tests/bench/retarget_bench --benchmark_repetitions=10
//       --benchmark_enable_random_interleaving=true --benchmark_min_time=0.1   (one line)
// (Interleaving spreads a slow spell of a shared machine over all cases; compare minima and
// medians of the repetitions.)
//
// Cases (argument = tiles):
//   Copy                   retarget(method = Copy): step a only, the floor of the cost.
//   LimbVector             retarget(method = LimbVector): the six steps, a fresh result per call.
//   LimbVectorReuse        the same into a caller-owned RetargetResult (retarget_into), the way a
//                          worker retargets one clip to many targets.
//   LimbVectorMetrics      the goal's case: retarget_into (which also returns the target's packed
//                          tracks of the joints the metrics read) + measure_retarget_into on tracks,
//                          all into caller-owned buffers. The source's poses, contacts and packed tracks
//                          (gather_tracks) are computed once per clip outside the loop, as a loaded clip
//                          has them; prepare_limb_vector_source (from the tracks) runs inside it, on
//                          every call.
//   LimbVectorMetricsPrepared  the same with the source side prepared once, outside the loop:
//                          what each further target of a clip costs.
//   LimbVectorMetricsFresh the same by the allocating calls: retarget + full forward_kinematics +
//                          measure_retarget (the simple way to write it).
//   LimbVectorFastPath     retarget_into as the run calls it (pipeline/convert_stage.cpp): source side
//                          prepared once with the contact phases, caller-owned buffers, the metric
//                          joints' tracks returned.
//   ContactLockFastPath    the same with method contact-lock: its cost per frame against
//                          LimbVectorFastPath (counter locked%: frames with a lock).
//   SourceSetup            that once-per-clip work: FK of the source + detect_contacts.
//   Targets8Metrics        one clip to 8 seeded random bodies per iteration, the per-clip source
//                          work (FK, contacts, gather_tracks, prepare_limb_vector_source) inside the
//                          loop: frames x targets per second.
//
// Counters are per CPU second of the benchmark thread (robust on a shared machine):
//   ns_per_frame   CPU time per frame (per frame x target for Targets8Metrics); Google
//                  Benchmark prints it with an "s" suffix, but the number is nanoseconds
//   frames_per_s   frame-retargets per second on one core
//   frames         frames per iteration (x targets)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/contacts.h"
#include "core/kinematics.h"
#include "core/metrics.h"
#include "core/proportions.h"
#include "core/retarget.h"
#include "pipeline/load_clip.h"

namespace {

using namespace footfall;

constexpr int kMaxTiles = 64;
constexpr int kTargets = 8;

// The loaded clip repeated `tiles` times. Each repetition's joint-0 path is shifted so the
// body carries on from where the previous one ended (horizontally), which keeps the tiled
// clip a plausible, continuous motion for the metrics.
core::Clip tile_clip(const core::Clip& clip, int tiles) {
  core::Clip out = clip;
  const core::Motion& m = clip.motion;
  const int n = m.num_frames;
  const int j = m.num_joints;
  out.motion.resize(n * tiles, j);
  out.motion.frame_time_s = m.frame_time_s;
  Eigen::Vector3d step = m.translation(n - 1, 0) - m.translation(0, 0);
  step.y() = 0.0;
  for (int t = 0; t < tiles; ++t) {
    for (int f = 0; f < n; ++f) {
      for (int k = 0; k < j; ++k) {
        out.motion.rotation(t * n + f, k) = m.rotation(f, k);
        out.motion.translation(t * n + f, k) = m.translation(f, k);
      }
      out.motion.translation(t * n + f, 0) += static_cast<double>(t) * step;
    }
  }
  return out;
}

struct Tiled {
  core::Clip clip;
  core::GlobalPoses poses;
  core::FootContacts contacts;
  core::JointTracks tracks;  // the source's: metric joints + limb_vector_source_joints
};

struct Data {
  pipeline::LoadedClip loaded;
  core::Skeleton target;
  std::vector<core::Skeleton> random_targets;
  int pelvis = 0;
  std::vector<int> metric_joints;  // what measure_retarget reads of a target
  std::vector<int> source_joints;  // what the fast path reads of the source: + limb_vector_source_joints
  std::vector<Tiled> tiled;  // index = log2(tiles)

  Data() {
    const std::string path = std::string(FOOTFALL_SOURCE_DIR) + "/data/cmu-bvh/16_05.bvh";
    auto l = pipeline::load_clip(path);
    if (!l.ok()) {
      std::fprintf(stderr, "%s\n", core::format_error(l.error()).c_str());
      std::abort();
    }
    loaded = std::move(l.value());
    auto preset = core::proportion_preset("paper-table1");
    auto t = preset.ok() ? core::apply_proportions(loaded.clip.skeleton, loaded.legs, preset.value())
                         : core::Result<core::Skeleton>(preset.error());
    if (!t.ok()) std::abort();
    target = std::move(t.value());
    for (const core::BodyProportions& p : core::sample_proportions(7, kTargets, core::SamplingSpec{})) {
      auto r = core::apply_proportions(loaded.clip.skeleton, loaded.legs, p);
      if (!r.ok()) std::abort();
      random_targets.push_back(std::move(r.value()));
    }
    pelvis = core::pelvis_joint(loaded.clip.skeleton, loaded.legs);
    metric_joints = core::metric_joints(core::detect_contacts(loaded.poses, loaded.clip.motion.frame_time_s,
                                                              loaded.legs, loaded.floor.height_m),
                                        pelvis);
    source_joints = metric_joints;
    for (int j : core::limb_vector_source_joints(loaded.legs)) source_joints.push_back(j);
    for (int tiles = 1; tiles <= kMaxTiles; tiles *= 2) {
      Tiled x;
      x.clip = tile_clip(loaded.clip, tiles);
      x.poses = core::forward_kinematics(x.clip.skeleton, x.clip.motion);
      x.contacts = core::detect_contacts(x.poses, x.clip.motion.frame_time_s, loaded.legs, loaded.floor.height_m);
      core::gather_tracks(x.poses, source_joints, &x.tracks);
      tiled.push_back(std::move(x));
    }
  }
  const Tiled& at(int tiles) const {
    size_t i = 0;
    while ((1 << i) < tiles) ++i;
    return tiled[i];
  }
};

const Data& data() {
  static const Data d;
  return d;
}

void set_counters(benchmark::State& state, double frames_per_iteration) {
  const double frames = static_cast<double>(state.iterations()) * frames_per_iteration;
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["ns_per_frame"] =
      benchmark::Counter(frames * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["frames"] = frames_per_iteration;
}

core::RetargetOptions options(core::RetargetMethod method) {
  core::RetargetOptions o;
  o.method = method;
  return o;
}

void BM_Copy(benchmark::State& state) {
  const Data& d = data();
  const Tiled& x = d.at(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto r = core::retarget(x.clip, d.loaded.legs, d.target, options(core::RetargetMethod::Copy));
    benchmark::DoNotOptimize(r);
  }
  set_counters(state, x.clip.motion.num_frames);
}

void BM_LimbVector(benchmark::State& state) {
  const Data& d = data();
  const Tiled& x = d.at(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto r = core::retarget(x.clip, d.loaded.legs, d.target, options(core::RetargetMethod::LimbVector));
    benchmark::DoNotOptimize(r);
  }
  set_counters(state, x.clip.motion.num_frames);
}

void BM_LimbVectorReuse(benchmark::State& state) {
  const Data& d = data();
  const Tiled& x = d.at(static_cast<int>(state.range(0)));
  core::RetargetResult result;
  core::RetargetScratch scratch;
  if (!core::retarget_into(x.clip, d.loaded.legs, d.target, {}, &result, &scratch).ok()) {
    state.SkipWithError("retarget failed");
  }
  for (auto _ : state) {
    if (!core::retarget_into(x.clip, d.loaded.legs, d.target, options(core::RetargetMethod::LimbVector), &result,
                             &scratch)
             .ok()) {
      state.SkipWithError("retarget failed");
    }
    benchmark::DoNotOptimize(result.motion.rotations.data());
  }
  set_counters(state, x.clip.motion.num_frames);
}

// One target's retarget + metrics. Reusing: caller-owned buffers throughout, and packed
// tracks of only the joints the metrics read. Fresh: the allocating calls and full FK (the
// simple way).
struct Worker {
  bool reuse = true;
  core::RetargetResult result;
  core::RetargetScratch scratch;
  core::JointTracks tracks;
  core::ClipMetrics metrics;
  core::MetricsScratch metrics_scratch;
  core::LimbVectorSource source;  // when run() is given no prepared source

  // source_poses / source_tracks / contacts / prepared: the once-per-clip source work
  // (prepared may be null).
  bool run(const Data& d, const Tiled& x, const core::Skeleton& target, const core::GlobalPoses& source_poses,
           const core::JointTracks& source_tracks, const core::FootContacts& contacts,
           const core::LimbVectorSource* prepared) {
    const core::RetargetOptions o = options(core::RetargetMethod::LimbVector);
    core::RetargetReference ref;
    ref.ground_height_m = o.ground_height_m;
    const double dt = x.clip.motion.frame_time_s;
    if (reuse) {
      if (prepared == nullptr) {
        // The method's source side, per call, from the source tracks the metrics need anyway
        // (no second FK of the source).
        core::prepare_limb_vector_source(x.clip, d.loaded.legs, source_tracks, &source);
        prepared = &source;
      }
      // The target's tracks of the metric joints come with the retarget (bit for bit what
      // forward_kinematics_tracks(result.skeleton, result.motion, metric_joints) gives).
      if (!core::retarget_into(x.clip, d.loaded.legs, target, o, &result, &scratch, prepared, d.metric_joints,
                               &tracks)
               .ok()) {
        return false;
      }
      ref.scale = result.scale;
      core::measure_retarget_into(source_tracks, contacts, tracks, dt, d.pelvis, ref, {}, &metrics, &metrics_scratch);
    } else {
      auto r = core::retarget(x.clip, d.loaded.legs, target, o);
      if (!r.ok()) return false;
      const core::GlobalPoses p = core::forward_kinematics(r->skeleton, r->motion);
      ref.scale = r->scale;
      metrics = core::measure_retarget(source_poses, contacts, p, dt, d.pelvis, ref);
    }
    return true;
  }
};

void limb_vector_metrics(benchmark::State& state, bool reuse) {
  const Data& d = data();
  const Tiled& x = d.at(static_cast<int>(state.range(0)));
  Worker w;
  w.reuse = reuse;
  // Warm: a worker's buffers have held a clip before (the first use pays the page faults).
  if (!w.run(d, x, d.target, x.poses, x.tracks, x.contacts, nullptr)) state.SkipWithError("retarget failed");
  for (auto _ : state) {
    if (!w.run(d, x, d.target, x.poses, x.tracks, x.contacts, nullptr)) state.SkipWithError("retarget failed");
    benchmark::DoNotOptimize(w.metrics.distorted.frames);
  }
  set_counters(state, x.clip.motion.num_frames);
  state.counters["distorted%"] = 100.0 * w.metrics.distorted.share;
}
void BM_LimbVectorMetrics(benchmark::State& state) { limb_vector_metrics(state, true); }

// The goal's case with the source side prepared once, outside the loop: what each further
// target of a clip costs.
void BM_LimbVectorMetricsPrepared(benchmark::State& state) {
  const Data& d = data();
  const Tiled& x = d.at(static_cast<int>(state.range(0)));
  core::LimbVectorSource prepared;
  core::prepare_limb_vector_source(x.clip, d.loaded.legs, x.tracks, &prepared);
  Worker w;
  if (!w.run(d, x, d.target, x.poses, x.tracks, x.contacts, &prepared)) state.SkipWithError("retarget failed");
  for (auto _ : state) {
    if (!w.run(d, x, d.target, x.poses, x.tracks, x.contacts, &prepared)) state.SkipWithError("retarget failed");
    benchmark::DoNotOptimize(w.metrics.distorted.frames);
  }
  set_counters(state, x.clip.motion.num_frames);
}
void BM_LimbVectorMetricsFresh(benchmark::State& state) { limb_vector_metrics(state, false); }

void BM_SourceSetup(benchmark::State& state) {
  const Data& d = data();
  const Tiled& x = d.at(static_cast<int>(state.range(0)));
  core::GlobalPoses poses;
  core::forward_kinematics(x.clip.skeleton, x.clip.motion, &poses);  // warm (see BM_Targets8Metrics)
  for (auto _ : state) {
    core::forward_kinematics(x.clip.skeleton, x.clip.motion, &poses);
    core::FootContacts c = core::detect_contacts(poses, x.clip.motion.frame_time_s, d.loaded.legs, d.loaded.floor.height_m);
    benchmark::DoNotOptimize(c);
  }
  set_counters(state, x.clip.motion.num_frames);
}

// One clip to 8 bodies, all per-clip source work inside the timed loop: FK of the source,
// its contacts, its packed tracks and prepare_limb_vector_source, then 8 x (retarget_into
// with the metric joints' tracks + measure_retarget_into).
void BM_Targets8Metrics(benchmark::State& state) {
  const Data& d = data();
  const Tiled& x = d.at(static_cast<int>(state.range(0)));
  const double dt = x.clip.motion.frame_time_s;
  Worker w;
  core::GlobalPoses source_poses;
  core::JointTracks source_tracks;
  core::LimbVectorSource prepared;
  // Warm, as limb_vector_metrics warms its worker: buffers that have held a clip before (the
  // first fill of 18,880 frames' poses costs ~17,000 page faults, which would land in the
  // first timed iteration of a case that runs only a dozen).
  core::forward_kinematics(x.clip.skeleton, x.clip.motion, &source_poses);
  core::gather_tracks(source_poses, d.source_joints, &source_tracks);
  core::prepare_limb_vector_source(x.clip, d.loaded.legs, source_tracks, &prepared);
  if (!w.run(d, x, d.target, x.poses, x.tracks, x.contacts, nullptr)) state.SkipWithError("retarget failed");
  int distorted = 0;
  for (auto _ : state) {
    core::forward_kinematics(x.clip.skeleton, x.clip.motion, &source_poses);
    const core::FootContacts contacts = core::detect_contacts(source_poses, dt, d.loaded.legs, d.loaded.floor.height_m);
    core::gather_tracks(source_poses, d.source_joints, &source_tracks);
    core::prepare_limb_vector_source(x.clip, d.loaded.legs, source_tracks, &prepared);
    for (const core::Skeleton& t : d.random_targets) {
      if (!w.run(d, x, t, source_poses, source_tracks, contacts, &prepared)) state.SkipWithError("retarget failed");
      distorted += w.metrics.distorted.frames;
    }
    benchmark::DoNotOptimize(distorted);
  }
  set_counters(state, static_cast<double>(x.clip.motion.num_frames) * kTargets);
}

// Contact-lock against limb-vector on the run's fast path (pipeline/convert_stage.cpp): the
// source side prepared once with the contact phases the pipeline sets from its contacts,
// caller-owned buffers, and the tracks of the joints the metrics read.
void fast_path(benchmark::State& state, core::RetargetMethod method) {
  const Data& d = data();
  const Tiled& x = d.at(static_cast<int>(state.range(0)));
  core::LimbVectorSource prepared;
  core::prepare_limb_vector_source(x.clip, d.loaded.legs, x.tracks, &prepared);
  core::set_contact_phases(x.contacts, &prepared);
  core::RetargetResult result;
  core::RetargetScratch scratch;
  core::JointTracks tracks;
  const core::RetargetOptions o = options(method);
  const auto once = [&] {
    return core::retarget_into(x.clip, d.loaded.legs, d.target, o, &result, &scratch, &prepared, d.metric_joints,
                               &tracks)
        .ok();
  };
  if (!once()) state.SkipWithError("retarget failed");  // warm
  for (auto _ : state) {
    if (!once()) state.SkipWithError("retarget failed");
    benchmark::DoNotOptimize(result.motion.rotations.data());
  }
  set_counters(state, x.clip.motion.num_frames);
  int locked = 0;
  for (const auto& frame : result.legs) locked += (frame[0].lock_weight > 0.0 || frame[1].lock_weight > 0.0) ? 1 : 0;
  state.counters["locked%"] = 100.0 * locked / std::max(1, x.clip.motion.num_frames);
}
void BM_LimbVectorFastPath(benchmark::State& state) { fast_path(state, core::RetargetMethod::LimbVector); }
void BM_ContactLockFastPath(benchmark::State& state) { fast_path(state, core::RetargetMethod::ContactLock); }

void tiles(benchmark::internal::Benchmark* b) {
  for (int t = 1; t <= kMaxTiles; t *= 2) b->Arg(t);
}

BENCHMARK(BM_Copy)->Apply(tiles);
BENCHMARK(BM_LimbVector)->Apply(tiles);
BENCHMARK(BM_LimbVectorReuse)->Apply(tiles);
BENCHMARK(BM_LimbVectorMetrics)->Apply(tiles);
BENCHMARK(BM_LimbVectorMetricsPrepared)->Apply(tiles);
BENCHMARK(BM_LimbVectorMetricsFresh)->Apply(tiles);
// Fixed work for instruction counts (valgrind --tool=callgrind, see docs/bench-retarget.md):
// exactly 10 iterations of 1 tile, plus the one warm-up call of the reusing cases.
BENCHMARK(BM_LimbVectorMetrics)->Name("Fixed/LimbVectorMetrics")->Arg(1)->Iterations(10);
BENCHMARK(BM_LimbVectorMetricsFresh)->Name("Fixed/LimbVectorMetricsFresh")->Arg(1)->Iterations(10);
BENCHMARK(BM_Targets8Metrics)->Name("Fixed/Targets8Metrics")->Arg(1)->Iterations(10);
BENCHMARK(BM_LimbVectorFastPath)->Arg(1)->Arg(64);
BENCHMARK(BM_ContactLockFastPath)->Arg(1)->Arg(64);
BENCHMARK(BM_SourceSetup)->Arg(1)->Arg(64);
BENCHMARK(BM_Targets8Metrics)->Arg(1)->Arg(64);

}  // namespace

BENCHMARK_MAIN();
