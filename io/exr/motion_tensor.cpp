#include "io/exr/motion_tensor.h"

#include <cmath>
#include <exception>
#include <limits>
#include <set>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFloatVectorAttribute.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfStringVectorAttribute.h>

#include "core/ascii.h"
#include "io/exr/exr_internal.h"

namespace footfall::io {
namespace {

using core::ErrorCode;
using core::make_error;

constexpr const char* kRotChannels[4] = {"rot.x", "rot.y", "rot.z", "rot.w"};
constexpr const char* kPosChannels[3] = {"pos.x", "pos.y", "pos.z"};
constexpr const char* kFrameIndexChannel = "frame";
constexpr const char* kPrefix = "footfall:";
// Attributes the writer owns; callers' string attributes may not reuse these names.
const std::set<std::string>& reserved_keys() {
  static const std::set<std::string> keys = {
      "jointNames", "parents", "endSites", "fps", "scale", "formatVersion", "units", "upAxis",
      "channelOrder", "rotationSpace", "positionSpace", "footfallVersion", "frameChannels", "layout"};
  return keys;
}
// Reading allocates frames x joints x 7 floats; refuse headers that would need more.
constexpr std::int64_t kMaxSamples = std::int64_t{1} << 28;

std::string key(const std::string& name) { return std::string(kPrefix) + name; }

core::Status check_input(const std::string& path, const TensorInput& in) {
  auto bad = [&](const std::string& m) {
    return make_error(ErrorCode::InvalidArgument, path, 0, 0, m);
  };
  if (!in.skeleton || !in.motion || !in.poses) return bad("skeleton, motion and poses are required");
  const int joints = in.skeleton->num_joints();
  if (joints <= 0) return bad("the skeleton has no joints");
  if (in.motion->num_joints != joints || in.poses->num_joints != joints) {
    return bad("motion has " + std::to_string(in.motion->num_joints) + " joints and poses " +
               std::to_string(in.poses->num_joints) + ", skeleton has " + std::to_string(joints));
  }
  const int frames = in.motion->num_frames;
  if (frames <= 0) return bad("the motion has no frames");
  if (in.poses->num_frames != frames) {
    return bad("poses have " + std::to_string(in.poses->num_frames) + " frames, motion has " +
               std::to_string(frames));
  }
  const size_t n = static_cast<size_t>(frames) * static_cast<size_t>(joints);
  if (in.motion->rotations.size() != n || in.poses->positions.size() != n) {
    return bad("motion or pose arrays do not hold frames x joints entries");
  }
  if (static_cast<std::int64_t>(n) > kMaxSamples) {
    return make_error(ErrorCode::TooLarge, path, 0, 0,
                      std::to_string(frames) + " frames x " + std::to_string(joints) +
                          " joints is over the tensor limit of 2^28 pixels");
  }
  if (!(in.fps > 0.0) || !std::isfinite(in.fps)) return bad("fps must be finite and > 0");
  if (!std::isfinite(in.scale)) return bad("scale must be finite");
  std::set<std::string> seen;
  for (const auto& name : in.frame_channel_names) {
    if (name.empty()) return bad("a per-frame channel has an empty name");
    if (name == kFrameIndexChannel) return bad("per-frame channel name 'frame' is reserved");
    if (!seen.insert(name).second) return bad("per-frame channel '" + name + "' appears twice");
  }
  const size_t nc = in.frame_channel_names.size();
  if (in.frame_channels.size() != static_cast<size_t>(frames) * nc) {
    return bad("frame_channels holds " + std::to_string(in.frame_channels.size()) +
               " values, expected frames x " + std::to_string(nc));
  }
  for (const auto& [k, v] : in.string_attributes) {
    if (k.empty()) return bad("a string attribute has an empty key");
    if (reserved_keys().count(k)) return bad("string attribute '" + k + "' is set by the writer");
  }
  return core::Ok{};
}

core::Error non_finite(const std::string& path, const std::string& what, int frame, int joint) {
  return make_error(ErrorCode::NonFinite, path, 0, 0,
                    what + " is not finite at frame " + std::to_string(frame) + ", joint " +
                        std::to_string(joint));
}

// The standard framesPerSecond attribute, for whole rates and NTSC-style n/1.001 rates.
bool fps_rational(double fps, Imf::Rational* out) {
  const double whole = std::round(fps);
  if (std::abs(fps - whole) < 1e-9 * fps && whole <= 1e6) {
    *out = Imf::Rational(static_cast<int>(whole), 1);
    return true;
  }
  const double ntsc = std::round(fps * 1.001);
  if (std::abs(fps * 1.001 - ntsc) < 1e-6 * fps && ntsc <= 1e6) {
    *out = Imf::Rational(static_cast<int>(ntsc) * 1000, 1001);
    return true;
  }
  return false;
}

// Frame-rows: frames per block handed to OpenEXR: a multiple of every chunk height (ZIP 16,
// PIZ 32), and small enough (256 x 31 joints x 28 bytes = 222 KB) to stay in cache.
constexpr int kBlockFrames = 256;
// Time-rows: joints (scanlines) per block: one ZIP chunk, 16 x frames x 28 bytes (450 KB
// for 1,000 frames).
constexpr int kBlockJoints = 16;

// Pixel blocks behind the frame buffers; they live as long as the write.
struct Buffers {
  std::vector<float> rot, pos;           // one block, float32
  std::vector<half> rot_half, pos_half;  // one block, when the file is half (OpenEXR 3.1
                                         // converts pixel types only when reading)
  std::vector<float> frame_data;         // the whole frames part (small)
  int frame_stride = 0;                  // floats per frame row in frame_data
};

core::Result<std::vector<exr_detail::PartToWrite>> build_parts(const std::string& path,
                                                               const TensorInput& in,
                                                               const ExrOptions& options,
                                                               Buffers* buf) {
  if (auto st = check_input(path, in); !st.ok()) return st.error();
  const int frames = in.motion->num_frames;
  const int joints = in.skeleton->num_joints();

  // Check every value before anything is written, so the blocks can be filled blindly.
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < joints; ++j) {
      const size_t i = in.motion->index(f, j);
      if (!in.motion->rotations[i].coeffs().allFinite()) return non_finite(path, "rotation", f, j);
      if (!in.poses->positions[i].allFinite()) return non_finite(path, "position", f, j);
    }
  }
  // Frames part: the frame index first, then the caller's channels, one record per frame.
  const size_t nc = in.frame_channel_names.size();
  buf->frame_stride = static_cast<int>(nc + 1);
  buf->frame_data.resize(static_cast<size_t>(frames) * (nc + 1));
  for (int f = 0; f < frames; ++f) {
    float* row = buf->frame_data.data() + static_cast<size_t>(f) * (nc + 1);
    row[0] = static_cast<float>(f);
    for (size_t c = 0; c < nc; ++c) {
      const float v = in.frame_channels[static_cast<size_t>(f) * nc + c];
      if (!std::isfinite(v)) {
        return make_error(ErrorCode::NonFinite, path, 0, 0,
                          "per-frame channel '" + in.frame_channel_names[c] +
                              "' is not finite at frame " + std::to_string(f));
      }
      row[c + 1] = v;
    }
  }

