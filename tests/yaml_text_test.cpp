// Tests of parseYamlText (yaml_text.hpp). The oracle for the value is nlohmann's JSON parser: JSON
// text is YAML 1.2, so random JSON documents must read as the value nlohmann reads. The core
// schema's scalars, anchors and merge keys are checked against values written out by hand, and
// every refusal is one line naming the place.
#include "ssch/fit/yaml_text.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "ssch/ssch.hpp"
#include "support/input_error.hpp"
#include "support/random_json.hpp"

namespace ssch::fit {
namespace {

using Json = nlohmann::json;

Json yaml(const std::string& text) {
  return parseYamlText(text, "c.yaml");
}

TEST(YamlText, JsonTextReadsAsTheValueNlohmannReads) {
  test::Random random(20261217);
  for (int trial = 0; trial < 500; ++trial) {
    const Json value = test::randomJson(random, 4);
    for (const int indent : {-1, 2}) {
      const std::string text = value.dump(indent);
      const Json expected = Json::parse(text);
      EXPECT_EQ(yaml(text), expected) << text;
    }
  }
}

/// The JSON type, with signed and unsigned integers alike (nlohmann reads 8 as unsigned).
std::string kind(const Json& value) {
  return value.is_number_integer() ? "integer" : value.type_name();
}

TEST(YamlText, PlainScalarsResolveByTheCoreSchema) {
  const std::vector<std::pair<std::string, Json>> cases = {
      {"null", nullptr},
      {"~", nullptr},
      {"", nullptr},
      {"NULL", nullptr},
      {"true", true},
      {"False", false},
      {"yes", "yes"},  // a YAML 1.1 boolean, a string in 1.2
      {"8", 8},
      {"-8", -8},
      {"+8", 8},
      {"007", 7},
      {"0o17", 15},
      {"0x1F", 31},
      {"18446744073709551615", 18446744073709551615u},
      {"-9223372036854775808", std::numeric_limits<std::int64_t>::min()},
      {"123456789012345678901234567890", 1.2345678901234568e29},
      {"1.5", 1.5},
      {"-.5", -0.5},
      {"1.", 1.0},
      {"2e3", 2000.0},
      {"2.5E-3", 0.0025},
      {"1e-400", 0.0},  // underflow reads as zero, as JSON's
      {"1.5.5", "1.5.5"},
      {"0x", "0x"},
      {"e3", "e3"},
      {"auto:0.03", "auto:0.03"},
      {"circ1", "circ1"},
  };
  for (const auto& [scalar, expected] : cases) {
    const Json value = yaml("v: " + scalar)["v"];
    EXPECT_EQ(value, expected) << "'" << scalar << "' read as " << value.dump();
    EXPECT_EQ(kind(value), kind(expected)) << "'" << scalar << "' read as " << value.dump();
  }
  EXPECT_TRUE(std::isinf(yaml("v: -.inf")["v"].get<double>()));
  EXPECT_LT(yaml("v: -.inf")["v"].get<double>(), 0.0);
  EXPECT_TRUE(std::isnan(yaml("v: .NaN")["v"].get<double>()));
  // Quoted scalars and !!str are strings whatever they hold.
  EXPECT_EQ(yaml("a: '8'\nb: \"true\"\nc: !!str 1.5"),
            Json({{"a", "8"}, {"b", "true"}, {"c", "1.5"}}));
  // Keys are names as written.
  EXPECT_EQ(yaml("1: a\ntrue: b\n1.5: c"), Json({{"1", "a"}, {"true", "b"}, {"1.5", "c"}}));
  EXPECT_EQ(yaml(""), Json());
  EXPECT_EQ(yaml("# only a comment\n"), Json());
}

TEST(YamlText, BlockCollectionsReadAsTheirJson) {
  const std::string text = R"(# a config
bodies:
  lHand:
    points: 8
  head: {points: "auto:0.03"}
joints:
  torso0:
    sweep: circ1
    acceleration: 20
    uncertainty: 0.0
list:
  - 1
  - [2, three]
  -
)";
  EXPECT_EQ(yaml(text), Json::parse(R"({"bodies": {"lHand": {"points": 8},
      "head": {"points": "auto:0.03"}}, "joints": {"torso0": {"sweep": "circ1",
      "acceleration": 20, "uncertainty": 0.0}}, "list": [1, [2, "three"], null]})"));
}

