#include "io/exr/motion_tensor.h"

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <Imath/half.h>

#include "io/file_bytes.h"
#include "tests/io/exr/exr_test_support.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

TEST(MotionTensor, RoundTripsNamesParentsAttributesAndFloatValuesExactly) {
  test::TensorFixture fx(50);
  const fs::path dir = test::temp_dir("tensor-roundtrip");
  const std::string path = (dir / "clip.exr").string();
  ASSERT_TRUE(write_motion_tensor(path, fx.input).ok());

  auto read = read_motion_tensor(path);
  ASSERT_TRUE(read.ok()) << core::format_error(read.error());
  const MotionTensor& t = read.value();
  ASSERT_EQ(t.num_frames, 50);
  ASSERT_EQ(t.num_joints, 5);
  EXPECT_EQ(t.joint_names, (std::vector<std::string>{"Hips", "LeftUpLeg", "LeftLeg", "LeftLeg_End", "Spine"}));
  EXPECT_EQ(t.parents, (std::vector<int>{-1, 0, 1, 2, 0}));
  EXPECT_EQ(t.end_sites, (std::vector<bool>{false, false, false, true, false}));
  EXPECT_DOUBLE_EQ(t.fps, 120.0);
  EXPECT_DOUBLE_EQ(t.scale, 0.6);
  EXPECT_EQ(t.format_version, kMotionTensorFormatVersion);
  EXPECT_EQ(t.pixel, ExrPixelType::Float);
  EXPECT_EQ(t.compression, ExrCompression::None);  // the default
  EXPECT_EQ(t.string_attributes.at("source"), "cmu/02_01.bvh");
  EXPECT_EQ(t.string_attributes.at("sourceSha256"), std::string(64, 'a'));
  EXPECT_EQ(t.string_attributes.at("target"), "leg=0.536 thigh:shin=0.572");
  EXPECT_EQ(t.string_attributes.at("method"), "qu2012-lower-limb-vector");
  EXPECT_EQ(t.string_attributes.at("units"), "m");
  EXPECT_EQ(t.string_attributes.at("upAxis"), "Y");
  EXPECT_EQ(t.string_attributes.at("footfallVersion"), "0.1.0");
  EXPECT_EQ(t.string_attributes.at("channelOrder"), "rot.x rot.y rot.z rot.w pos.x pos.y pos.z");

  for (int f = 0; f < t.num_frames; ++f) {
    for (int j = 0; j < t.num_joints; ++j) {
      const Eigen::Quaterniond& q = fx.motion.rotation(f, j);
      const Eigen::Vector3d& p = fx.poses.position(f, j);
      const float* r = &t.rotations[t.index(f, j) * 4];
      const float* x = &t.positions[t.index(f, j) * 3];
      ASSERT_EQ(r[0], static_cast<float>(q.x()));
      ASSERT_EQ(r[1], static_cast<float>(q.y()));
      ASSERT_EQ(r[2], static_cast<float>(q.z()));
      ASSERT_EQ(r[3], static_cast<float>(q.w()));
      ASSERT_EQ(x[0], static_cast<float>(p.x()));
      ASSERT_EQ(x[1], static_cast<float>(p.y()));
      ASSERT_EQ(x[2], static_cast<float>(p.z()));
    }
  }
  fs::remove_all(dir);
}