  const bool time_rows = in.layout == TensorLayout::TimeRows;
  // Width and height of the joints part: x runs along time in time-rows.
  const int width = time_rows ? frames : joints;
  const int height = time_rows ? joints : frames;
  const Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(width - 1, height - 1));
  const std::string layout(tensor_layout_name(in.layout));
  const Imf::Compression compression = exr_detail::to_imf(options.compression);
  std::vector<exr_detail::PartToWrite> parts(2);

  // Part "joints".
  {
    Imf::Header& h = parts[0].header;
    h = Imf::Header(display, display, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y, compression);
    h.setName(kMotionTensorJointsPart);
    h.setType(Imf::SCANLINEIMAGE);
    const Imf::PixelType type = exr_detail::to_imf(options.pixel);
    for (const char* c : kRotChannels) h.channels().insert(c, Imf::Channel(type));
    for (const char* c : kPosChannels) h.channels().insert(c, Imf::Channel(type));

    Imf::StringVector names;
    Imf::FloatVector parents, end_sites;
    for (const auto& jt : in.skeleton->joints) {
      names.push_back(jt.name);
      parents.push_back(static_cast<float>(jt.parent));
      end_sites.push_back(jt.end_site ? 1.0f : 0.0f);
    }
    h.insert(key("jointNames"), Imf::StringVectorAttribute(names));
    h.insert(key("parents"), Imf::FloatVectorAttribute(parents));
    h.insert(key("endSites"), Imf::FloatVectorAttribute(end_sites));
    h.insert(key("fps"), Imf::DoubleAttribute(in.fps));
    h.insert(key("scale"), Imf::DoubleAttribute(in.scale));
    h.insert(key("formatVersion"), Imf::IntAttribute(kMotionTensorFormatVersion));
    h.insert(key("layout"), Imf::StringAttribute(layout));
    h.insert(key("units"), Imf::StringAttribute("m"));
    h.insert(key("upAxis"), Imf::StringAttribute("Y"));
    h.insert(key("channelOrder"), Imf::StringAttribute("rot.x rot.y rot.z rot.w pos.x pos.y pos.z"));
    h.insert(key("rotationSpace"), Imf::StringAttribute("local (relative to the parent joint)"));
    h.insert(key("positionSpace"), Imf::StringAttribute("world, metres, Y up"));
    h.insert(key("footfallVersion"),
             Imf::StringAttribute(in.footfall_version.empty() ? "unknown" : in.footfall_version));
    for (const auto& [k, v] : in.string_attributes) h.insert(key(k), Imf::StringAttribute(v));
    Imf::Rational rate;
    if (fps_rational(in.fps, &rate)) Imf::addFramesPerSecond(h, rate);

    const bool as_half = type == Imf::HALF;
    // One block: block_rows scanlines of `width` pixels.
    const int block_rows = time_rows ? kBlockJoints : kBlockFrames;
    const size_t block_pixels = static_cast<size_t>(block_rows) * static_cast<size_t>(width);
    buf->rot.resize(block_pixels * 4);
    buf->pos.resize(block_pixels * 3);
    if (as_half) {
      buf->rot_half.resize(block_pixels * 4);
      buf->pos_half.resize(block_pixels * 3);
    }
    const core::Motion* motion = in.motion;
    const core::GlobalPoses* poses = in.poses;
    parts[0].block_lines = block_rows;
    parts[0].lines = [buf, motion, poses, frames, joints, width, time_rows, type, as_half](int first, int count) {
      // Block pixel i (row-major over the block's rows) holds (frame, joint) = at(i).
      const auto fill = [&](size_t i, int f, int j) {
        const size_t src = static_cast<size_t>(f) * static_cast<size_t>(joints) + static_cast<size_t>(j);
        const Eigen::Quaterniond& q = motion->rotations[src];
        const Eigen::Vector3d& p = poses->positions[src];
        float* r = &buf->rot[i * 4];
        r[0] = static_cast<float>(q.x());
        r[1] = static_cast<float>(q.y());
        r[2] = static_cast<float>(q.z());
        r[3] = static_cast<float>(q.w());
        float* x = &buf->pos[i * 3];
        x[0] = static_cast<float>(p.x());
        x[1] = static_cast<float>(p.y());
        x[2] = static_cast<float>(p.z());
      };
      const size_t row_pixels = static_cast<size_t>(width);
      const size_t n = static_cast<size_t>(count) * row_pixels;
      if (time_rows) {
        // Rows are joints first .. first + count - 1; frame-major source order for locality.
        for (int f = 0; f < frames; ++f) {
          for (int r = 0; r < count; ++r) fill(static_cast<size_t>(r) * row_pixels + static_cast<size_t>(f), f, first + r);
        }
      } else {
        for (int r = 0; r < count; ++r) {
          for (int j = 0; j < joints; ++j) fill(static_cast<size_t>(r) * row_pixels + static_cast<size_t>(j), first + r, j);
        }
      }
      if (as_half) {
        std::copy(buf->rot.begin(), buf->rot.begin() + static_cast<std::ptrdiff_t>(n * 4), buf->rot_half.begin());
        std::copy(buf->pos.begin(), buf->pos.begin() + static_cast<std::ptrdiff_t>(n * 3), buf->pos_half.begin());
      }
      const size_t sample = as_half ? sizeof(half) : sizeof(float);
      const char* rot = as_half ? reinterpret_cast<const char*>(buf->rot_half.data())
                                : reinterpret_cast<const char*>(buf->rot.data());
      const char* pos = as_half ? reinterpret_cast<const char*>(buf->pos_half.data())
                                : reinterpret_cast<const char*>(buf->pos.data());
      const Imath::V2i origin(0, first);
      Imf::FrameBuffer fb;
      for (int k = 0; k < 4; ++k) {
        fb.insert(kRotChannels[k], Imf::Slice::Make(type, rot + static_cast<size_t>(k) * sample, origin, width,
                                                    count, 4 * sample, 4 * sample * row_pixels));
      }
      for (int k = 0; k < 3; ++k) {
        fb.insert(kPosChannels[k], Imf::Slice::Make(type, pos + static_cast<size_t>(k) * sample, origin, width,
                                                    count, 3 * sample, 3 * sample * row_pixels));
      }
      return fb;
    };
    parts[0].height = height;
  }
  // Part "frames": one pixel per frame (time-rows: one row; frame-rows: one column), float32
  // always (root positions need float precision).
  {
    const Imath::Box2i data(Imath::V2i(0, 0), time_rows ? Imath::V2i(frames - 1, 0) : Imath::V2i(0, frames - 1));
    Imf::Header& h = parts[1].header;
    // Shared attributes (display window, pixel aspect) must match across parts.
    h = Imf::Header(display, data, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y, compression);
    h.setName(kMotionTensorFramesPart);
    h.setType(Imf::SCANLINEIMAGE);
    h.channels().insert(kFrameIndexChannel, Imf::Channel(Imf::FLOAT));
    for (const auto& name : in.frame_channel_names) h.channels().insert(name, Imf::Channel(Imf::FLOAT));
    h.insert(key("fps"), Imf::DoubleAttribute(in.fps));
    h.insert(key("formatVersion"), Imf::IntAttribute(kMotionTensorFormatVersion));
    h.insert(key("layout"), Imf::StringAttribute(layout));
    Imf::StringVector channel_names{kFrameIndexChannel};
    channel_names.insert(channel_names.end(), in.frame_channel_names.begin(),
                         in.frame_channel_names.end());
    h.insert(key("frameChannels"), Imf::StringVectorAttribute(channel_names));

    // frame_data is frame-major, one record of frame_stride floats per frame; the part is
    // one pixel thick, so the same stride steps frames along x (time-rows) or y (frame-rows).
    const size_t stride = sizeof(float) * static_cast<size_t>(buf->frame_stride);
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < channel_names.size(); ++c) {
      fb.insert(channel_names[c], Imf::Slice::Make(Imf::FLOAT, buf->frame_data.data() + c, data,
                                                   stride, stride));
    }
    parts[1].lines = [fb](int, int) { return fb; };
    parts[1].height = time_rows ? 1 : frames;
  }
  return parts;
}

