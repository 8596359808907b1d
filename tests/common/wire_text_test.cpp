#include "common/log/wire_text.hpp"

#include <gtest/gtest.h>

namespace forcelink {
namespace {

TEST(WireText, PrintableUtf8PassesUnchanged) {
  EXPECT_EQ(sanitize_wire_text("master-1 Ärztin 東京"), "master-1 Ärztin 東京");
}

TEST(WireText, ANewlineCannotForgeALogLine) {
  EXPECT_EQ(sanitize_wire_text("m\n[error] forged\r\t\x1b[2J\x7f"), "m\\x0A[error] forged\\x0D\\x09\\x1B[2J\\x7F");
}

TEST(WireText, TheBackslashIsEscapedSoAnEscapeCannotBeForged) {
  EXPECT_EQ(sanitize_wire_text("a\\x0Ab"), "a\\\\x0Ab");
}

TEST(WireText, InvalidUtf8BecomesReplacementCharacters) {
  // A lone continuation byte, a truncated 3-byte lead, an overlong '/', a surrogate, a byte never in UTF-8.
  EXPECT_EQ(sanitize_wire_text("a\x80" "b"), "a\xEF\xBF\xBD" "b");
  EXPECT_EQ(sanitize_wire_text("\xE2\x82"), "\xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(sanitize_wire_text("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(sanitize_wire_text("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(sanitize_wire_text("\xFF"), "\xEF\xBF\xBD");
}

TEST(WireText, HiddenDirectionAndC1ControlsAreEscaped) {
  EXPECT_EQ(sanitize_wire_text("abc\xE2\x80\xAE" "fed"), "abc\\u{202E}fed");  // RIGHT-TO-LEFT OVERRIDE
  EXPECT_EQ(sanitize_wire_text("\xC2\x85"), "\\u{0085}");                     // NEXT LINE (C1)
  EXPECT_EQ(sanitize_wire_text("\xE2\x80\xA8"), "\\u{2028}");                 // LINE SEPARATOR
}

TEST(WireText, LongTextIsCutAndSaysSo) {
  const std::string long_name(1000, 'x');
  EXPECT_EQ(sanitize_wire_text(long_name, 8), "xxxxxxxx\xE2\x80\xA6");
  EXPECT_EQ(sanitize_wire_text("12345678", 8), "12345678");  // exactly the cap: nothing cut
}

TEST(WireText, ACharacterTheCapCutsIsDroppedNotReplaced) {
  // "ab" then 東 (3 bytes): a cap of 4 cuts 東 after its second byte.
  EXPECT_EQ(sanitize_wire_text("ab\xE6\x9D\xB1", 4), "ab\xE2\x80\xA6");
}

TEST(WireText, TheResultStaysWithinItsStatedBound) {
  // The worst inputs per byte: controls (4 bytes out per byte in), invalid bytes (3), C1 (8 per 2).
  for (const std::string& unit : {std::string("\x01"), std::string("\xFF"), std::string("\xC2\x85")}) {
    std::string raw;
    while (raw.size() < 200) raw += unit;
    EXPECT_LE(sanitize_wire_text(raw, 64).size(), 4u * 64u + 3u);
  }
}

}  // namespace
}  // namespace forcelink
