#include "io/exr/trajectory_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfStringAttribute.h>

#include "io/exr/exr_internal.h"
#include "io/exr/trajectory_panels.h"
#include "io/exr/trajectory_raster.h"

namespace footfall::io {
namespace {

using core::ErrorCode;
using core::make_error;
using trajectory_detail::Canvas;

core::Status check(const TrajectoryInput& in, const TrajectoryImageOptions& o) {
  auto bad = [](const std::string& m) { return make_error(ErrorCode::InvalidArgument, "", 0, 0, m); };
  if (o.width < 256 || o.width > 8192 || o.height < 200 || o.height > 8192) {
    return bad("trajectory image size must be 256..8192 x 200..8192, got " + std::to_string(o.width) +
               "x" + std::to_string(o.height));
  }
  if (!std::isfinite(in.ground_y_m)) return bad("trajectory image ground height is not finite");
  if (!std::isfinite(in.frame_time_s) || in.frame_time_s < 0.0) {
    return bad("trajectory image frame time must be finite and >= 0, got " + std::to_string(in.frame_time_s));
  }
  const size_t n = in.root_m.size();
  if (n == 0) return bad("trajectory image needs at least one frame");
  auto check_points = [&](const std::vector<Eigen::Vector3d>& pts, const char* what,
                          bool may_be_empty) -> core::Status {
    if (pts.empty() && may_be_empty) return core::Ok{};
    if (pts.size() != n) {
      return bad(std::string(what) + " has " + std::to_string(pts.size()) + " frames, root has " +
                 std::to_string(n));
    }
    for (size_t f = 0; f < n; ++f) {
      if (!pts[f].allFinite()) {
        return make_error(ErrorCode::NonFinite, "", 0, 0,
                          std::string(what) + " is not finite at frame " + std::to_string(f));
      }
    }
    return core::Ok{};
  };
  if (auto st = check_points(in.root_m, "root", false); !st.ok()) return st;
  const char* names[2][2][2] = {{{"source left heel", "source left toe"}, {"source right heel", "source right toe"}},
                                {{"retargeted left heel", "retargeted left toe"},
                                 {"retargeted right heel", "retargeted right toe"}}};
  for (int version = 0; version < 2; ++version) {
    for (int side = 0; side < 2; ++side) {
      const FootTrajectory& t = version == 0 ? in.source[side] : in.retargeted[side];
      if (auto st = check_points(t.heel_m, names[version][side][0], false); !st.ok()) return st;
      if (auto st = check_points(t.toe_m, names[version][side][1], true); !st.ok()) return st;
    }
  }
  for (int side = 0; side < 2; ++side) {
    if (!in.contact[side].empty() && in.contact[side].size() != n) return bad("contact flags do not cover every frame");
  }
  if (!in.distorted.empty() && in.distorted.size() != n) return bad("distorted flags do not cover every frame");
  return core::Ok{};
}

// The canvas's 8-bit sRGB pixels, linearised, as T (float or half): one table look-up per
// channel, the table converted to T once.
template <typename T>
void linearise(const std::vector<std::uint8_t>& srgb, std::vector<T>* out) {
  static const std::array<T, 256> table = [] {
    std::array<T, 256> t{};
    const float* linear = trajectory_detail::srgb8_to_linear_table();
    for (size_t i = 0; i < 256; ++i) t[i] = T(linear[i]);
    return t;
  }();
  out->resize(srgb.size());
  T* o = out->data();
  for (size_t i = 0; i < srgb.size(); ++i) o[i] = table[srgb[i]];
}

// Per-thread buffers of encode and write: the canvas and the linear pixels. Kept between
// images (a few MB per thread at the default size) so a worker does not allocate, and
// fault in, fresh pages for every image.
struct EncodeBuffers {
  Canvas canvas;
  std::vector<half> halves;
  std::vector<float> floats;
};

// Draws the image into the thread's buffers and describes it as one EXR part.
exr_detail::PartToWrite make_part(const TrajectoryInput& input, const TrajectoryImageOptions& options) {
  thread_local EncodeBuffers buffers;
  trajectory_detail::draw_trajectory(buffers.canvas, input, options);
  const int w = options.width, h = options.height;
  const Imath::Box2i window(Imath::V2i(0, 0), Imath::V2i(w - 1, h - 1));
  exr_detail::PartToWrite part;
  Imf::Header& header = part.header;
  header = Imf::Header(window, window, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y,
                       exr_detail::to_imf(options.compression));
  // ZIP and ZIPS chunks are compressed by libdeflate at its fastest level, as the tensor's
  // (exr_internal.h, encode_parts); docs/formats.md has the measurements.
  const Imf::PixelType type = exr_detail::to_imf(options.pixel);
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(type));
  header.insert("footfall:kind", Imf::StringAttribute("trajectoryImage"));
  if (!input.title.empty()) header.insert("footfall:title", Imf::StringAttribute(input.title));
  const char* base = nullptr;
  size_t sample = 0;
  if (type == Imf::HALF) {
    linearise(buffers.canvas.pixels(), &buffers.halves);
    base = reinterpret_cast<const char*>(buffers.halves.data());
    sample = sizeof(half);
  } else {
    linearise(buffers.canvas.pixels(), &buffers.floats);
    base = reinterpret_cast<const char*>(buffers.floats.data());
    sample = sizeof(float);
  }
  const size_t row = 3 * sample * static_cast<size_t>(w);
  const char* names[3] = {"R", "G", "B"};
  Imf::FrameBuffer fb;
  for (size_t c = 0; c < 3; ++c) {
    fb.insert(names[c], Imf::Slice::Make(type, base + c * sample, window, 3 * sample, row));
  }
  part.lines = [fb](int, int) { return fb; };
  part.height = h;
  return part;
}

ExrOptions exr_options(const TrajectoryImageOptions& options) {
  ExrOptions exr;
  exr.pixel = options.pixel;
  exr.compression = options.compression;
  exr.write_via = options.write_via;
  return exr;
}

}  // namespace

