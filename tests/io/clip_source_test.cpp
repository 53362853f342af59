// The format registry: every format has one source, found by extension whatever its case.
#include "io/clip_source.h"

#include <set>

#include <gtest/gtest.h>

#include "io/read_clip.h"
#include "tests/test_support.h"

namespace footfall::io {
namespace {

TEST(ClipSource, EveryFormatCoreNamesHasExactlyOneSource) {
  std::set<core::SourceFormat> seen;
  for (const ClipSource* s : clip_sources()) EXPECT_TRUE(seen.insert(s->format()).second);
  for (const auto& f : core::kSourceFormatNames) EXPECT_TRUE(seen.count(f.value)) << f.name;
  EXPECT_EQ(seen.size(), std::size(core::kSourceFormatNames));
}

TEST(ClipSource, FindsTheSourceByExtensionCaseInsensitively) {
  ASSERT_NE(clip_source_for("a/WALK.BVH"), nullptr);
  EXPECT_EQ(clip_source_for("a/WALK.BVH")->format(), core::SourceFormat::Bvh);
  EXPECT_EQ(clip_source_for("02_01.Amc")->format(), core::SourceFormat::AsfAmc);
  EXPECT_EQ(clip_source_for("02.asf"), nullptr);  // a skeleton, not a clip
  EXPECT_EQ(clip_source_for("notes.txt"), nullptr);
  EXPECT_EQ(clip_source_for("dir.bvh/file"), nullptr);
  EXPECT_TRUE(is_motion_file("x/Y.BVH"));
}

TEST(ClipSource, AnAmcNamesItsAsfAsACompanionFile) {
  const std::string amc = (test::source_dir() / "data/cmu-asf-amc/02_03.amc").string();
  const auto files = clip_source_for(amc)->companion_files(amc, "");
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(std::filesystem::path(files[0]).filename(), "02.asf");
  auto clip = read_clip(amc);
  ASSERT_TRUE(clip.ok()) << core::format_error(clip.error());
  EXPECT_EQ(clip->format, core::SourceFormat::AsfAmc);
}

TEST(ClipSource, AnUnknownExtensionIsAnErrorNamingTheKnownOnes) {
  auto r = parse_clip("HIERARCHY", "clip.fbx");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "clip.fbx");
  EXPECT_NE(r.error().message.find(".bvh"), std::string::npos);
  EXPECT_NE(r.error().message.find(".amc"), std::string::npos);
}

}  // namespace
}  // namespace footfall::io