// Every value of t equals what fx encoded, exactly (float32 files).
void expect_exact(const MotionTensor& t, const test::TensorFixture& fx) {
  ASSERT_EQ(t.num_frames, fx.motion.num_frames);
  ASSERT_EQ(t.num_joints, fx.skeleton.num_joints());
  for (int f = 0; f < t.num_frames; ++f) {
    for (int j = 0; j < t.num_joints; ++j) {
      const Eigen::Quaterniond& q = fx.motion.rotation(f, j);
      const Eigen::Vector3d& p = fx.poses.position(f, j);
      const float* r = &t.rotations[t.index(f, j) * 4];
      const float* x = &t.positions[t.index(f, j) * 3];
      ASSERT_EQ(r[0], static_cast<float>(q.x())) << f << " " << j;
      ASSERT_EQ(r[1], static_cast<float>(q.y())) << f << " " << j;
      ASSERT_EQ(r[2], static_cast<float>(q.z())) << f << " " << j;
      ASSERT_EQ(r[3], static_cast<float>(q.w())) << f << " " << j;
      ASSERT_EQ(x[0], static_cast<float>(p.x())) << f << " " << j;
      ASSERT_EQ(x[1], static_cast<float>(p.y())) << f << " " << j;
      ASSERT_EQ(x[2], static_cast<float>(p.z())) << f << " " << j;
    }
  }
  const size_t nc = t.frame_channel_names.size();
  const size_t in_nc = fx.input.frame_channel_names.size();
  ASSERT_EQ(nc, in_nc + 1);
  for (size_t c = 0; c < in_nc; ++c) {
    const int col = t.frame_channel(fx.input.frame_channel_names[c]);
    ASSERT_GE(col, 0);
    for (int f = 0; f < t.num_frames; ++f) {
      ASSERT_EQ(t.frame_channels[static_cast<size_t>(f) * nc + static_cast<size_t>(col)],
                fx.input.frame_channels[static_cast<size_t>(f) * in_nc + c]);
    }
  }
  const int frame = t.frame_channel("frame");
  ASSERT_GE(frame, 0);
  for (int f = 0; f < t.num_frames; ++f) {
    ASSERT_EQ(t.frame_channels[static_cast<size_t>(f) * nc + static_cast<size_t>(frame)], static_cast<float>(f));
  }
}

TEST(MotionTensor, TimeRowsIsTheDefaultLayout) {
  EXPECT_EQ(TensorInput{}.layout, TensorLayout::TimeRows);
  EXPECT_EQ(tensor_layout_name(TensorLayout::TimeRows), "time-rows");
  EXPECT_EQ(tensor_layout_name(TensorLayout::FrameRows), "frame-rows");
  TensorLayout l = TensorLayout::TimeRows;
  EXPECT_TRUE(parse_tensor_layout("Frame-Rows", &l));
  EXPECT_EQ(l, TensorLayout::FrameRows);
  EXPECT_FALSE(parse_tensor_layout("rows", &l));
}

TEST(MotionTensor, BothLayoutsRoundTripExactlyWithEveryCompression) {
  // 37 frames and 5 joints: no multiple of a ZIP (16) or PIZ (32) chunk; in time-rows the
  // joints part is one partial chunk.
  test::TensorFixture fx(37);
  for (TensorLayout layout : {TensorLayout::TimeRows, TensorLayout::FrameRows}) {
    for (ExrCompression c : {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zips,
                             ExrCompression::Zip, ExrCompression::Piz}) {
      SCOPED_TRACE(std::string(tensor_layout_name(layout)) + " " + std::string(exr_compression_name(c)));
      TensorInput in = fx.input;
      in.layout = layout;
      ExrOptions options;
      options.compression = c;
      const fs::path dir = test::temp_dir("tensor-layouts");
      const std::string path = (dir / "clip.exr").string();
      ASSERT_TRUE(write_motion_tensor(path, in, options).ok());
      auto t = read_motion_tensor(path);
      ASSERT_TRUE(t.ok()) << core::format_error(t.error());
      EXPECT_EQ(t->layout, layout);
      EXPECT_EQ(t->format_version, 2);
      EXPECT_EQ(t->compression, c);
      EXPECT_EQ(t->string_attributes.at("layout"), tensor_layout_name(layout));
      expect_exact(t.value(), fx);
      fs::remove_all(dir);
    }
  }
}

TEST(MotionTensor, TimeRowsSpansManyChunksOfJoints) {
  // A 40-joint skeleton (more than two 16-line ZIP chunks of joints) over 50 frames: each
  // joint's row must land on its joint.
  test::TensorFixture fx(50);
  for (int extra = 0; extra < 35; ++extra) {
    core::Joint j;
    j.name = "Extra" + std::to_string(extra);
    j.parent = extra == 0 ? 4 : fx.skeleton.num_joints() - 1;
    j.offset = Eigen::Vector3d(0.01 * extra, 0.05, 0);
    fx.skeleton.joints.push_back(j);
  }
  core::Motion motion = fx.motion;
  motion.resize(50, fx.skeleton.num_joints());
  for (int f = 0; f < 50; ++f) {
    for (int j = 0; j < fx.skeleton.num_joints(); ++j) {
      motion.translation(f, j) = fx.skeleton.joints[static_cast<size_t>(j)].offset;
      motion.rotation(f, j) = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * f + 0.1 * j, Eigen::Vector3d::UnitY()));
    }
    motion.translation(f, 0) = Eigen::Vector3d(0.01 * f, 0.9, 0);
  }
  fx.motion = motion;
  fx.poses = core::forward_kinematics(fx.skeleton, fx.motion);
  ExrOptions options;
  options.compression = ExrCompression::Zip;
  auto bytes = encode_motion_tensor(fx.input, options);
  ASSERT_TRUE(bytes.ok()) << core::format_error(bytes.error());
  const fs::path dir = test::temp_dir("tensor-many-joints");
  const std::string path = (dir / "clip.exr").string();
  ASSERT_TRUE(write_file_atomic(path, bytes.value()).ok());
  auto t = read_motion_tensor(path);
  ASSERT_TRUE(t.ok()) << core::format_error(t.error());
  EXPECT_EQ(t->num_joints, 40);
  expect_exact(t.value(), fx);
  fs::remove_all(dir);
}