core::Error syntax(const std::string& path, const std::string& m) {
  return make_error(ErrorCode::Syntax, path, 0, 0, m);
}

template <typename A>
const A* find_attr(const Imf::Header& h, const std::string& name) {
  return h.findTypedAttribute<A>(key(name));
}

// The part names of tensor `name` ("" = the single-tensor file).
std::string part_name(const std::string& name, const char* part) {
  return name.empty() ? std::string(part) : name + "/" + part;
}

// The layout a joints part declares: version 1 is frame-rows (it predates footfall:layout),
// version 2 names its layout.
core::Result<TensorLayout> declared_layout(const std::string& path, const Imf::Header& jh, int version) {
  if (version == 1) return TensorLayout::FrameRows;
  if (version != kMotionTensorFormatVersion) {
    return syntax(path, "motion tensor format version " + std::to_string(version) +
                            " is not one this reader knows (1 and " +
                            std::to_string(kMotionTensorFormatVersion) + ")");
  }
  const auto* layout = find_attr<Imf::StringAttribute>(jh, "layout");
  if (!layout) return syntax(path, "format version 2 joints part lacks footfall:layout");
  TensorLayout out;
  if (!parse_tensor_layout(layout->value(), &out)) {
    return syntax(path, "footfall:layout '" + layout->value() + "' is not a layout this reader knows (" +
                            core::enum_names_text<TensorLayout>(kTensorLayoutNames) + ")");
  }
  return out;
}

