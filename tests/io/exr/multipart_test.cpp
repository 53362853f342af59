// One multi-part file per clip: assemble_multipart_exr and reading tensors by name.
#include "io/exr/exr_multipart.h"

#include <filesystem>
#include <map>
#include <sstream>

#include "io/exr/motion_tensor.h"
#include "io/file_bytes.h"
#include "tests/io/exr/exr_test_support.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kExrHeader = "/usr/bin/exrheader";

// Three tensors of one clip: same skeleton and frame count, different motion (seed),
// attributes and compression, as a clip's targets x methods would be.
struct ThreeTensors {
  test::TensorFixture a{40, 1}, b{40, 2}, c{40, 3};
  std::vector<std::string> names = {"body-01/limb-vector-robust", "body-02/limb-vector-robust",
                                    "body-03/copy"};
  std::vector<std::string> bytes;
  ThreeTensors() {
    b.input.string_attributes["target"] = "leg=0.9";
    c.input.string_attributes["method"] = "copy";
    c.input.scale = 1.25;
    const ExrCompression compressions[3] = {ExrCompression::Zip, ExrCompression::None, ExrCompression::Piz};
    int i = 0;
    for (test::TensorFixture* fx : {&a, &b, &c}) {
      ExrOptions o;
      o.compression = compressions[i++];
      auto r = encode_motion_tensor(fx->input, o);
      EXPECT_TRUE(r.ok());
      bytes.push_back(r.ok() ? r.value() : std::string());
    }
  }
  std::vector<NamedExr> items() const {
    std::vector<NamedExr> v;
    for (size_t i = 0; i < 3; ++i) v.push_back({names[i], bytes[i]});
    return v;
  }
};

void expect_same_tensor(const MotionTensor& got, const MotionTensor& want) {
  EXPECT_EQ(got.num_frames, want.num_frames);
  EXPECT_EQ(got.num_joints, want.num_joints);
  EXPECT_EQ(got.joint_names, want.joint_names);
  EXPECT_EQ(got.parents, want.parents);
  EXPECT_EQ(got.end_sites, want.end_sites);
  EXPECT_EQ(got.rotations, want.rotations);  // bit-exact float comparison
  EXPECT_EQ(got.positions, want.positions);
  EXPECT_EQ(got.frame_channel_names, want.frame_channel_names);
  EXPECT_EQ(got.frame_channels, want.frame_channels);
  EXPECT_EQ(got.fps, want.fps);
  EXPECT_EQ(got.scale, want.scale);
  EXPECT_EQ(got.format_version, want.format_version);
  EXPECT_EQ(got.layout, want.layout);
  EXPECT_EQ(got.pixel, want.pixel);
  EXPECT_EQ(got.compression, want.compression);
  EXPECT_EQ(got.string_attributes, want.string_attributes);
}

// exrheader's output split by part: part name -> the attribute lines of that part, without
// the lines that differ by design (name, chunkCount) and the file-level lines.
std::map<std::string, std::vector<std::string>> exrheader_parts(const std::string& path) {
  int status = 0;
  const std::string out = test::run_command(std::string(kExrHeader) + " '" + path + "' 2>&1", &status);
  EXPECT_EQ(status, 0) << out;
  std::map<std::string, std::vector<std::string>> parts;
  std::vector<std::string> current;
  std::string name;
  std::istringstream in(out);
  std::string line;
  auto flush = [&] {
    if (!name.empty()) parts[name] = current;
    current.clear();
    name.clear();
  };
  while (std::getline(in, line)) {
    if (line.rfind(" part ", 0) == 0 || line.rfind("part ", 0) == 0) {
      flush();
      continue;
    }
    const std::string name_tag = "name (type string): \"";
    if (const size_t at = line.find(name_tag); at != std::string::npos) {
      name = line.substr(at + name_tag.size());
      name.pop_back();  // the closing quote
      continue;
    }
    if (line.empty() || line.find("chunkCount") != std::string::npos) continue;
    if (line.find("file ") == 0 || line.find("file format version") != std::string::npos) continue;
    current.push_back(line);
  }
  flush();
  return parts;
}