Eigen::Vector2d main_travel_direction(const std::vector<Eigen::Vector3d>& root_m) {
  if (root_m.size() < 2) return {1.0, 0.0};
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : root_m) mean += Eigen::Vector2d(p.x(), p.z());
  mean /= static_cast<double>(root_m.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : root_m) {
    const Eigen::Vector2d d = Eigen::Vector2d(p.x(), p.z()) - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(root_m.size());
  // A clip that stays within about a centimetre has no direction of travel.
  if (cov.trace() < 1e-4) return {1.0, 0.0};
  // Largest eigenvector of the symmetric 2x2 covariance, in closed form.
  const double a = cov(0, 0), b = cov(0, 1), c = cov(1, 1);
  const double lambda = 0.5 * (a + c) + std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  Eigen::Vector2d dir = std::abs(b) > 1e-12 ? Eigen::Vector2d(lambda - c, b)
                                            : (a >= c ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1));
  dir.normalize();
  const Eigen::Vector2d travel(root_m.back().x() - root_m.front().x(), root_m.back().z() - root_m.front().z());
  const double along = travel.dot(dir);
  if (along < 0.0 || (along == 0.0 && dir.x() < 0.0)) dir = -dir;
  return dir;
}

core::Result<RgbImage> render_trajectory_image(const TrajectoryInput& in,
                                               const TrajectoryImageOptions& options) {
  if (auto st = check(in, options); !st.ok()) return st.error();
  Canvas canvas;
  trajectory_detail::draw_trajectory(canvas, in, options);
  RgbImage out;
  out.width = options.width;
  out.height = options.height;
  linearise(canvas.pixels(), &out.rgb);
  return out;
}

core::Result<std::string> encode_trajectory_image(const TrajectoryInput& input,
                                                  const TrajectoryImageOptions& options) {
  if (auto st = check(input, options); !st.ok()) return st.error();
  std::vector<exr_detail::PartToWrite> parts;
  parts.push_back(make_part(input, options));
  return exr_detail::encode_parts("", parts, exr_options(options));
}

core::Status write_trajectory_image(const std::string& path, const TrajectoryInput& input,
                                    const TrajectoryImageOptions& options) {
  if (auto st = check(input, options); !st.ok()) {
    core::Error e = st.error();
    e.file = path;
    return e;
  }
  std::vector<exr_detail::PartToWrite> parts;
  parts.push_back(make_part(input, options));
  return exr_detail::write_parts(path, parts, exr_options(options));
}

}  // namespace footfall::io
