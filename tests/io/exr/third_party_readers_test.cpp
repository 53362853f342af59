// Other tools read the tensor: OpenEXR's exrheader and OpenImageIO's Python binding.
#include <filesystem>
#include <map>
#include <sstream>

#include "io/exr/exr_multipart.h"
#include "io/exr/motion_tensor.h"
#include "tests/io/exr/exr_test_support.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kExrHeader = "/usr/bin/exrheader";
constexpr const char* kSystemPython = "/usr/bin/python3";

TEST(MotionTensorThirdParty, ExrheaderListsTheChannelsPartsAndAttributes) {
  if (!test::executable_exists(kExrHeader)) GTEST_SKIP() << "exrheader is absent (Debian package openexr)";
  test::TensorFixture fx(12);
  const fs::path dir = test::temp_dir("tensor-exrheader");
  const std::string path = (dir / "clip.exr").string();
  ExrOptions options;
  options.compression = ExrCompression::Zip;
  ASSERT_TRUE(write_motion_tensor(path, fx.input, options).ok());
  int status = 0;
  const std::string out = test::run_command(std::string(kExrHeader) + " '" + path + "' 2>&1", &status);
  ASSERT_EQ(status, 0) << out;
  for (const char* needle :
       {"pos.x, 32-bit floating-point", "rot.w, 32-bit floating-point", "name (type string): \"joints\"",
        "name (type string): \"frames\"", "contact.left, 32-bit floating-point",
        "footfall:jointNames (type stringvector)", "\"LeftLeg_End\"", "footfall:parents (type floatvector)",
        "footfall:units (type string): \"m\"", "footfall:upAxis (type string): \"Y\"",
        "footfall:fps (type double): 120", "footfall:scale (type double): 0.6",
        "footfall:source (type string): \"cmu/02_01.bvh\"", "framesPerSecond (type rational): 120/1",
        "compression (type compression): zip", "footfall:layout (type string): \"time-rows\"",
        // time-rows: x = frame (12), y = joint (5); the frames part is one row.
        "dataWindow (type box2i): (0 0) - (11 4)", "dataWindow (type box2i): (0 0) - (11 0)"}) {
    EXPECT_NE(out.find(needle), std::string::npos) << "missing: " << needle << "\n" << out;
  }
  fs::remove_all(dir);
}

// Parsed output of tests/io/exr/read_tensor_oiio.py.
struct PythonDump {
  std::vector<std::string> joints;
  std::vector<int> parents;
  std::string layout;
  int frames = 0, width = 0;
  std::map<std::pair<int, int>, Eigen::Vector3d> pos;
  std::map<int, std::map<std::string, double>> frame_values;
};

PythonDump parse_dump(const std::string& text) {
  PythonDump d;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "joints") {
      for (std::string n; ls >> n;) d.joints.push_back(n);
    } else if (tag == "parents") {
      for (int p; ls >> p;) d.parents.push_back(p);
    } else if (tag == "layout") {
      ls >> d.layout;
    } else if (tag == "size") {
      ls >> d.frames >> d.width;
    } else if (tag == "pos") {
      int f = 0, j = 0;
      Eigen::Vector3d p;
      ls >> f >> j >> p.x() >> p.y() >> p.z();
      d.pos[{f, j}] = p;
    } else if (tag == "frame") {
      int f = 0;
      ls >> f;
      for (std::string kv; ls >> kv;) {
        const size_t eq = kv.find('=');
        d.frame_values[f][kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
      }
    }
  }
  return d;
}

bool python_has_oiio() {
  if (!test::executable_exists(kSystemPython)) return false;
  int status = 0;
  test::run_command(std::string(kSystemPython) + " -c 'import OpenImageIO' 2>/dev/null", &status);
  return status == 0;
}

