// BVH parse throughput: Footfall's reader against assimp's BVH importer and against the
// floor (a bare std::from_chars loop over every token), on every BVH in the shared data,
// with all bytes already in memory. Single-threaded. Prints medians of several interleaved passes.
//
//   parse_bench [--reps N] [data folder]     (default: FOOTFALL_SHARED_DATA)
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "io/bvh/bvh_number.h"
#include "io/bvh/bvh_reader.h"
#include "io/file_bytes.h"

#if FOOTFALL_HAVE_ASSIMP
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#endif

namespace {

namespace fs = std::filesystem;
using footfall::io::detail::NumberScan;

struct File {
  std::string path;
  std::string bytes;
  long frames = 0;
};

struct Measurement {
  std::string name;
  double median_s = 0.0;
  double min_s = 0.0;
  double checksum = 0.0;
};

constexpr bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

struct Reader {
  std::string name;
  std::function<double()> pass;  // one pass over all files; returns a checksum
  std::vector<double> times;
  double checksum = 0.0;
};

// Passes are interleaved (reader 1, 2, 3, 4, 1, 2, ...) so load from other processes on a
// shared machine hits every reader alike and the ratios stay meaningful.
std::vector<Measurement> measure_interleaved(std::vector<Reader> readers, int reps) {
  for (Reader& r : readers) r.checksum = r.pass();  // warm-up (caches, allocator)
  for (int rep = 0; rep < reps; ++rep) {
    for (Reader& r : readers) {
      const auto t0 = std::chrono::steady_clock::now();
      r.checksum = r.pass();
      const auto t1 = std::chrono::steady_clock::now();
      r.times.push_back(std::chrono::duration<double>(t1 - t0).count());
    }
  }
  std::vector<Measurement> out;
  for (Reader& r : readers) {
    std::sort(r.times.begin(), r.times.end());
    out.push_back({r.name, r.times[r.times.size() / 2], r.times.front(), r.checksum});
  }
  return out;
}

double footfall_pass(const std::vector<File>& files) {
  double sum = 0.0;
  for (const File& f : files) {
    auto raw = footfall::io::parse_bvh(f.bytes, f.path);
    if (!raw.ok()) {
      std::fprintf(stderr, "%s\n", footfall::core::format_error(raw.error()).c_str());
      std::exit(1);
    }
    sum += static_cast<double>(raw->values.size()) + raw->values.back();
  }
  return sum;
}

// The floor: split on whitespace and hand every token to std::from_chars.
double from_chars_floor_pass(const std::vector<File>& files) {
  double sum = 0.0;
  for (const File& f : files) {
    const char* p = f.bytes.data();
    const char* end = p + f.bytes.size();
    while (p < end) {
      while (p < end && is_space(*p)) ++p;
      const char* token = p;
      while (p < end && !is_space(*p)) ++p;
      double v = 0.0;
      if (std::from_chars(token, p, v).ec == std::errc()) sum += v;
    }
  }
  return sum;
}

// The same bare loop with Footfall's scanner in place of std::from_chars.
double scanner_floor_pass(const std::vector<File>& files) {
  double sum = 0.0;
  for (const File& f : files) {
    const char* p = f.bytes.data();
    const char* end = p + f.bytes.size();
    while (p < end) {
      while (p < end && is_space(*p)) ++p;
      const char* token = p;
      while (p < end && !is_space(*p)) ++p;
      const char* q = token;
      double v = 0.0;
      if (footfall::io::detail::scan_bvh_number(&q, p, &v) == NumberScan::Ok) sum += v;
    }
  }
  return sum;
}

#if FOOTFALL_HAVE_ASSIMP
// importer: built once, outside the timed passes (its construction registers every format
// loader and post-process step, which is not the cost of reading a file).
double assimp_pass(Assimp::Importer& importer, const std::vector<File>& files) {
  double sum = 0.0;
  for (const File& f : files) {
    const aiScene* scene = importer.ReadFileFromMemory(f.bytes.data(), f.bytes.size(), 0, "bvh");
    if (!scene || scene->mNumAnimations == 0) {
      std::fprintf(stderr, "assimp failed on %s: %s\n", f.path.c_str(), importer.GetErrorString());
      std::exit(1);
    }
    sum += static_cast<double>(scene->mAnimations[0]->mChannels[0]->mNumPositionKeys);
  }
  return sum;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  int reps = 9;
  fs::path data = FOOTFALL_SHARED_DATA;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else {
      data = arg;
    }
  }
  std::vector<File> files;
  for (const char* folder : {"cmu-bvh", "cmu-bvh-alt", "bandai-namco"}) {
    std::error_code ec;
    if (!fs::is_directory(data / folder, ec)) continue;
    for (const auto& entry : fs::directory_iterator(data / folder)) {
      if (entry.path().extension() != ".bvh") continue;
      auto bytes = footfall::io::read_file_bytes(entry.path().string());
      if (!bytes.ok()) {
        std::fprintf(stderr, "%s\n", footfall::core::format_error(bytes.error()).c_str());
        return 1;
      }
      File f{entry.path().string(), std::move(*bytes), 0};
      auto raw = footfall::io::parse_bvh(f.bytes, f.path);
      if (!raw.ok()) {
        std::fprintf(stderr, "%s\n", footfall::core::format_error(raw.error()).c_str());
        return 1;
      }
      f.frames = static_cast<long>(raw->declared_frames);
      files.push_back(std::move(f));
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "no .bvh files under %s\n", data.string().c_str());
    return 1;
  }
  std::sort(files.begin(), files.end(), [](const File& a, const File& b) { return a.path < b.path; });
  double bytes = 0.0, frames = 0.0;
  for (const File& f : files) {
    bytes += static_cast<double>(f.bytes.size());
    frames += static_cast<double>(f.frames);
  }
  std::printf("%zu files, %.3f MB, %.0f frames, %d timed passes each (median reported)\n\n", files.size(),
              bytes / 1e6, frames, reps);

  std::vector<Reader> readers;
  readers.push_back({"footfall parse_bvh", [&] { return footfall_pass(files); }, {}, 0.0});
  readers.push_back({"floor: std::from_chars loop", [&] { return from_chars_floor_pass(files); }, {}, 0.0});
  readers.push_back({"footfall scanner in the floor loop", [&] { return scanner_floor_pass(files); }, {}, 0.0});
#if FOOTFALL_HAVE_ASSIMP
  Assimp::Importer importer;
  readers.push_back({"assimp ReadFileFromMemory", [&] { return assimp_pass(importer, files); }, {}, 0.0});
#endif
  const std::vector<Measurement> results = measure_interleaved(std::move(readers), reps);
  std::printf("| reader | median s/pass | MB/s | frames/s | best MB/s |\n|---|---:|---:|---:|---:|\n");
  for (const Measurement& m : results) {
    std::printf("| %s | %.4f | %.1f | %.0f | %.1f |\n", m.name.c_str(), m.median_s, bytes / 1e6 / m.median_s,
                frames / m.median_s, bytes / 1e6 / m.min_s);
  }
  const double footfall_s = results[0].median_s;
  std::printf("\nfootfall / floor (std::from_chars): %.2fx\n", results[1].median_s / footfall_s);
#if FOOTFALL_HAVE_ASSIMP
  std::printf("footfall / assimp: %.2fx\n", results.back().median_s / footfall_s);
#else
  std::printf("assimp: not found at configure time, not measured\n");
#endif
  return 0;
}