TEST(ExrMultipart, ThreeTensorsReadBackEachEqualToItsSingleFile) {
  ThreeTensors x;
  const fs::path dir = test::temp_dir("multipart-three");
  const std::string path = (dir / "clip.exr").string();
  const auto items = x.items();
  auto st = write_multipart_exr(path, items);
  ASSERT_TRUE(st.ok()) << core::format_error(st.error());

  auto names = list_motion_tensors(path);
  ASSERT_TRUE(names.ok()) << core::format_error(names.error());
  EXPECT_EQ(names.value(), x.names);
  auto parts = list_exr_parts(path);
  ASSERT_TRUE(parts.ok());
  EXPECT_EQ(parts.value(), (std::vector<std::string>{
                               "body-01/limb-vector-robust/joints", "body-01/limb-vector-robust/frames",
                               "body-02/limb-vector-robust/joints", "body-02/limb-vector-robust/frames",
                               "body-03/copy/joints", "body-03/copy/frames"}));

  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(x.names[i]);
    const std::string single = (dir / ("single" + std::to_string(i) + ".exr")).string();
    ASSERT_TRUE(write_file_atomic(single, x.bytes[i]).ok());
    auto want = read_motion_tensor(single);
    ASSERT_TRUE(want.ok());
    auto got = read_motion_tensor(path, x.names[i]);
    ASSERT_TRUE(got.ok()) << core::format_error(got.error());
    expect_same_tensor(got.value(), want.value());

    // Every attribute of both parts, as a reader we did not write prints them.
    if (!test::executable_exists(kExrHeader)) continue;
    const auto multi_parts = exrheader_parts(path);
    const auto single_parts = exrheader_parts(single);
    for (const char* part : {"joints", "frames"}) {
      ASSERT_TRUE(single_parts.count(part));
      const std::string full = x.names[i] + "/" + part;
      ASSERT_TRUE(multi_parts.count(full)) << full;
      EXPECT_EQ(multi_parts.at(full), single_parts.at(part)) << full;
      EXPECT_GT(single_parts.at(part).size(), 5u);
    }
  }
  // The single-tensor reading of the multi-part file names the file and the missing part.
  auto plain = read_motion_tensor(path);
  ASSERT_FALSE(plain.ok());
  EXPECT_EQ(plain.error().code, core::ErrorCode::Syntax);
  EXPECT_EQ(plain.error().file, path);
  EXPECT_NE(plain.error().message.find("no part 'joints'"), std::string::npos) << plain.error().message;
  auto missing = read_motion_tensor(path, "body-04/copy");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, path);
  EXPECT_NE(missing.error().message.find("no motion tensor 'body-04/copy': the file has no part 'body-04/copy/joints'"),
            std::string::npos)
      << missing.error().message;
  fs::remove_all(dir);
}

TEST(ExrMultipart, AssemblyIsDeterministicAndCopiesTheCompressedChunks) {
  ThreeTensors x;
  const auto items = x.items();
  auto first = assemble_multipart_exr(items);
  auto second = assemble_multipart_exr(items);
  ASSERT_TRUE(first.ok()) << core::format_error(first.error());
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(first.value(), second.value());
  // Chunks copied, not re-encoded: the file is about the sum of its inputs (headers and
  // offset tables aside), and the ZIP input's compressed bytes appear in it verbatim.
  const size_t sum = x.bytes[0].size() + x.bytes[1].size() + x.bytes[2].size();
  EXPECT_LT(first->size(), sum + 2000);
  EXPECT_GT(first->size() + 2000, sum);
  const std::string zip_tail = x.bytes[0].substr(x.bytes[0].size() - 256);
  EXPECT_NE(first->find(zip_tail), std::string::npos);
}

TEST(ExrMultipart, SingleFileNamesListAsTheEmptyName) {
  test::TensorFixture fx(10);
  const fs::path dir = test::temp_dir("multipart-single");
  const std::string path = (dir / "clip.exr").string();
  ASSERT_TRUE(write_motion_tensor(path, fx.input).ok());
  auto names = list_motion_tensors(path);
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(names.value(), std::vector<std::string>{""});
  auto missing = list_motion_tensors((dir / "none.exr").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, core::ErrorCode::Io);
  fs::remove_all(dir);
}

