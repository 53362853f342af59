#include "io/npz/npz.h"

#include <cstring>

#include "io/npz/npy.h"
#include "tests/test_support.h"

// numpy itself reads these files in tests/python/test_npz.py; here: the header rules, the
// round trip of the reader the humanml3d artefact uses, and deterministic archives.
namespace footfall::io {
namespace {

std::string header_of(const std::string& npy) {
  const std::size_t len = static_cast<unsigned char>(npy[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(npy[9])) << 8);
  return npy.substr(10, len);
}

TEST(Npy, HeaderIsNumpysDictPaddedToSixtyFourBytes) {
  const std::vector<float> v(6, 1.5f);
  const std::string npy = encode_npy(npy_float32("x", {2, 3}, v));
  ASSERT_GE(npy.size(), 10u);
  EXPECT_EQ(npy.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::string header = header_of(npy);
  EXPECT_EQ(header.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 0), 0u) << header;
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ((10 + header.size()) % 64, 0u);
  EXPECT_EQ(npy.size(), 10 + header.size() + 6 * sizeof(float));
}

TEST(Npy, OneDimensionalAndScalarShapesUsePythonTupleSyntax) {
  const std::vector<std::int32_t> v{1, 2, 3};
  EXPECT_NE(header_of(encode_npy(npy_int32("p", {3}, v))).find("'shape': (3,), }"), std::string::npos);
  EXPECT_NE(header_of(encode_npy(npy_scalar_float64("fps", 120.0))).find("'descr': '<f8'"), std::string::npos);
  EXPECT_NE(header_of(encode_npy(npy_scalar_float64("fps", 120.0))).find("'shape': (), }"), std::string::npos);
}

TEST(Npy, StringsAreFixedWidthUtf32PaddedWithNul) {
  const std::vector<std::string> names{"Hips", "Kn\xc3\xa9"};  // "Kné": 3 code points
  const NpyArray a = npy_strings("joint_names", names);
  EXPECT_EQ(a.descr, "<U4");
  ASSERT_EQ(a.data.size(), 2u * 4u * 4u);
  std::u32string second(4, U'\0');
  std::memcpy(second.data(), a.data.data() + 16, 16);
  EXPECT_EQ(second, std::u32string(U"Kn\u00e9\0", 4));
  // A byte that is not UTF-8 becomes U+FFFD instead of corrupting the neighbours.
  const NpyArray bad = npy_string("s", "a\xff" "b");
  EXPECT_EQ(bad.descr, "<U3");
  EXPECT_TRUE(bad.shape.empty());
  std::u32string text(3, U'\0');
  std::memcpy(text.data(), bad.data.data(), 12);
  EXPECT_EQ(text, U"a\uFFFDb");
}

TEST(Npy, Float32RoundTripsThroughTheReader) {
  std::vector<float> v(2 * 22 * 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.25f * static_cast<float>(i) - 3.0f;
  auto back = decode_npy_float32(encode_npy(npy_float32("j", {2, 22, 3}, v)), "j.npy");
  ASSERT_TRUE(back.ok()) << core::format_error(back.error());
  EXPECT_EQ(back->shape, (std::vector<std::int64_t>{2, 22, 3}));
  EXPECT_EQ(back->values, v);
}

TEST(Npy, ReaderRefusesWhatFootfallDoesNotWrite) {
  const std::vector<float> v(4, 0.0f);
  const std::string good = encode_npy(npy_float32("j", {4}, v));
  const std::vector<double> d(4, 0.0);
  for (const std::string& bad : {std::string("not an npy"), good.substr(0, good.size() - 1), good + "x",
                                 encode_npy(npy_float64("j", {4}, d)), good.substr(0, 20)}) {
    auto r = decode_npy_float32(bad, "bad.npy");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, core::ErrorCode::Syntax);
    EXPECT_EQ(r.error().file, "bad.npy");
  }
  // A shape whose product overflows is refused, not allocated.
  std::string huge = good;
  const std::string h = header_of(good);
  std::string h2 = h;
  h2.replace(h2.find("(4,)"), 4, "(99999999999, 99999999999, 4)");
  h2.resize(h.size(), ' ');
  h2.back() = '\n';
  huge.replace(10, h.size(), h2);
  EXPECT_FALSE(decode_npy_float32(huge, "huge.npy").ok());
}

TEST(Npz, ArchivesAreByteIdenticalAndRefuseDuplicateNames) {
  const std::vector<float> v{1.0f, 2.0f, 3.0f};
  const std::vector<NpyArray> arrays{npy_float32("a", {3}, v), npy_string("b", "text")};
  for (NpzCompression c : {NpzCompression::Stored, NpzCompression::Deflate}) {
    auto first = encode_npz(arrays, c);
    ASSERT_TRUE(first.ok()) << core::format_error(first.error());
    auto second = encode_npz(arrays, c);
    ASSERT_TRUE(second.ok());
    EXPECT_EQ(*first, *second);
    EXPECT_EQ(first->substr(0, 4), std::string("PK\x03\x04", 4));
    // The local header's time and date (offsets 10-13): 1980-01-01 00:00.
    EXPECT_EQ(first->substr(10, 4), std::string("\x00\x00\x21\x00", 4));
  }
  const std::vector<NpyArray> twice{npy_float32("a", {3}, v), npy_float32("a", {3}, v)};
  EXPECT_FALSE(encode_npz(twice, NpzCompression::Stored).ok());
}

}  // namespace
}  // namespace footfall::io
