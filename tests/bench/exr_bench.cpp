// EXR encoding measurements for docs/formats.md.
//
// Synthetic (write/, encode/, read/): a 31-joint x 7-channel motion tensor over 18,000
// frames (2.5 min at 120 fps), smooth motion with mocap-like noise, frame-rows layout.
// Real (clip/<clip>/...): the tensors of one clip as `footfall run` makes them: the clip
// loaded as every command loads it (pipeline::load_clip), retargeted (limb-vector) onto 4
// sampled bodies, global poses by forward kinematics, the pipeline's 12 per-frame channels.
// Clips: the bundled data/cmu-bvh/16_05.bvh (296 frames, 38 joints) and, when the shared
// corpus is present ($FOOTFALL_SHARED_DATA, else ../shared/data), cmu-bvh/01_03.bvh
// (4,511 frames).
//   clip/<clip>/encode/<layout>/<compression>/<pixel>  encode_motion_tensor of every tensor
//   clip/<clip>/assemble/<layout>/zip/float           assemble_multipart_exr of those bytes
//
//   cmake --preset bench && cmake --build --preset bench -j2
//   taskset -c 0 build/bench/tests/bench/exr_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one line)
//
// Counters: MB/s of float32 tensor data (frames x joints x 7 x 4 bytes, whatever the pixel
// type written), frames/s (frame_targets/s for the clip cases: one frame of one target's
// tensor), and ratio = file bytes / float32 tensor bytes (bytes: the encoded total).
// Counters of the single-threaded runs are per CPU second of the calling thread (robust on
// a shared machine); the pool:N runs set OpenEXR's global pool to N threads and use wall time.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <unistd.h>

#include "core/contacts.h"
#include "core/kinematics.h"
#include "core/motion.h"
#include "core/proportions.h"
#include "core/retarget.h"
#include "core/rotation.h"
#include "core/skeleton.h"
#include "io/exr/exr_multipart.h"
#include "io/exr/exr_options.h"
#include "io/exr/motion_tensor.h"
#include "io/exr/trajectory_image.h"
#include "pipeline/load_clip.h"

namespace {

using namespace footfall;

constexpr int kFrames = 18000;
constexpr int kJoints = 31;

// A CMU-like 31-joint hierarchy (root, two legs with toe end sites, spine, neck, head, two
// arms with hand end sites); offsets in metres.
core::Skeleton make_skeleton() {
  core::Skeleton s;
  auto add = [&](std::string name, int parent, Eigen::Vector3d offset, bool end = false) {
    core::Joint j;
    j.name = std::move(name);
    j.parent = parent;
    j.offset = offset;
    j.end_site = end;
    s.joints.push_back(j);
    return s.num_joints() - 1;
  };
  const int hips = add("Hips", -1, {0, 0.95, 0});
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 0.09 : -0.09;
    const std::string p = side == 0 ? "Left" : "Right";
    int j = add(p + "UpLeg", hips, {x, -0.05, 0});
    j = add(p + "Leg", j, {0, -0.43, 0});
    j = add(p + "Foot", j, {0, -0.42, 0});
    j = add(p + "ToeBase", j, {0, -0.05, 0.12});
    add(p + "Toe_End", j, {0, 0, 0.06}, true);
  }
  int spine = add("Spine", hips, {0, 0.1, 0});
  spine = add("Spine1", spine, {0, 0.12, 0});
  spine = add("Spine2", spine, {0, 0.12, 0});
  const int neck = add("Neck", spine, {0, 0.12, 0});
  const int head = add("Head", neck, {0, 0.1, 0});
  add("Head_End", head, {0, 0.15, 0}, true);
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 0.05 : -0.05;
    const std::string p = side == 0 ? "Left" : "Right";
    int j = add(p + "Shoulder", spine, {x, 0.1, 0});
    j = add(p + "Arm", j, {3 * x, 0, 0});
    j = add(p + "ForeArm", j, {5 * x, 0, 0});
    j = add(p + "Hand", j, {5 * x, 0, 0});
    add(p + "Thumb_End", j, {x, 0, 0.03}, true);
    j = add(p + "HandIndex", j, {x, 0, 0});
    add(p + "Hand_End", j, {x, 0, 0}, true);
  }
  return s;
}

