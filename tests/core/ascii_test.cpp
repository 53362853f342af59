// core/ascii.h: the case folding every reader and the config use for keywords and names.
#include "core/ascii.h"

#include <gtest/gtest.h>

namespace footfall::core {
namespace {

TEST(Ascii, FoldsOnlyTheLettersAToZ) {
  EXPECT_EQ(ascii_lowercase("HIERARCHY Offset_End 07-12.BVH"), "hierarchy offset_end 07-12.bvh");
  // UTF-8 bytes (here U+00C4 and U+00D6) and punctuation next to the letter range stay.
  EXPECT_EQ(ascii_lowercase("\xC3\x84Z[@`\xC3\x96"), "\xC3\x84z[@`\xC3\x96");
  EXPECT_EQ(ascii_lower('@'), '@');
  EXPECT_EQ(ascii_lower('['), '[');
  EXPECT_EQ(ascii_lower('A'), 'a');
  EXPECT_EQ(ascii_lower('Z'), 'z');
}

TEST(Ascii, ComparesWithoutCase) {
  EXPECT_TRUE(equals_ignore_case("ROOT", "root"));
  EXPECT_TRUE(equals_ignore_case("LeftUpLeg", "leftupleg"));
  EXPECT_TRUE(equals_ignore_case("", ""));
  EXPECT_FALSE(equals_ignore_case("root", "roots"));
  EXPECT_FALSE(equals_ignore_case("End", "Ent"));
  // '@' and '`' sit just below 'A' and 'a': no folding between them.
  EXPECT_FALSE(equals_ignore_case("@", "`"));
  static_assert(equals_ignore_case("Xrotation", "XROTATION"));
}

}  // namespace
}  // namespace footfall::core