core::Result<MotionTensor> read_tensor_throwing(const std::string& path, const std::string& tensor) {
  Imf::MultiPartInputFile file(path.c_str(), 0);
  const std::string joints_name = part_name(tensor, kMotionTensorJointsPart);
  const std::string frames_name = part_name(tensor, kMotionTensorFramesPart);
  int joints_part = -1, frames_part = -1;
  for (int i = 0; i < file.parts(); ++i) {
    const Imf::Header& h = file.header(i);
    if (!h.hasName()) continue;
    if (h.name() == joints_name) joints_part = i;
    if (h.name() == frames_name) frames_part = i;
  }
  if (joints_part < 0 || frames_part < 0) {
    const std::string missing = joints_part < 0 ? joints_name : frames_name;
    return syntax(path, (tensor.empty() ? std::string("not a motion tensor") : "no motion tensor '" + tensor + "'") +
                            ": the file has no part '" + missing + "'");
  }
  const Imf::Header& jh = file.header(joints_part);
  const Imf::Header& fh = file.header(frames_part);
  if (!jh.hasType() || jh.type() != Imf::SCANLINEIMAGE || !fh.hasType() ||
      fh.type() != Imf::SCANLINEIMAGE) {
    return syntax(path, "motion tensor parts must be scanline images");
  }
  MotionTensor t;
  const auto* version = find_attr<Imf::IntAttribute>(jh, "formatVersion");
  if (!version) return syntax(path, "joints part lacks footfall:formatVersion");
  t.format_version = version->value();
  auto layout = declared_layout(path, jh, t.format_version);
  if (!layout.ok()) return layout.error();
  t.layout = layout.value();
  const bool time_rows = t.layout == TensorLayout::TimeRows;

  const Imath::Box2i jw = jh.dataWindow();
  const Imath::Box2i fw = fh.dataWindow();
  const std::int64_t width = std::int64_t{jw.max.x} - jw.min.x + 1;
  const std::int64_t height = std::int64_t{jw.max.y} - jw.min.y + 1;
  if (width <= 0 || height <= 0 || width * height > kMaxSamples) {
    return make_error(ErrorCode::TooLarge, path, 0, 0, "joints part data window is empty or too large");
  }
  const std::int64_t fwidth = std::int64_t{fw.max.x} - fw.min.x + 1;
  const std::int64_t fheight = std::int64_t{fw.max.y} - fw.min.y + 1;
  if (time_rows ? (fheight != 1 || fwidth != width) : (fwidth != 1 || fheight != height)) {
    return syntax(path, time_rows ? "frames part must be 1 pixel tall and as wide as the joints part (time-rows)"
                                  : "frames part must be 1 pixel wide and as tall as the joints part (frame-rows)");
  }
  t.num_joints = static_cast<int>(time_rows ? height : width);
  t.num_frames = static_cast<int>(time_rows ? width : height);

  const auto* names = find_attr<Imf::StringVectorAttribute>(jh, "jointNames");
  const auto* parents = find_attr<Imf::FloatVectorAttribute>(jh, "parents");
  const auto* end_sites = find_attr<Imf::FloatVectorAttribute>(jh, "endSites");
  const auto* fps = find_attr<Imf::DoubleAttribute>(jh, "fps");
  const auto* scale = find_attr<Imf::DoubleAttribute>(jh, "scale");
  if (!names || !parents || !end_sites || !fps || !scale) {
    return syntax(path, "joints part lacks footfall:jointNames, parents, endSites, fps or scale");
  }
  const size_t nj = static_cast<size_t>(t.num_joints);
  if (names->value().size() != nj || parents->value().size() != nj || end_sites->value().size() != nj) {
    return syntax(path, "footfall:jointNames/parents/endSites do not list one entry per joint");
  }
  t.joint_names = names->value();
  for (size_t j = 0; j < nj; ++j) {
    const float p = parents->value()[j];
    if (!(p >= -1.0f && p < static_cast<float>(j)) || p != std::floor(p)) {
      return syntax(path, "footfall:parents[" + std::to_string(j) + "] is not an earlier joint");
    }
    t.parents.push_back(static_cast<int>(p));
    t.end_sites.push_back(end_sites->value()[j] != 0.0f);
  }
  t.fps = fps->value();
  t.scale = scale->value();
  if (!exr_detail::from_imf(jh.compression(), &t.compression)) {
    return syntax(path, "joints part uses a lossy compression");
  }
  for (auto it = jh.begin(); it != jh.end(); ++it) {
    const std::string name = it.name();
    if (name.rfind(kPrefix, 0) != 0) continue;
    if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) {
      t.string_attributes[name.substr(std::char_traits<char>::length(kPrefix))] = s->value();
    }
  }

  // Joints part pixels, converted to float whatever the file's type, into frame-major
  // arrays: the step between frames is one frame record (nj pixels), between joints one
  // pixel; time-rows has frames along x, frame-rows along y.
  const Imf::ChannelList& jc = jh.channels();
  bool first = true;
  for (const char* c : kRotChannels) {
    const Imf::Channel* ch = jc.findChannel(c);
    if (!ch) return syntax(path, std::string("joints part lacks channel ") + c);
    if (first) t.pixel = ch->type == Imf::HALF ? ExrPixelType::Half : ExrPixelType::Float;
    first = false;
  }
  for (const char* c : kPosChannels) {
    if (!jc.findChannel(c)) return syntax(path, std::string("joints part lacks channel ") + c);
  }
  const size_t n = nj * static_cast<size_t>(t.num_frames);
  t.rotations.assign(n * 4, 0.0f);
  t.positions.assign(n * 3, 0.0f);
  const auto strides = [&](size_t pixel_bytes) {
    const size_t joint_step = pixel_bytes;
    const size_t frame_step = pixel_bytes * nj;
    return time_rows ? std::pair{frame_step, joint_step} : std::pair{joint_step, frame_step};
  };
  Imf::FrameBuffer jfb;
  const auto [rx, ry] = strides(4 * sizeof(float));
  const auto [px, py] = strides(3 * sizeof(float));
  for (int k = 0; k < 4; ++k) {
    jfb.insert(kRotChannels[k], Imf::Slice::Make(Imf::FLOAT, t.rotations.data() + k, jw, rx, ry));
  }
  for (int k = 0; k < 3; ++k) {
    jfb.insert(kPosChannels[k], Imf::Slice::Make(Imf::FLOAT, t.positions.data() + k, jw, px, py));
  }
  Imf::InputPart jpart(file, joints_part);
  jpart.setFrameBuffer(jfb);
  jpart.readPixels(jw.min.y, jw.max.y);

  // Frames part: one pixel per frame; the same stride steps frames along x or y.
  for (auto it = fh.channels().begin(); it != fh.channels().end(); ++it) {
    t.frame_channel_names.push_back(it.name());
  }
  const size_t nc = t.frame_channel_names.size();
  t.frame_channels.assign(nc * static_cast<size_t>(t.num_frames), 0.0f);
  Imf::FrameBuffer ffb;
  for (size_t c = 0; c < nc; ++c) {
    ffb.insert(t.frame_channel_names[c],
               Imf::Slice::Make(Imf::FLOAT, t.frame_channels.data() + c, fw, sizeof(float) * nc,
                                sizeof(float) * nc));
  }
  Imf::InputPart fpart(file, frames_part);
  fpart.setFrameBuffer(ffb);
  fpart.readPixels(fw.min.y, fw.max.y);
  return t;
}

