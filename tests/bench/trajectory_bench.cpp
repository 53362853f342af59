// Trajectory image cost per frame-target for docs/formats.md (issue "Throughput", item 4):
// one clip retargeted by the limb-vector method onto the paper's Table 1 body, its
// trajectory input built the way pipeline/artefacts/trajectory_artefact.cpp builds it, then
// drawn (render), drawn and encoded into memory (encode/<compression>), or drawn and written
// to a file (write/<compression>). No retargeting inside the timed loops.
//
//   cmake --preset bench && cmake --build --preset bench -j2 --target trajectory_bench
//   taskset -c 1 build/bench/tests/bench/trajectory_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one line)
//
// Clips: the CMU 01_03 BVH of the shared data (environment FOOTFALL_SHARED_DATA, else the
// build's), 4,511 frames at 120 fps, the long clip of the issue, skipped when absent; its
// first 720 frames (a pipeline-sized image: the demo corpus's images average about 700
// frames); the bundled data/cmu-bvh/16_05.bvh.
// Counters are per CPU second of the benchmark thread:
//   us_per_frame   CPU time per frame of the image (one image = one clip x target x
//                  method, so this is the cost per frame-target)
//   file_kB        size of the encoded file
// With FOOTFALL_TRAJECTORY_BENCH_EXR=<path> set, the whole 01_03 image is also written there
// (default options) before the runs: docs/trajectory-01_03.png is that file, converted.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "core/contacts.h"
#include "core/kinematics.h"
#include "core/metrics.h"
#include "core/proportions.h"
#include "core/retarget.h"
#include "io/exr/exr_options.h"
#include "io/exr/trajectory_image.h"
#include "pipeline/load_clip.h"