// Runs tests/io/exr/read_tensor_oiio.py on path (tensor name, "" = single file) and checks
// what it printed against fx.
void expect_python_reads(const std::string& path, const std::string& name, const test::TensorFixture& fx,
                         ExrPixelType pixel, TensorLayout layout) {
  const std::string script = (test::source_dir() / "tests/io/exr/read_tensor_oiio.py").string();
  int status = 0;
  const std::string out = test::run_command(std::string(kSystemPython) + " '" + script + "' '" + path + "'" +
                                                (name.empty() ? "" : " '" + name + "'"),
                                            &status);
  ASSERT_EQ(status, 0) << out;
  const PythonDump d = parse_dump(out);
  const int frames = fx.motion.num_frames;
  EXPECT_EQ(d.joints, (std::vector<std::string>{"Hips", "LeftUpLeg", "LeftLeg", "LeftLeg_End", "Spine"}));
  EXPECT_EQ(d.parents, (std::vector<int>{-1, 0, 1, 2, 0}));
  EXPECT_EQ(d.layout, tensor_layout_name(layout));
  ASSERT_EQ(d.frames, frames);
  ASSERT_EQ(d.width, 5);
  ASSERT_EQ(d.pos.size(), static_cast<size_t>(frames) * 5u);
  // Float pixels: what we wrote within 1e-6 m; half pixels: within half precision.
  for (const auto& [key, p] : d.pos) {
    const Eigen::Vector3d& want = fx.poses.position(key.first, key.second);
    const double tol = pixel == ExrPixelType::Float ? 1e-6 : want.cwiseAbs().maxCoeff() * std::ldexp(1.0, -11) + 1e-7;
    ASSERT_TRUE(test::vectors_near(p, want, tol * std::sqrt(3.0))) << "frame " << key.first << " joint " << key.second;
  }
  ASSERT_EQ(d.frame_values.size(), static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const auto& v = d.frame_values.at(f);
    EXPECT_EQ(v.at("frame"), f);
    EXPECT_NEAR(v.at("root.x"), fx.poses.position(f, 0).x(), 1e-6);
    EXPECT_EQ(v.at("contact.left"), fx.input.frame_channels[static_cast<size_t>(f) * 5 + 3]);
  }
}

TEST(MotionTensorThirdParty, OpenImageIoPythonReadsTheSamePositions) {
  if (!python_has_oiio()) GTEST_SKIP() << "/usr/bin/python3 or its OpenImageIO (Debian python3-openimageio) is absent";
  for (TensorLayout layout : {TensorLayout::TimeRows, TensorLayout::FrameRows}) {
    for (ExrPixelType pixel : {ExrPixelType::Float, ExrPixelType::Half}) {
      SCOPED_TRACE(std::string(tensor_layout_name(layout)) + (pixel == ExrPixelType::Half ? " half" : " float"));
      test::TensorFixture fx(25);
      fx.input.layout = layout;
      const fs::path dir = test::temp_dir("tensor-oiio");
      const std::string path = (dir / "clip.exr").string();
      ExrOptions options;
      options.pixel = pixel;
      ASSERT_TRUE(write_motion_tensor(path, fx.input, options).ok());
      expect_python_reads(path, "", fx, pixel, layout);
      fs::remove_all(dir);
    }
  }
}

TEST(MotionTensorThirdParty, OpenImageIoReadsOneTensorOfAMultiPartFileByName) {
  if (!python_has_oiio()) GTEST_SKIP() << "/usr/bin/python3 or its OpenImageIO (Debian python3-openimageio) is absent";
  // Three tensors of one clip (different motion by seed); OpenImageIO finds the middle one's
  // subimages by name and reads its pixels, x = frame.
  test::TensorFixture a(30, 1), b(30, 2), c(30, 3);
  std::vector<std::string> bytes;
  for (test::TensorFixture* fx : {&a, &b, &c}) {
    ExrOptions o;
    o.compression = ExrCompression::Zip;
    auto r = encode_motion_tensor(fx->input, o);
    ASSERT_TRUE(r.ok());
    bytes.push_back(r.value());
  }
  const fs::path dir = test::temp_dir("tensor-oiio-multipart");
  const std::string path = (dir / "clip.exr").string();
  ASSERT_TRUE(write_multipart_exr(path, std::vector<NamedExr>{{"body-01/limb-vector", bytes[0]},
                                                              {"body-02/limb-vector", bytes[1]},
                                                              {"body-03/limb-vector", bytes[2]}})
                  .ok());
  expect_python_reads(path, "body-02/limb-vector", b, ExrPixelType::Float, TensorLayout::TimeRows);
  expect_python_reads(path, "body-03/limb-vector", c, ExrPixelType::Float, TensorLayout::TimeRows);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace footfall::io