core::Result<std::vector<std::string>> list_tensors_throwing(const std::string& path) {
  Imf::MultiPartInputFile file(path.c_str(), 0);
  std::set<std::string> names;
  for (int i = 0; i < file.parts(); ++i) {
    if (file.header(i).hasName()) names.insert(file.header(i).name());
  }
  const std::string joints_suffix = std::string("/") + kMotionTensorJointsPart;
  std::vector<std::string> out;
  for (int i = 0; i < file.parts(); ++i) {
    if (!file.header(i).hasName()) continue;
    const std::string& n = file.header(i).name();
    std::string tensor;
    if (n == kMotionTensorJointsPart) {
      tensor = "";
    } else if (n.size() > joints_suffix.size() && n.ends_with(joints_suffix)) {
      tensor = n.substr(0, n.size() - joints_suffix.size());
    } else {
      continue;
    }
    if (names.count(part_name(tensor, kMotionTensorFramesPart))) out.push_back(tensor);
  }
  return out;
}

template <typename F>
auto catching(const std::string& path, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Io, path, 0, 0, std::string("cannot read OpenEXR file: ") + e.what());
  } catch (...) {
    return make_error(ErrorCode::Io, path, 0, 0, "cannot read OpenEXR file: unknown exception");
  }
}

}  // namespace