// Replaces every occurrence of from by to (same length) in bytes; returns the count.
int patch(std::string* bytes, const std::string& from, const std::string& to) {
  EXPECT_EQ(from.size(), to.size());
  int n = 0;
  for (size_t at = bytes->find(from); at != std::string::npos; at = bytes->find(from, at + 1)) {
    bytes->replace(at, to.size(), to);
    ++n;
  }
  return n;
}

// The bytes of an int attribute footfall:formatVersion = v, as OpenEXR writes them:
// name, type name, size 4, value (little endian).
std::string version_attribute(int v) {
  std::string a = std::string("footfall:formatVersion") + '\0' + "int" + '\0' + std::string("\x04\0\0\0", 4);
  a += static_cast<char>(v);
  a += std::string(3, '\0');
  return a;
}

TEST(MotionTensor, ReadsVersionOneFilesAsFrameRows) {
  // A version-1 file is the frame-rows file of today without footfall:layout: made here by
  // patching the version back to 1 and renaming the layout attribute away (same length, so
  // every offset stays valid).
  test::TensorFixture fx(33);
  TensorInput in = fx.input;
  in.layout = TensorLayout::FrameRows;
  ExrOptions options;
  options.compression = ExrCompression::Zip;
  auto bytes = encode_motion_tensor(in, options);
  ASSERT_TRUE(bytes.ok());
  std::string v1 = bytes.value();
  ASSERT_EQ(patch(&v1, version_attribute(2), version_attribute(1)), 2);  // both parts
  ASSERT_EQ(patch(&v1, "footfall:layout", "footfall:Xayout"), 2);
  const fs::path dir = test::temp_dir("tensor-v1");
  const std::string path = (dir / "v1.exr").string();
  ASSERT_TRUE(write_file_atomic(path, v1).ok());
  auto t = read_motion_tensor(path);
  ASSERT_TRUE(t.ok()) << core::format_error(t.error());
  EXPECT_EQ(t->format_version, 1);
  EXPECT_EQ(t->layout, TensorLayout::FrameRows);
  EXPECT_EQ(t->string_attributes.count("layout"), 0u);
  expect_exact(t.value(), fx);
  fs::remove_all(dir);
}

TEST(MotionTensor, RefusesAnUnknownLayoutOrVersionWithASyntaxError) {
  test::TensorFixture fx(20);
  auto bytes = encode_motion_tensor(fx.input);
  ASSERT_TRUE(bytes.ok());
  const fs::path dir = test::temp_dir("tensor-unknown-layout");
  const std::string path = (dir / "x.exr").string();
  // The file with every `from` (one per part) replaced by `to` must be refused with a Syntax
  // error naming the file and containing `needle`.
  const auto expect_refused = [&](const std::string& from, const std::string& to, const std::string& needle) {
    std::string b = bytes.value();
    ASSERT_EQ(patch(&b, from, to), 2);
    ASSERT_TRUE(write_file_atomic(path, b).ok());
    auto t = read_motion_tensor(path);
    ASSERT_FALSE(t.ok()) << needle;
    EXPECT_EQ(t.error().code, core::ErrorCode::Syntax);
    EXPECT_EQ(t.error().file, path);
    EXPECT_NE(t.error().message.find(needle), std::string::npos) << t.error().message;
  };
  expect_refused("time-rows", "time-cols", "footfall:layout 'time-cols' is not a layout this reader knows");
  expect_refused("footfall:layout", "footfall:Xayout", "lacks footfall:layout");  // version 2 without it
  expect_refused(version_attribute(2), version_attribute(3), "format version 3");
  fs::remove_all(dir);
}