TEST(ExrMultipart, RefusesEmptyRepeatedOrUnprintablePrefixes) {
  ThreeTensors x;
  const auto expect_invalid = [](std::vector<NamedExr> items, const std::string& needle) {
    auto r = assemble_multipart_exr(items);
    ASSERT_FALSE(r.ok()) << needle;
    EXPECT_EQ(r.error().code, core::ErrorCode::InvalidArgument);
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  expect_invalid({{"a", x.bytes[0]}, {"", x.bytes[1]}}, "a part prefix is empty");
  expect_invalid({{"a", x.bytes[0]}, {"b", x.bytes[1]}, {"a", x.bytes[2]}}, "part prefix 'a': appears twice");
  expect_invalid({{std::string("a\nb"), x.bytes[0]}}, "outside printable ASCII");
  expect_invalid({{std::string("caf\xc3\xa9"), x.bytes[0]}}, "outside printable ASCII");
  expect_invalid({}, "no parts to assemble");
  // Not an EXR file: Io, naming the prefix.
  auto r = assemble_multipart_exr(std::vector<NamedExr>{{"body-1", "not an exr file"}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::Io);
  EXPECT_NE(r.error().message.find("part prefix 'body-1'"), std::string::npos) << r.error().message;
  // Truncated inputs: an error, never a crash.
  for (size_t len = 0; len < x.bytes[0].size(); len += 97) {
    auto cut = assemble_multipart_exr(std::vector<NamedExr>{{"t", std::string_view(x.bytes[0]).substr(0, len)}});
    EXPECT_FALSE(cut.ok()) << len;
  }
  // Nothing is written on error.
  const fs::path dir = test::temp_dir("multipart-refuse");
  const std::string path = (dir / "clip.exr").string();
  auto st = write_multipart_exr(path, std::vector<NamedExr>{{"a", x.bytes[0]}, {"a", x.bytes[1]}});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().file, path);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(ExrMultipart, PartNamesThatWouldCollideAreRefused) {
  // Distinct prefixes can still give one part name twice, e.g. a multi-part input under a
  // prefix that another input's prefix extends.
  ThreeTensors x;
  auto inner = assemble_multipart_exr(std::vector<NamedExr>{{"b", x.bytes[0]}});
  ASSERT_TRUE(inner.ok());
  // "a" + "b/joints" = "a/b/joints" and "a/b" + "joints" = "a/b/joints".
  auto r = assemble_multipart_exr(std::vector<NamedExr>{{"a", inner.value()}, {"a/b", x.bytes[1]}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find("two parts would be named 'a/b/joints'"), std::string::npos) << r.error().message;
}

TEST(ExrMultipart, DifferentDisplayWindowsBecomeTheirUnion) {
  // A time-rows and a frame-rows tensor: display windows 40x5 and 5x40. OpenEXR wants one
  // display window per file; the data windows (the pixels) are untouched.
  test::TensorFixture a(40, 1), b(40, 2);
  b.input.layout = TensorLayout::FrameRows;
  auto ea = encode_motion_tensor(a.input);
  auto eb = encode_motion_tensor(b.input);
  ASSERT_TRUE(ea.ok() && eb.ok());
  const fs::path dir = test::temp_dir("multipart-union");
  const std::string path = (dir / "clip.exr").string();
  auto st = write_multipart_exr(path, std::vector<NamedExr>{{"a", ea.value()}, {"b", eb.value()}});
  ASSERT_TRUE(st.ok()) << core::format_error(st.error());
  auto ta = read_motion_tensor(path, "a");
  auto tb = read_motion_tensor(path, "b");
  ASSERT_TRUE(ta.ok() && tb.ok());
  EXPECT_EQ(ta->layout, TensorLayout::TimeRows);
  EXPECT_EQ(tb->layout, TensorLayout::FrameRows);
  EXPECT_EQ(ta->positions.size(), tb->positions.size());
  // Each equals its own fixture (the two differ by seed).
  EXPECT_EQ(ta->positions[ta->index(7, 2) * 3 + 1], static_cast<float>(a.poses.position(7, 2).y()));
  EXPECT_EQ(tb->positions[tb->index(7, 2) * 3 + 1], static_cast<float>(b.poses.position(7, 2).y()));
  if (test::executable_exists(kExrHeader)) {
    const auto parts = exrheader_parts(path);
    for (const auto& [name, lines] : parts) {
      bool found = false;
      for (const auto& l : lines) found = found || l.find("displayWindow (type box2i): (0 0) - (39 39)") != std::string::npos;
      EXPECT_TRUE(found) << name;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace footfall::io