std::string_view tensor_layout_name(TensorLayout layout) {
  return core::enum_name<TensorLayout>(kTensorLayoutNames, layout);
}

bool parse_tensor_layout(std::string_view text, TensorLayout* out) {
  const auto l = core::parse_enum<TensorLayout>(kTensorLayoutNames, core::ascii_lowercase(text));
  if (l) *out = *l;
  return l.has_value();
}

int MotionTensor::frame_channel(const std::string& name) const {
  for (size_t c = 0; c < frame_channel_names.size(); ++c) {
    if (frame_channel_names[c] == name) return static_cast<int>(c);
  }
  return -1;
}

core::Result<std::string> encode_motion_tensor(const TensorInput& input, const ExrOptions& options) {
  Buffers buf;
  auto parts = build_parts("<memory>", input, options, &buf);
  if (!parts.ok()) return parts.error();
  return exr_detail::encode_parts("<memory>", parts.value(), options);
}

core::Status write_motion_tensor(const std::string& path, const TensorInput& input,
                                 const ExrOptions& options) {
  Buffers buf;
  auto parts = build_parts(path, input, options, &buf);
  if (!parts.ok()) return parts.error();
  return exr_detail::write_parts(path, parts.value(), options);
}

core::Result<MotionTensor> read_motion_tensor(const std::string& path, const std::string& name) {
  return catching(path, [&] { return read_tensor_throwing(path, name); });
}

core::Result<std::vector<std::string>> list_motion_tensors(const std::string& path) {
  return catching(path, [&] { return list_tensors_throwing(path); });
}

}  // namespace footfall::io