TEST(MotionTensor, RoundTripsPerFrameChannelsByNameWithTheFrameIndex) {
  test::TensorFixture fx(40);
  const fs::path dir = test::temp_dir("tensor-frames");
  const std::string path = (dir / "clip.exr").string();
  ASSERT_TRUE(write_motion_tensor(path, fx.input).ok());
  auto read = read_motion_tensor(path);
  ASSERT_TRUE(read.ok()) << core::format_error(read.error());
  const MotionTensor& t = read.value();
  ASSERT_EQ(t.frame_channel_names.size(), 6u);
  const int frame = t.frame_channel("frame");
  ASSERT_GE(frame, 0);
  const size_t nc = t.frame_channel_names.size();
  const size_t in_nc = fx.input.frame_channel_names.size();
  for (size_t c = 0; c < in_nc; ++c) {
    const int col = t.frame_channel(fx.input.frame_channel_names[c]);
    ASSERT_GE(col, 0) << fx.input.frame_channel_names[c];
    for (int f = 0; f < t.num_frames; ++f) {
      ASSERT_EQ(t.frame_channels[static_cast<size_t>(f) * nc + static_cast<size_t>(col)],
                fx.input.frame_channels[static_cast<size_t>(f) * in_nc + c]);
    }
  }
  for (int f = 0; f < t.num_frames; ++f) {
    EXPECT_EQ(t.frame_channels[static_cast<size_t>(f) * nc + static_cast<size_t>(frame)],
              static_cast<float>(f));
  }
  EXPECT_EQ(t.frame_channel("missing"), -1);
  fs::remove_all(dir);
}

TEST(MotionTensor, HalfPixelsRoundTripWithinHalfPrecision) {
  test::TensorFixture fx(30);
  ExrOptions options;
  options.pixel = ExrPixelType::Half;
  const fs::path dir = test::temp_dir("tensor-half");
  const std::string path = (dir / "clip.exr").string();
  auto st = write_motion_tensor(path, fx.input, options);
  ASSERT_TRUE(st.ok()) << core::format_error(st.error());
  auto read = read_motion_tensor(path);
  ASSERT_TRUE(read.ok()) << core::format_error(read.error());
  const MotionTensor& t = read.value();
  EXPECT_EQ(t.pixel, ExrPixelType::Half);
  double worst_rel = 0.0;
  bool any_inexact = false;
  for (int f = 0; f < t.num_frames; ++f) {
    for (int j = 0; j < t.num_joints; ++j) {
      const Eigen::Vector3d& p = fx.poses.position(f, j);
      for (int k = 0; k < 3; ++k) {
        const double got = t.positions[t.index(f, j) * 3 + static_cast<size_t>(k)];
        // Half has an 11-bit significand: relative rounding error at most 2^-11.
        const double tol = std::abs(p[k]) * std::ldexp(1.0, -11) + 6.1e-5 * std::ldexp(1.0, -10);
        ASSERT_LE(std::abs(got - p[k]), tol) << "frame " << f << " joint " << j;
        if (got != static_cast<float>(p[k])) any_inexact = true;
        if (p[k] != 0.0) worst_rel = std::max(worst_rel, std::abs(got - p[k]) / std::abs(p[k]));
        // And it is what Imath's half conversion gives.
        ASSERT_EQ(static_cast<float>(got), static_cast<float>(half(static_cast<float>(p[k]))));
      }
    }
  }
  EXPECT_TRUE(any_inexact) << "half storage should round some positions";
  EXPECT_GT(worst_rel, 0.0);
  // Per-frame channels stay float32 in half files.
  const int root_x = t.frame_channel("root.x");
  ASSERT_GE(root_x, 0);
  EXPECT_EQ(t.frame_channels[static_cast<size_t>(root_x)], fx.input.frame_channels[0]);
  fs::remove_all(dir);
}

