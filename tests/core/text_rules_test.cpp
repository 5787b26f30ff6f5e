// The character rules of client-given names and texts: lengths in code
// points, control characters refused, identifiers that are safe path segments.
#include "bondline/core/text_rules.hpp"

#include <gtest/gtest.h>

namespace bondline {
namespace {

TEST(TextRules, LengthsAreCountedInCodePoints) {
  EXPECT_EQ(utf8Length(""), 0u);
  EXPECT_EQ(utf8Length("abc"), 3u);
  EXPECT_EQ(utf8Length("\xc3\xa9t\xc3\xa9"), 3u);          // été
  EXPECT_EQ(utf8Length("\xe2\x82\xac"), 1u);                // €
  EXPECT_EQ(utf8Length("\xf0\x9f\x9a\x81"), 1u);            // a helicopter
  EXPECT_FALSE(labelProblem(std::string(64, 'a'), 64));
  std::string sixty_four_e;
  for (int i = 0; i < 64; ++i) sixty_four_e += "\xc3\xa9";
  EXPECT_FALSE(labelProblem(sixty_four_e, 64)) << "128 bytes, 64 characters";
  EXPECT_EQ(labelProblem(sixty_four_e + "\xc3\xa9", 64), "must be 1 to 64 characters, got 65");
  EXPECT_EQ(labelProblem("", 64), "must be 1 to 64 characters, got 0");
}

TEST(TextRules, InvalidUtf8AndControlCharactersAreRefused) {
  for (const char* invalid : {"\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf5\x80\x80\x80", "\x80", "a\xe2\x82"}) {
    EXPECT_FALSE(isValidUtf8(invalid)) << invalid;
    EXPECT_EQ(labelProblem(invalid, 64), "must be 1 to 64 characters of valid UTF-8");
  }
  for (const std::string& control : {std::string("a\0b", 3), std::string("a\nb"), std::string("a\rb"), std::string("\x1b[0m"),
                                    std::string("a\x7f"), std::string("a\xc2\x9b")}) {
    EXPECT_TRUE(hasControlCharacter(control));
    EXPECT_TRUE(labelProblem(control, 64)->find("without control characters") != std::string::npos);
  }
  EXPECT_FALSE(hasControlCharacter("strain gauge \xc3\x98 12 mm"));
  EXPECT_FALSE(hasControlCharacter("\xc2\xa0"));  // no-break space: printable
}

TEST(TextRules, IdentifiersAreSafePathSegments) {
  for (const std::string& good : {std::string("m-1"), std::string("pier_wall.2"), std::string("A"), std::string("..a"),
                                 std::string("a.."), std::string(64, 'x')}) {
    EXPECT_TRUE(isIdentifier(good)) << good;
  }
  for (const std::string& bad : {std::string("."), std::string(".."), std::string(), std::string(65, 'x'), std::string("a/b"),
                                std::string("a b"), std::string("\xc3\xa9")}) {
    EXPECT_FALSE(isIdentifier(bad)) << bad;
  }
}

}  // namespace
}  // namespace bondline
