// ssch/utf8.hpp against an independent decoder (tests/oracle/utf8_decoder.hpp): exhaustively on
// every string of one to three bytes, on every four-byte lead with the boundary continuation
// bytes, and on seeded random strings for the whole-text functions.
#include "ssch/utf8.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "oracle/utf8_decoder.hpp"

namespace ssch {
namespace {

TEST(Utf8, SequenceLengthAgreesWithTheDecoderOnEveryShortString) {
  std::string text(3, '\0');
  std::size_t mismatches = 0;
  for (unsigned a = 0; a < 256; ++a) {
    text.assign(1, static_cast<char>(a));
    mismatches += utf8SequenceLength(text, 0) != oracle::decodedLength(text, 0);
    for (unsigned b = 0; b < 256; ++b) {
      text.assign({static_cast<char>(a), static_cast<char>(b)});
      mismatches += utf8SequenceLength(text, 0) != oracle::decodedLength(text, 0);
      if (a < 0xE0 || a > 0xEF) continue;  // three-byte leads only: 16 x 65,536 strings
      for (unsigned c = 0; c < 256; ++c) {
        text.assign({static_cast<char>(a), static_cast<char>(b), static_cast<char>(c)});
        mismatches += utf8SequenceLength(text, 0) != oracle::decodedLength(text, 0);
      }
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

TEST(Utf8, SequenceLengthAgreesOnFourByteLeads) {
  const unsigned edges[] = {0x00, 0x7F, 0x80, 0x8F, 0x90, 0xBF, 0xC0, 0xFF};
  std::size_t mismatches = 0;
  for (unsigned a = 0xF0; a < 0x100; ++a) {
    for (unsigned b = 0; b < 256; ++b) {
      for (unsigned c : edges) {
        for (unsigned d : edges) {
          const std::string text{static_cast<char>(a), static_cast<char>(b), static_cast<char>(c),
                                 static_cast<char>(d)};
          mismatches += utf8SequenceLength(text, 0) != oracle::decodedLength(text, 0);
        }
      }
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

TEST(Utf8, KnownStrings) {
  EXPECT_EQ(firstInvalidUtf8(""), std::string_view::npos);
  EXPECT_EQ(firstInvalidUtf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\xA4\x96"), std::string_view::npos);
  EXPECT_EQ(firstInvalidUtf8("caf\xE9"), 3u);           // Latin-1 e-acute
  EXPECT_EQ(firstInvalidUtf8("a\xC0\xAF"), 1u);         // overlong '/'
  EXPECT_EQ(firstInvalidUtf8("ab\xED\xA0\x80"), 2u);    // the surrogate U+D800
  EXPECT_EQ(firstInvalidUtf8("\xF4\x90\x80\x80"), 0u);  // U+110000
  EXPECT_EQ(firstInvalidUtf8("ok\xE2\x82"), 2u);        // cut off by the end
  EXPECT_EQ(replaceInvalidUtf8("caf\xE9"), "caf\xEF\xBF\xBD");
  EXPECT_EQ(replaceInvalidUtf8("\xE2\x82x"), "\xEF\xBF\xBD\xEF\xBF\xBDx");  // one per bad byte
  EXPECT_EQ(replaceInvalidUtf8("\xE2\x82\xAC"), "\xE2\x82\xAC");
}

TEST(Utf8, WholeTextFunctionsAgreeWithTheDecoderOnRandomStrings) {
  std::mt19937_64 random(20261215);
  // Mostly valid text with a few hostile bytes, so that both outcomes are common.
  const std::string pieces[] = {
      "a",       "Z",    "\n",       "\xC3\xA9",     "\xE2\x82\xAC",     "\xF0\x9F\xA4\x96",
      "\xE9",    "\x80", "\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xFF",
      "\xE2\x82"};
  std::uniform_int_distribution<std::size_t> pick(0, std::size(pieces) - 1), count(0, 12);
  std::size_t valid = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string text;
    for (std::size_t k = count(random); k > 0; --k) text += pieces[pick(random)];
    const bool well_formed = oracle::wellFormed(text);
    valid += well_formed;
    ASSERT_EQ(firstInvalidUtf8(text) == std::string_view::npos, well_formed) << text;
    const std::size_t at = firstInvalidUtf8(text);
    if (!well_formed) {
      ASSERT_TRUE(oracle::wellFormed(text.substr(0, at))) << text;
      ASSERT_EQ(oracle::decodedLength(text, at), 0u) << text;
    }
    const std::string replaced = replaceInvalidUtf8(text);
    ASSERT_TRUE(oracle::wellFormed(replaced)) << text;
    if (well_formed) {
      ASSERT_EQ(replaced, text);
    }
  }
  EXPECT_GT(valid, 2000u);
  EXPECT_LT(valid, 18000u);
}

// An excerpt is whole up to its limit, and past it is cut before a character, never inside one.
TEST(Utf8, ExcerptsCutAtCharacterBoundaries) {
  EXPECT_EQ(excerpt("abc", 3), "abc");
  EXPECT_EQ(excerpt("abcd", 3), "abc... (4 bytes)");
  const std::string robot = "\xF0\x9F\xA4\x96";  // U+1F916, four bytes
  for (std::size_t limit = 0; limit < 12; ++limit) {
    const std::string text = "ab" + robot + robot;
    const std::string cut = excerpt(text, limit);
    const std::size_t kept = limit < 2 ? limit : limit < 6 ? 2 : limit < 10 ? 6 : 10;
    if (kept == text.size()) {
      EXPECT_EQ(cut, text) << limit;
    } else {
      EXPECT_EQ(cut, text.substr(0, kept) + "... (10 bytes)") << limit;
    }
    EXPECT_EQ(firstInvalidUtf8(cut), std::string_view::npos) << limit;
  }
  // Bytes that are no UTF-8 at all are cut within three bytes of the limit.
  EXPECT_EQ(excerpt(std::string(10, '\x80'), 5), std::string(2, '\x80') + "... (10 bytes)");
}

TEST(Utf8, CharacterCountCountsCodePointsAndMalformedBytes) {
  EXPECT_EQ(characterCount(""), 0u);
  EXPECT_EQ(characterCount("caf\xc3\xa9"), 4u);
  EXPECT_EQ(characterCount("\xF0\x9F\xA4\x96x"), 2u);
  EXPECT_EQ(characterCount("\xff\xc3"), 2u);  // a stray byte and a cut sequence
}

TEST(Utf8, TableCellsCannotDriveTheTerminal) {
  EXPECT_EQ(tableCell("arm", 6), "arm   ");
  EXPECT_EQ(tableCell("caf\xc3\xa9", 6), "caf\xc3\xa9  ");  // padded by characters, not bytes
  // ESC [2J (clear screen), a newline, a tab, DEL and C1's CSI (U+009B) become '?'.
  EXPECT_EQ(tableCell("a\x1b[2Jb\nc\td\x7f"
                      "e\xc2\x9b"
                      "f",
                      0),
            "a?[2Jb?c?d?e?f");
  EXPECT_EQ(tableCell("\xc2\xa0", 0), "\xc2\xa0");  // U+00A0 is no control character
  EXPECT_EQ(tableCell("x\xff", 0), "x\xEF\xBF\xBD");
  const std::string long_name(100, 'n');
  EXPECT_EQ(tableCell(long_name, 0, 10), "nnnnnnn...");
  EXPECT_EQ(tableCell(long_name, 12, 10), "nnnnnnn...  ");
  EXPECT_EQ(tableCell("nnnnnnnnnn", 0, 10), "nnnnnnnnnn");  // exactly the limit: kept whole
  EXPECT_EQ(tableCell(std::string(3, '\xF0') + "abc", 0, 4), "\xEF\xBF\xBD...");
}

}  // namespace
}  // namespace ssch