struct Data {
  core::Skeleton skeleton = make_skeleton();
  core::Motion motion;
  core::GlobalPoses poses;
  io::TensorInput input;
  Data() {
    if (skeleton.num_joints() != kJoints) std::abort();
    motion.frame_time_s = 1.0 / 120.0;
    motion.resize(kFrames, kJoints);
    std::mt19937 rng(42);
    std::normal_distribution<double> noise_rad(0.0, core::deg_to_rad(0.3));
    for (int f = 0; f < kFrames; ++f) {
      const double t = f * motion.frame_time_s;
      for (int j = 0; j < kJoints; ++j) {
        motion.translation(f, j) = skeleton.joints[j].offset;
        if (skeleton.joints[j].end_site) continue;
        const Eigen::Vector3d euler(0.5 * std::sin(5.7 * t + j) + noise_rad(rng),
                                    0.3 * std::sin(2.9 * t + 0.5 * j) + noise_rad(rng),
                                    0.2 * std::cos(4.1 * t + j) + noise_rad(rng));
        motion.rotation(f, j) = core::euler_to_quaternion(euler, core::RotationOrder{});
      }
      // Walking around a 4 m circle with a little bounce.
      motion.translation(f, 0) = Eigen::Vector3d(4.0 * std::cos(0.2 * t), 0.95 + 0.03 * std::sin(11.4 * t),
                                                 4.0 * std::sin(0.2 * t));
    }
    poses = core::forward_kinematics(skeleton, motion);
    input.skeleton = &skeleton;
    input.motion = &motion;
    input.poses = &poses;
    input.fps = 120.0;
    input.scale = 0.6;
    input.footfall_version = "bench";
    input.frame_channel_names = {"root.x", "root.y", "root.z", "contact.left", "contact.right",
                                 "distorted", "reachable.left", "reachable.right"};
    for (int f = 0; f < kFrames; ++f) {
      const Eigen::Vector3d& r = poses.position(f, 0);
      const float c = (f / 60) % 2 == 0 ? 1.0f : 0.0f;
      input.frame_channels.insert(input.frame_channels.end(),
                                  {static_cast<float>(r.x()), static_cast<float>(r.y()),
                                   static_cast<float>(r.z()), c, 1.0f - c, 0.0f, 1.0f, 1.0f});
    }
    input.string_attributes = {{"source", "synthetic"}, {"sourceSha256", std::string(64, '0')}};
    // The layout the tables of docs/formats.md section 4 were measured in.
    input.layout = io::TensorLayout::FrameRows;
  }
};

const Data& data() {
  static const Data d;
  return d;
}

constexpr double kTensorBytes = double(kFrames) * kJoints * 7 * 4;

void set_counters(benchmark::State& state, size_t file_bytes) {
  const double n = static_cast<double>(state.iterations());
  state.counters["MB/s"] = benchmark::Counter(n * kTensorBytes / 1e6, benchmark::Counter::kIsRate);
  state.counters["frames/s"] = benchmark::Counter(n * kFrames, benchmark::Counter::kIsRate);
  state.counters["ratio"] = static_cast<double>(file_bytes) / kTensorBytes;
}

void encode(benchmark::State& state, io::ExrCompression c, io::ExrPixelType p, int threads) {
  const Data& d = data();
  if (!io::set_exr_global_thread_count(threads).ok()) state.SkipWithError("thread count");
  io::ExrOptions o;
  o.compression = c;
  o.pixel = p;
  o.threads = threads;
  size_t bytes = 0;
  for (auto _ : state) {
    auto r = io::encode_motion_tensor(d.input, o);
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      break;
    }
    bytes = r->size();
    benchmark::DoNotOptimize(r->data());
  }
  set_counters(state, bytes);
  (void)io::set_exr_global_thread_count(0);
}

