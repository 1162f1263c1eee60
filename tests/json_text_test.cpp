// Tests of parseJsonText (json_text.hpp): it reads what nlohmann's own parser reads, the position
// it reports is the one nlohmann's message gives (an independent count), a NUL byte is named where
// it is, what nlohmann refuses after the syntax is one line too, and so is a duplicate key.
#include "ssch/json_text.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "ssch/ssch.hpp"
#include "support/input_error.hpp"
#include "support/random_json.hpp"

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

TEST(JsonText, ReadsWhatNlohmannReads) {
  test::Random random(20261217);
  for (int trial = 0; trial < 500; ++trial) {
    const std::string text = test::randomJson(random, 4).dump(trial % 2 ? 2 : -1);
    EXPECT_EQ(parseJsonText(text, "f.json"), nlohmann::json::parse(text)) << text;
  }
}

TEST(JsonText, ADuplicateKeyIsNamedByItsObjectsPointer) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"a": 1, "a": 2})", "f.json: /: duplicate key 'a'"},
      {R"({"bodies": [{"name": "x"}, {"name": "y", "radius": 1, "radius": 1}]})",
       "f.json: /bodies/1: duplicate key 'radius'"},
      {R"({"a/b": {"~": [[], {"k": {}, "k": null}]}})", "f.json: /a~1b/~0/1: duplicate key 'k'"},
      {R"([{"x": {"y": 1}, "z": 2, "x": 3}])", "f.json: /0: duplicate key 'x'"},
  };
  for (const auto& [text, expected] : cases) {
    EXPECT_EQ(test::inputErrorOf([&] { parseJsonText(text, "f.json"); }), expected) << text;
  }
  // The same key in different objects is no duplicate.
  EXPECT_EQ(parseJsonText(R"({"a": {"k": 1}, "b": {"k": 2}, "k": [{"k": 3}]})", "f.json").size(),
            3u);
}

TEST(JsonText, PointerTokensEscapeTildeAndSlash) {
  EXPECT_EQ(jsonPointerToken("a/b~c"), "a~1b~0c");
  EXPECT_EQ(jsonPointerToken("~1"), "~01");
  EXPECT_EQ(jsonPointerToken(""), "");
}

}  // namespace
}  // namespace ssch