namespace {

using namespace footfall;

std::vector<Eigen::Vector3d> joint_track(const core::GlobalPoses& poses, int joint, int frames) {
  std::vector<Eigen::Vector3d> out;
  if (joint < 0) return out;
  for (int f = 0; f < frames; ++f) out.push_back(poses.position(f, joint));
  return out;
}

// The clip at path retargeted onto paper-table1, as the trajectory artefact's input, cut to
// its first max_frames frames (0 = all). Empty title on failure (the case skips).
io::TrajectoryInput load_input(const std::string& path, int max_frames) {
  io::TrajectoryInput t;
  auto l = pipeline::load_clip(path);
  if (!l.ok()) return t;
  const pipeline::LoadedClip& lc = l.value();
  auto preset = core::proportion_preset("paper-table1");
  if (!preset.ok()) return t;
  auto target = core::apply_proportions(lc.clip.skeleton, lc.legs, preset.value());
  if (!target.ok()) return t;
  core::RetargetOptions opt;
  opt.method = core::RetargetMethod::LimbVector;
  auto r = core::retarget(lc.clip, lc.legs, target.value(), opt);
  if (!r.ok()) return t;
  const core::RetargetResult& res = r.value();
  const core::GlobalPoses poses = core::forward_kinematics(res.skeleton, res.motion);
  const double dt = lc.clip.motion.frame_time_s;
  const core::FootContacts contacts = core::detect_contacts(lc.poses, dt, lc.legs, lc.floor.height_m);
  const int pelvis = core::pelvis_joint(lc.clip.skeleton, lc.legs);
  core::RetargetReference ref;
  ref.scale = res.scale;
  ref.ground_height_m = lc.floor.height_m;
  const core::ClipMetrics metrics = core::measure_retarget(lc.poses, contacts, poses, dt, pelvis, ref);
  const int frames = max_frames > 0 ? std::min(max_frames, poses.num_frames) : poses.num_frames;
  const Eigen::Vector3d anchor(0.0, lc.floor.height_m, 0.0);
  auto scaled = [&](std::vector<Eigen::Vector3d> v) {
    for (auto& p : v) p = anchor + res.scale * (p - anchor);
    return v;
  };
  t.root_m = joint_track(poses, pelvis, frames);
  for (int side = 0; side < 2; ++side) {
    const auto s = static_cast<size_t>(side);
    const core::LegChain& leg = lc.legs.legs[s];
    const int tip = leg.toe_tip >= 0 && leg.toe_tip != leg.ankle ? leg.toe_tip : -1;
    t.source[s].heel_m = scaled(joint_track(lc.poses, leg.ankle, frames));
    t.source[s].toe_m = scaled(joint_track(lc.poses, tip, frames));
    t.retargeted[s].heel_m = joint_track(poses, leg.ankle, frames);
    t.retargeted[s].toe_m = joint_track(poses, tip, frames);
    for (int f = 0; f < frames; ++f) t.contact[s].push_back(contacts.foot(f, side));
  }
  for (int f = 0; f < frames; ++f) t.distorted.push_back(metrics.flags[static_cast<size_t>(f)].distorted());
  t.title = std::filesystem::path(path).stem().string() + " / PAPER-TABLE1 / LIMB-VECTOR";
  t.ground_y_m = lc.floor.height_m;
  t.frame_time_s = dt;
  return t;
}

enum class Mode { Render, Encode, Write };

void run(benchmark::State& state, const io::TrajectoryInput& in, Mode mode, io::ExrCompression compression) {
  if (in.title.empty()) {
    state.SkipWithError("clip not found or not retargetable");
    return;
  }
  (void)io::set_exr_global_thread_count(0);
  io::TrajectoryImageOptions options;
  options.compression = compression;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("footfall-trajectory-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "trajectory.exr").string();
  size_t file_bytes = 0;
  for (auto _ : state) {
    if (mode == Mode::Write) {
      auto st = io::write_trajectory_image(path, in, options);
      if (!st.ok()) {
        state.SkipWithError(st.error().message.c_str());
        break;
      }
    } else if (mode == Mode::Encode) {
      auto bytes = io::encode_trajectory_image(in, options);
      if (!bytes.ok()) {
        state.SkipWithError(bytes.error().message.c_str());
        break;
      }
      file_bytes = bytes.value().size();
    } else {
      auto image = io::render_trajectory_image(in, options);
      benchmark::DoNotOptimize(image.value().rgb.data());
    }
  }
  const double frames = static_cast<double>(state.iterations()) * static_cast<double>(in.root_m.size());
  state.counters["us_per_frame"] =
      benchmark::Counter(frames * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  if (mode == Mode::Write) file_bytes = std::filesystem::file_size(path);
  if (mode != Mode::Render) state.counters["file_kB"] = static_cast<double>(file_bytes) / 1e3;
  std::filesystem::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  struct Clip {
    std::string name;
    io::TrajectoryInput input;
  };
  const char* shared = std::getenv("FOOTFALL_SHARED_DATA");
  const std::string long_clip = std::string(shared ? shared : FOOTFALL_SHARED_DATA) + "/cmu-bvh/01_03.bvh";
  static const Clip clips[] = {
      {"01_03", load_input(long_clip, 0)},
      {"01_03-720", load_input(long_clip, 720)},
      {"16_05", load_input(std::string(FOOTFALL_SOURCE_DIR) + "/data/cmu-bvh/16_05.bvh", 0)},
  };
  if (const char* keep = std::getenv("FOOTFALL_TRAJECTORY_BENCH_EXR"); keep && !clips[0].input.title.empty()) {
    const core::Status st = io::write_trajectory_image(keep, clips[0].input);
    if (!st.ok()) std::fprintf(stderr, "%s\n", core::format_error(st.error()).c_str());
  }
  using io::ExrCompression;
  for (const Clip& c : clips) {
    const io::TrajectoryInput* in = &c.input;
    benchmark::RegisterBenchmark(("render/" + c.name).c_str(), [in](benchmark::State& s) {
      run(s, *in, Mode::Render, ExrCompression::Zip);
    })->Unit(benchmark::kMillisecond);
    for (ExrCompression z : {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zips, ExrCompression::Zip, ExrCompression::Piz}) {
      const std::string zname = std::string(io::exr_compression_name(z));
      benchmark::RegisterBenchmark(("encode/" + zname + "/" + c.name).c_str(),
                                   [in, z](benchmark::State& s) { run(s, *in, Mode::Encode, z); })
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("write/" + zname + "/" + c.name).c_str(),
                                   [in, z](benchmark::State& s) { run(s, *in, Mode::Write, z); })
          ->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