TEST(YamlText, AliasesCopyTheirAnchorAndMergeKeysFillWhatIsNotSet) {
  const std::string text = R"(joints:
  a: &arm {sweep: circ2, acceleration: 20}
  b: *arm
  c: {<<: *arm, sweep: circ1}
  d:
    sweep: trans1
    <<: [{acceleration: 5, velocity: 1}, *arm]
names: [&n hand, *n]
)";
  EXPECT_EQ(yaml(text), Json::parse(R"({"joints": {
      "a": {"sweep": "circ2", "acceleration": 20},
      "b": {"sweep": "circ2", "acceleration": 20},
      "c": {"sweep": "circ1", "acceleration": 20},
      "d": {"sweep": "trans1", "acceleration": 5, "velocity": 1}},
      "names": ["hand", "hand"]})"));
}

TEST(YamlText, RefusesWithOneLineErrorsNamingThePlace) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"a: 1\na: 2", "c.yaml: line 2, column 1: duplicate key 'a'"},
      {"a:\n  b: 1\n  c: 2\n  b: 3", "c.yaml: line 4, column 3: duplicate key 'b'"},
      {"a: {<<: {x: 1}, <<: {y: 2}}", "c.yaml: line 1, column 17: duplicate key '<<'"},
      {"a: {<<: 3}", "c.yaml: line 1, column 9: a merge key '<<' takes a mapping or a list of"},
      {"? [a]\n: 1", "c.yaml: line 1, column 3: a key that is not a scalar; keys are names"},
      {": 1", "c.yaml: line 1, column 1: an empty or null key; keys are names"},
      {"null: 1", "c.yaml: line 1, column 1: an empty or null key"},
      {"a: 0x1FFFFFFFFFFFFFFFF", "c.yaml: line 1, column 4: an integer beyond 64 bits"},
      {"a: -" + std::string(400, '9'), "c.yaml: line 1, column 4: number overflow parsing '-999"},
      {"a: &x 1\n*x : 2", "c.yaml: line 2, column 1: an alias as a key; keys are names"},
      {"a: 1\n---\nb: 2", "c.yaml: line 2, column 1: a second YAML document"},
      {"a: !!int 3", "c.yaml: line 1, column 4: the tag 'tag:yaml.org,2002:int' is not supported"},
      {"a: !joint {}", "c.yaml: line 1, column 4: the tag '!joint' is not supported"},
      {"a: 1e400", "c.yaml: line 1, column 4: number overflow parsing '1e400'"},
      {"a: -1.5e99999999999999999999", "c.yaml: line 1, column 4: number overflow parsing"},
      {"a: &x [1, *x]", "c.yaml: line 1, column 11: an alias of an anchor not yet complete"},
      {"a: *nowhere", "c.yaml: invalid YAML at line 1, column 4: the referenced anchor is not"},
      {"a: [1, 2", "c.yaml: invalid YAML at line 1, column 1: end of sequence flow not found"},
      {"a: b: c", "c.yaml: invalid YAML at line 1, column 5: illegal map value"},
      {std::string("a: 1\nb: \0", 9), "c.yaml: invalid YAML at line 2, column 4: a NUL byte"},
      {"a: 1\nb: \xff\xfe", "c.yaml: invalid YAML at line 2, column 4: a byte that is not UTF-8"},
      {"a: \"next\\Nline\"", "c.yaml: line 1, column 4: a string that is not UTF-8 once its"},
      {"{\"\\_\": 1}", "c.yaml: line 1, column 2: a string that is not UTF-8 once its"},
  };
  for (const auto& [text, expected] : bad) {
    const std::string message = test::inputErrorOf([&] { yaml(text); });
    EXPECT_EQ(message.rfind(expected, 0), 0u) << "text: " << text << "\nmessage: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(YamlText, NestingBeyondTheParserLimitIsRefused) {
  const std::string flow = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_NE(test::inputErrorOf([&] { yaml(flow); }).find("nested deeper than"), std::string::npos);
  std::string block;
  for (int k = 0; k < 5000; ++k) block += "- ";
  EXPECT_NE(test::inputErrorOf([&] { yaml(block + "x"); }).find("nested deeper than"),
            std::string::npos);
}

TEST(YamlText, AliasesCannotExpandTheDocumentPastTwiceItsLength) {
  // The "billion laughs": ten levels of ten aliases each would be 10^10 values from 300 bytes.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (char level = '1'; level <= '9'; ++level) {
    const char below = static_cast<char>(level - 1);
    text.append({'l', level, ':', ' ', '&', 'l', level, ' ', '['});
    for (int k = 0; k < 10; ++k) text.append({k > 0 ? ',' : ' ', '*', 'l', below});
    text += "]\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string message = test::inputErrorOf([&] { yaml(text); });
  EXPECT_NE(message.find("aliases expand the document past"), std::string::npos) << message;
  EXPECT_NE(message.find("line 3, column"), std::string::npos) << message;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  // An alias used a few times stays well inside the bound.
  EXPECT_EQ(yaml("a: &a [1, 2]\nb: *a\nc: *a")["c"], Json({1, 2}));
}

}  // namespace
}  // namespace ssch::fit
