// Tests of parseJsonText (json_text.hpp): the position it reports is the one nlohmann's own
// message gives (an independent count), a NUL byte is named where it is, and what nlohmann refuses
// after the syntax is one line too.
#include "ssch/json_text.hpp"

#include <gtest/gtest.h>

#include <string>

#include "ssch/ssch.hpp"
#include "support/input_error.hpp"

namespace ssch {
namespace {

TEST(JsonText, ReportsThePositionNlohmannReports) {
  for (const std::string text :
       {"garbage", "{\"a\": 1,,}", "[1,\n 2,\n  x]", "{\n\n\"a\": tru }", "[1, 2", ""}) {
    std::string nlohmann_position;
    try {
      const nlohmann::json parsed = nlohmann::json::parse(text);
      FAIL() << "parsed: " << parsed.dump();
    } catch (const nlohmann::json::parse_error& e) {
      const std::string what = e.what();
      const auto at = what.find("line ");
      nlohmann_position = what.substr(at, what.find(':', at) - at);
    }
    const std::string message = test::inputErrorOf([&] { parseJsonText(text, "f.json"); });
    EXPECT_EQ(message.rfind("f.json: invalid JSON at " + nlohmann_position + ": ", 0), 0u)
        << message;
  }
}

TEST(JsonText, ANulByteIsNamedWhereItIs) {
  const std::string text("{\"a\":\n  \"x\0y\"}", 14);
  EXPECT_EQ(test::inputErrorOf([&] { parseJsonText(text, "f.json"); }),
            "f.json: invalid JSON at line 2, column 5: a NUL byte");
}

TEST(JsonText, NumbersBeyondTheDoubleRangeAreOneLine) {
  EXPECT_EQ(test::inputErrorOf([&] { parseJsonText("[1e400]", "f.json"); }),
            "f.json: invalid JSON: number overflow parsing '1e400'");
  EXPECT_EQ(parseJsonText("{\"a\": [1, 2.5]}", "f.json")["a"][1], 2.5);
}

TEST(JsonText, TextPositionCountsLinesAndBytes) {
  EXPECT_EQ(textPosition("ab\ncd", 0), "line 1, column 1");
  EXPECT_EQ(textPosition("ab\ncd", 2), "line 1, column 3");
  EXPECT_EQ(textPosition("ab\ncd", 3), "line 2, column 1");
  EXPECT_EQ(textPosition("ab\ncd", 99), "line 2, column 3");
}

}  // namespace
}  // namespace ssch