void write(benchmark::State& state, io::ExrCompression c, io::ExrPixelType p, int threads,
           io::ExrWriteVia via) {
  const Data& d = data();
  if (!io::set_exr_global_thread_count(threads).ok()) state.SkipWithError("thread count");
  io::ExrOptions o;
  o.compression = c;
  o.pixel = p;
  o.threads = threads;
  o.write_via = via;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("footfall-exr-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "tensor.exr").string();
  for (auto _ : state) {
    auto st = io::write_motion_tensor(path, d.input, o);
    if (!st.ok()) {
      state.SkipWithError(st.error().message.c_str());
      break;
    }
  }
  set_counters(state, std::filesystem::file_size(path));
  std::filesystem::remove_all(dir);
  (void)io::set_exr_global_thread_count(0);
}

void read(benchmark::State& state, io::ExrCompression c) {
  const Data& d = data();
  (void)io::set_exr_global_thread_count(0);
  io::ExrOptions o;
  o.compression = c;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("footfall-exr-bench-read-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "tensor.exr").string();
  if (!io::write_motion_tensor(path, d.input, o).ok()) state.SkipWithError("write");
  for (auto _ : state) {
    auto t = io::read_motion_tensor(path);
    if (!t.ok()) {
      state.SkipWithError(t.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(t->positions.data());
  }
  set_counters(state, std::filesystem::file_size(path));
  std::filesystem::remove_all(dir);
}

// The trajectory image input of the first `frames` frames of the clip: heels and toes from
// the poses, the "retargeted" ones 1 cm higher, contacts from the per-frame channels, every
// 50th frame distorted.
io::TrajectoryInput trajectory_input(const Data& d, int frames) {
  io::TrajectoryInput in;
  const int feet[2][2] = {{3, 5}, {8, 10}};  // ankle, toe tip of each leg
  for (int f = 0; f < frames; ++f) {
    in.root_m.push_back(d.poses.position(f, 0));
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d heel = d.poses.position(f, feet[s][0]);
      const Eigen::Vector3d toe = d.poses.position(f, feet[s][1]);
      in.source[s].heel_m.push_back(heel);
      in.source[s].toe_m.push_back(toe);
      in.retargeted[s].heel_m.push_back(heel + Eigen::Vector3d(0, 0.01, 0));
      in.retargeted[s].toe_m.push_back(toe + Eigen::Vector3d(0, 0.01, 0));
      in.contact[s].push_back(d.input.frame_channels[static_cast<size_t>(f) * 8 + 3 + static_cast<size_t>(s)] > 0.5f);
    }
    in.distorted.push_back(f % 50 == 0);
  }
  return in;
}

// The trajectory image of the whole clip.
void trajectory(benchmark::State& state) {
  const Data& d = data();
  (void)io::set_exr_global_thread_count(0);
  const io::TrajectoryInput in = trajectory_input(d, kFrames);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("footfall-exr-bench-traj-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "trajectory.exr").string();
  for (auto _ : state) {
    auto st = io::write_trajectory_image(path, in);
    if (!st.ok()) {
      state.SkipWithError(st.error().message.c_str());
      break;
    }
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * kFrames,
                                                  benchmark::Counter::kIsRate);
  state.counters["file_kB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e3;
  std::filesystem::remove_all(dir);
}

// A pipeline-sized trajectory image: the first `frames` frames of the same clip (the
// pipeline's images average about 700 frames), render only or render + write with one
// compression. CPU time of the calling thread.
void trajectory_short(benchmark::State& state, int frames, bool write, io::ExrCompression compression) {
  const Data& d = data();
  (void)io::set_exr_global_thread_count(0);
  const io::TrajectoryInput in = trajectory_input(d, frames);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("footfall-exr-bench-trajs-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "trajectory.exr").string();
  io::TrajectoryImageOptions options;
  options.compression = compression;
  for (auto _ : state) {
    if (write) {
      auto st = io::write_trajectory_image(path, in, options);
      if (!st.ok()) {
        state.SkipWithError(st.error().message.c_str());
        break;
      }
    } else {
      auto image = io::render_trajectory_image(in, options);
      benchmark::DoNotOptimize(image.value().rgb.data());
    }
  }
  if (write) state.counters["file_kB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e3;
  std::filesystem::remove_all(dir);
}


// The tensors of one real clip (see the top of the file).
constexpr int kClipTargets = 4;

struct ClipTensors {
  std::string name;
  struct Target {
    core::RetargetResult result;
    core::GlobalPoses poses;
    io::TensorInput input;
  };
  std::vector<Target> targets;  // stable addresses once filled: TensorInput points into them
  double raw_bytes = 0;         // float32 bytes of every tensor: frames x joints x 7 x 4
  double frame_targets = 0;     // frames x targets

  explicit ClipTensors(const std::string& path) {
    name = std::filesystem::path(path).stem().string();
    auto l = pipeline::load_clip(path);
    if (!l.ok()) {
      std::fprintf(stderr, "%s\n", core::format_error(l.error()).c_str());
      std::abort();
    }
    const pipeline::LoadedClip& clip = l.value();
    const core::FootContacts contacts =
        core::detect_contacts(clip.poses, clip.clip.motion.frame_time_s, clip.legs, clip.floor.height_m);
    const std::vector<core::BodyProportions> bodies = core::sample_proportions(7, kClipTargets, core::SamplingSpec{});
    targets.resize(bodies.size());
    for (size_t b = 0; b < bodies.size(); ++b) {
      auto skeleton = core::apply_proportions(clip.clip.skeleton, clip.legs, bodies[b]);
      if (!skeleton.ok()) std::abort();
      core::RetargetOptions options;
      options.method = core::RetargetMethod::LimbVector;
      auto r = core::retarget(clip.clip, clip.legs, skeleton.value(), options);
      if (!r.ok()) std::abort();
      Target& t = targets[b];
      t.result = std::move(r.value());
      t.poses = core::forward_kinematics(t.result.skeleton, t.result.motion);
      io::TensorInput& in = t.input;
      in.skeleton = &t.result.skeleton;
      in.motion = &t.result.motion;
      in.poses = &t.poses;
      in.fps = t.result.motion.fps();
      in.scale = t.result.scale;
      in.footfall_version = "bench";
      // The pipeline's channels (pipeline/artefacts/tensor_artefact.cpp); the quality flags
      // are rare, so zero here.
      in.frame_channel_names = {"root.x",      "root.y",   "root.z",  "contact.left", "contact.right",
                                "penetration", "floating", "sliding", "drift",        "distorted",
                                "reachable.left", "reachable.right"};
      const int frames = t.result.motion.num_frames;
      for (int f = 0; f < frames; ++f) {
        const Eigen::Vector3d& root = t.poses.position(f, 0);
        const auto bit = [](bool v) { return v ? 1.0f : 0.0f; };
        in.frame_channels.insert(in.frame_channels.end(),
                                 {static_cast<float>(root.x()), static_cast<float>(root.y()),
                                  static_cast<float>(root.z()), bit(contacts.foot(f, 0)), bit(contacts.foot(f, 1)),
                                  0.0f, 0.0f, 0.0f, 0.0f, 0.0f, bit(t.result.reachable(f, core::Side::Left)),
                                  bit(t.result.reachable(f, core::Side::Right))});
      }
      in.string_attributes = {{"source", path}, {"target", "sampled body " + std::to_string(b)},
                              {"method", "limb-vector"}};
      raw_bytes += double(frames) * t.result.skeleton.num_joints() * 7 * 4;
      frame_targets += frames;
    }
  }
};

// The bundled clip always; the long shared-corpus clip when present.
const std::vector<std::unique_ptr<ClipTensors>>& clips() {
  static const std::vector<std::unique_ptr<ClipTensors>> all = [] {
    std::vector<std::unique_ptr<ClipTensors>> v;
    v.push_back(std::make_unique<ClipTensors>(std::string(FOOTFALL_SOURCE_DIR) + "/data/cmu-bvh/16_05.bvh"));
    const char* env = std::getenv("FOOTFALL_SHARED_DATA");
    const std::string shared = std::string(env ? env : FOOTFALL_SHARED_DATA) + "/cmu-bvh/01_03.bvh";
    if (std::filesystem::exists(shared)) v.push_back(std::make_unique<ClipTensors>(shared));
    return v;
  }();
  return all;
}

void set_clip_counters(benchmark::State& state, const ClipTensors& clip, size_t bytes) {
  const double n = static_cast<double>(state.iterations());
  state.counters["MB/s"] = benchmark::Counter(n * clip.raw_bytes / 1e6, benchmark::Counter::kIsRate);
  state.counters["frame_targets/s"] = benchmark::Counter(n * clip.frame_targets, benchmark::Counter::kIsRate);
  state.counters["ratio"] = static_cast<double>(bytes) / clip.raw_bytes;
  state.counters["bytes"] = static_cast<double>(bytes);
}

io::ExrOptions clip_options(io::ExrCompression c, io::ExrPixelType p) {
  io::ExrOptions o;
  o.compression = c;
  o.pixel = p;
  return o;
}

// encode_motion_tensor of every tensor of the clip, one after the other on this thread.
void clip_encode(benchmark::State& state, const ClipTensors& clip, io::TensorLayout layout, io::ExrCompression c,
                 io::ExrPixelType p) {
  (void)io::set_exr_global_thread_count(0);
  const io::ExrOptions o = clip_options(c, p);
  std::vector<io::TensorInput> inputs;
  for (const auto& t : clip.targets) {
    inputs.push_back(t.input);
    inputs.back().layout = layout;
  }
  size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const io::TensorInput& in : inputs) {
      auto r = io::encode_motion_tensor(in, o);
      if (!r.ok()) {
        state.SkipWithError(r.error().message.c_str());
        return;
      }
      bytes += r->size();
      benchmark::DoNotOptimize(r->data());
    }
  }
  set_clip_counters(state, clip, bytes);
}

// assemble_multipart_exr of the clip's encoded tensors (encoded once, outside the loop).
void clip_assemble(benchmark::State& state, const ClipTensors& clip, io::TensorLayout layout, io::ExrCompression c) {
  (void)io::set_exr_global_thread_count(0);
  const io::ExrOptions o = clip_options(c, io::ExrPixelType::Float);
  std::vector<std::string> encoded;
  std::vector<io::NamedExr> items;
  for (size_t i = 0; i < clip.targets.size(); ++i) {
    io::TensorInput in = clip.targets[i].input;
    in.layout = layout;
    auto r = io::encode_motion_tensor(in, o);
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    encoded.push_back(std::move(r.value()));
  }
  for (size_t i = 0; i < encoded.size(); ++i) items.push_back({"body-" + std::to_string(i) + "/limb-vector", encoded[i]});
  size_t bytes = 0;
  for (auto _ : state) {
    auto r = io::assemble_multipart_exr(items);
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    bytes = r->size();
    benchmark::DoNotOptimize(r->data());
  }
  set_clip_counters(state, clip, bytes);
}

void register_clip_benchmarks() {
  using io::ExrCompression;
  for (const auto& clip : clips()) {
    for (io::TensorLayout layout : {io::TensorLayout::TimeRows, io::TensorLayout::FrameRows}) {
      const std::string l(io::tensor_layout_name(layout));
      for (io::ExrPixelType p : {io::ExrPixelType::Float, io::ExrPixelType::Half}) {
        for (ExrCompression c : {ExrCompression::None, ExrCompression::Zips, ExrCompression::Zip, ExrCompression::Piz}) {
          const std::string name = "clip/" + clip->name + "/encode/" + l + "/" + std::string(io::exr_compression_name(c)) +
                                   "/" + (p == io::ExrPixelType::Float ? "float" : "half");
          const ClipTensors* x = clip.get();
          benchmark::RegisterBenchmark(name.c_str(), [x, layout, c, p](benchmark::State& s) {
            clip_encode(s, *x, layout, c, p);
          })->Unit(benchmark::kMillisecond)->MinTime(0.3);
        }
      }
      const std::string name = "clip/" + clip->name + "/assemble/" + l + "/zip/float";
      const ClipTensors* x = clip.get();
      benchmark::RegisterBenchmark(name.c_str(), [x, layout](benchmark::State& s) {
        clip_assemble(s, *x, layout, ExrCompression::Zip);
      })->Unit(benchmark::kMillisecond)->MinTime(0.3);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  using io::ExrCompression;
  using io::ExrPixelType;
  benchmark::Initialize(&argc, argv);
  register_clip_benchmarks();
  const ExrCompression all[] = {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zips,
                                ExrCompression::Zip, ExrCompression::Piz};
  const auto temp_file = io::ExrWriteVia::TempFile;
  // Default write path (temporary file + rename), one thread, every lossless compression.
  for (ExrPixelType p : {ExrPixelType::Float, ExrPixelType::Half}) {
    for (ExrCompression c : all) {
      const std::string name = std::string("write/") + std::string(io::exr_compression_name(c)) + "/" +
                               (p == ExrPixelType::Float ? "float" : "half") + "/threads:0";
      benchmark::RegisterBenchmark(name.c_str(),
                                   [c, p, temp_file](benchmark::State& s) { write(s, c, p, 0, temp_file); })
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.5);
    }
  }
  // OpenEXR's global pool: wall time.
  for (ExrCompression c : {ExrCompression::Zips, ExrCompression::Zip, ExrCompression::Piz}) {
    for (int threads : {0, 1, 2}) {
      const std::string name = std::string("write/") + std::string(io::exr_compression_name(c)) +
                               "/float/pool:" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(), [c, threads, temp_file](benchmark::State& s) {
        write(s, c, ExrPixelType::Float, threads, temp_file);
      })
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.5)
          ->UseRealTime();
    }
  }
  // Temporary file vs memory buffer, and pure in-memory encoding.
  for (ExrCompression c : {ExrCompression::None, ExrCompression::Zip}) {
    const std::string memory = std::string("write/") + std::string(io::exr_compression_name(c)) + "/float/via-memory";
    benchmark::RegisterBenchmark(memory.c_str(), [c](benchmark::State& s) {
      write(s, c, ExrPixelType::Float, 0, io::ExrWriteVia::Memory);
    })
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
    const std::string encode_name = std::string("encode/") + std::string(io::exr_compression_name(c)) + "/float";
    benchmark::RegisterBenchmark(encode_name.c_str(), [c](benchmark::State& s) { encode(s, c, ExrPixelType::Float, 0); })
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
  }
  for (ExrCompression c : {ExrCompression::None, ExrCompression::Zip}) {
    const std::string name = std::string("read/") + std::string(io::exr_compression_name(c)) + "/float";
    benchmark::RegisterBenchmark(name.c_str(), [c](benchmark::State& s) { read(s, c); })
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark("trajectory-image/1024x512", trajectory)->Unit(benchmark::kMillisecond)->MinTime(0.5);
  benchmark::RegisterBenchmark("trajectory-image/1024x512/720-frames/render", [](benchmark::State& s) {
    trajectory_short(s, 720, false, ExrCompression::Zip);
  })->Unit(benchmark::kMillisecond)->MinTime(0.5);
  for (ExrCompression c : {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zip}) {
    const std::string name = std::string("trajectory-image/1024x512/720-frames/write/") +
                             std::string(io::exr_compression_name(c));
    benchmark::RegisterBenchmark(name.c_str(), [c](benchmark::State& s) { trajectory_short(s, 720, true, c); })
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