TEST(MotionTensor, EveryLosslessCompressionRoundTripsExactly) {
  test::TensorFixture fx(64);
  const fs::path dir = test::temp_dir("tensor-compressions");
  for (ExrCompression c : {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zips,
                           ExrCompression::Zip, ExrCompression::Piz}) {
    for (ExrWriteVia via : {ExrWriteVia::Memory, ExrWriteVia::TempFile}) {
      ExrOptions options;
      options.compression = c;
      options.write_via = via;
      const std::string path = (dir / (std::string(exr_compression_name(c)) + ".exr")).string();
      ASSERT_TRUE(write_motion_tensor(path, fx.input, options).ok());
      auto read = read_motion_tensor(path);
      ASSERT_TRUE(read.ok()) << core::format_error(read.error());
      EXPECT_EQ(read->compression, c);
      for (int f = 0; f < fx.poses.num_frames; ++f) {
        ASSERT_EQ(read->positions[read->index(f, 3) * 3 + 1], static_cast<float>(fx.poses.position(f, 3).y()));
      }
    }
  }
  // Nothing but the finished files is left in the folder.
  int count = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().extension(), ".exr") << e.path();
    ++count;
  }
  EXPECT_EQ(count, 5);
  fs::remove_all(dir);
}

// ZIP and ZIPS chunks are compressed by libdeflate (io/exr/exr_deflate.cpp), not by OpenEXR:
// smooth motion must come out smaller than NONE, and noise that does not shrink must be
// stored as it is; both must read back bit for bit, here and in OpenEXR's own reader.
TEST(MotionTensor, ZipChunksShrinkSmoothMotionAndStoreNoiseAsItIs) {
  test::TensorFixture smooth(600);
  test::TensorFixture noise(600);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> any(-1.0, 1.0);
  for (auto& p : noise.poses.positions) p = Eigen::Vector3d(any(rng), any(rng), any(rng));
  for (auto& q : noise.motion.rotations) q = Eigen::Quaterniond(any(rng), any(rng), any(rng), any(rng));
  for (ExrCompression c : {ExrCompression::Zip, ExrCompression::Zips}) {
    for (test::TensorFixture* fx : {&smooth, &noise}) {
      ExrOptions none, zip;
      zip.compression = c;
      auto raw = encode_motion_tensor(fx->input, none);
      auto packed = encode_motion_tensor(fx->input, zip);
      ASSERT_TRUE(raw.ok() && packed.ok()) << exr_compression_name(c);
      if (fx == &smooth) {
        EXPECT_LT(packed->size(), raw->size() * 9 / 10) << exr_compression_name(c);
      } else {
        // Stored chunks: the file is NONE's, give or take the header and offset tables.
        EXPECT_LT(packed->size(), raw->size() + 64 * 1024) << exr_compression_name(c);
      }
      const fs::path dir = test::temp_dir("tensor-deflate");
      const std::string path = (dir / "t.exr").string();
      ASSERT_TRUE(write_file_atomic(path, packed.value()).ok());
      auto read = read_motion_tensor(path);
      ASSERT_TRUE(read.ok()) << core::format_error(read.error());
      EXPECT_EQ(read->compression, c);
      for (int f = 0; f < fx->poses.num_frames; ++f) {
        for (int j = 0; j < fx->skeleton.num_joints(); ++j) {
          const Eigen::Quaterniond& q = fx->motion.rotation(f, j);
          ASSERT_EQ(read->positions[read->index(f, j) * 3 + 2], static_cast<float>(fx->poses.position(f, j).z()));
          ASSERT_EQ(read->rotations[read->index(f, j) * 4 + 0], static_cast<float>(q.x()));
          ASSERT_EQ(read->rotations[read->index(f, j) * 4 + 3], static_cast<float>(q.w()));
        }
      }
      fs::remove_all(dir);
    }
  }
}

TEST(MotionTensor, EncodeGivesTheBytesThatWriteWrites) {
  test::TensorFixture fx(20);
  auto bytes = encode_motion_tensor(fx.input);
  ASSERT_TRUE(bytes.ok());
  const fs::path dir = test::temp_dir("tensor-encode");
  const std::string path = (dir / "clip.exr").string();
  ASSERT_TRUE(write_motion_tensor(path, fx.input).ok());
  auto on_disk = read_file_bytes(path);
  ASSERT_TRUE(on_disk.ok());
  EXPECT_EQ(bytes.value(), on_disk.value());
  EXPECT_EQ(bytes->substr(0, 4), std::string("\x76\x2f\x31\x01", 4));  // OpenEXR magic
  fs::remove_all(dir);
}

TEST(MotionTensor, RejectsInconsistentInputsWithInvalidArgument) {
  test::TensorFixture fx(10);
  const fs::path dir = test::temp_dir("tensor-bad");
  const std::string path = (dir / "clip.exr").string();
  {
    TensorInput in = fx.input;
    in.frame_channels.pop_back();
    auto st = write_motion_tensor(path, in);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().code, core::ErrorCode::InvalidArgument);
    EXPECT_EQ(st.error().file, path);
  }
  {
    TensorInput in = fx.input;
    in.frame_channel_names[1] = "root.x";
    ASSERT_FALSE(write_motion_tensor(path, in).ok());
  }
  {
    TensorInput in = fx.input;
    in.frame_channel_names[0] = "frame";
    ASSERT_FALSE(write_motion_tensor(path, in).ok());
  }
  {
    TensorInput in = fx.input;
    in.fps = 0.0;
    EXPECT_EQ(write_motion_tensor(path, in).error().code, core::ErrorCode::InvalidArgument);
  }
  {
    TensorInput in = fx.input;
    in.string_attributes["units"] = "cm";
    EXPECT_EQ(write_motion_tensor(path, in).error().code, core::ErrorCode::InvalidArgument);
  }
  {
    TensorInput in = fx.input;
    in.poses = nullptr;
    EXPECT_EQ(write_motion_tensor(path, in).error().code, core::ErrorCode::InvalidArgument);
  }
  {
    core::GlobalPoses short_poses = fx.poses;
    short_poses.num_frames = 9;
    short_poses.positions.resize(9 * 5);
    TensorInput in = fx.input;
    in.poses = &short_poses;
    EXPECT_EQ(write_motion_tensor(path, in).error().code, core::ErrorCode::InvalidArgument);
  }
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

TEST(MotionTensor, RejectsNonFiniteValuesWithoutWritingAFile) {
  test::TensorFixture fx(10);
  fx.poses.positions[fx.poses.index(4, 2)].y() = std::numeric_limits<double>::quiet_NaN();
  const fs::path dir = test::temp_dir("tensor-nan");
  const std::string path = (dir / "clip.exr").string();
  auto st = write_motion_tensor(path, fx.input);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, core::ErrorCode::NonFinite);
  EXPECT_NE(st.error().message.find("frame 4"), std::string::npos);
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

TEST(MotionTensor, ReportsAnUnwritableFolderAsIo) {
  test::TensorFixture fx(5);
  const fs::path dir = test::temp_dir("tensor-unwritable");
  // A regular file where the folder should be.
  std::ofstream(dir / "file") << "x";
  for (ExrWriteVia via : {ExrWriteVia::Memory, ExrWriteVia::TempFile}) {
    ExrOptions options;
    options.write_via = via;
    auto st = write_motion_tensor((dir / "file" / "clip.exr").string(), fx.input, options);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().code, core::ErrorCode::Io);
  }
  fs::remove_all(dir);
}

TEST(MotionTensor, ReadingAMissingOrDamagedFileIsAnErrorNotACrash) {
  const fs::path dir = test::temp_dir("tensor-damaged");
  auto missing = read_motion_tensor((dir / "none.exr").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, core::ErrorCode::Io);

  test::TensorFixture fx(30);
  auto bytes = encode_motion_tensor(fx.input);
  ASSERT_TRUE(bytes.ok());
  const std::string good = bytes.value();
  // Cut off at many lengths: every read ends in a clean Error (or, for lengths that keep
  // the whole file, a good tensor).
  const std::string path = (dir / "cut.exr").string();
  int errors = 0;
  for (size_t len = 0; len < good.size(); len += std::max<size_t>(1, good.size() / 97)) {
    ASSERT_TRUE(write_file_atomic(path, good.substr(0, len)).ok());
    auto r = read_motion_tensor(path);
    if (!r.ok()) {
      ++errors;
      EXPECT_TRUE(r.error().code == core::ErrorCode::Io || r.error().code == core::ErrorCode::Syntax ||
                  r.error().code == core::ErrorCode::TooLarge);
    }
  }
  EXPECT_GT(errors, 50);
  fs::remove_all(dir);
}

TEST(MotionTensor, ReadingAPlainImageIsASyntaxError) {
  const fs::path dir = test::temp_dir("tensor-plain");
  const std::string path = (dir / "plain.exr").string();
  int status = 0;
  if (!test::executable_exists("/usr/bin/oiiotool")) GTEST_SKIP() << "oiiotool is absent";
  test::run_command("/usr/bin/oiiotool --create 4x4 3 -o " + path + " 2>&1", &status);
  ASSERT_EQ(status, 0);
  auto r = read_motion_tensor(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::Syntax);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace footfall::io
