// ssch/number_text.hpp: every finite double, normal or subnormal, reads back bit for bit from its
// shortest decimal and its hex form (std::to_chars writes them, not strtod's counterpart printf),
// on seeded random bit patterns; and the texts that are not one whole number are refused.
#include "ssch/number_text.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace ssch {
namespace {

std::string written(double value, std::chars_format format) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value, format).ptr;
  return std::string(buffer, end);
}

TEST(NumberText, EveryFiniteDoubleReadsBackBitForBit) {
  std::mt19937_64 random(105);
  int subnormals = 0;
  for (int k = 0; k < 200000; ++k) {
    std::uint64_t bits = random();
    if (k % 4 == 0) bits &= 0x800FFFFFFFFFFFFFull;  // exponent 0: a subnormal (or zero)
    double value = 0.0;
    std::memcpy(&value, &bits, sizeof value);
    if (!std::isfinite(value)) continue;
    subnormals += std::fpclassify(value) == FP_SUBNORMAL;
    for (const std::string& text : {written(value, std::chars_format::general),
                                    "0x" + written(std::abs(value), std::chars_format::hex)}) {
      const std::optional<double> read = parseDouble(text);
      ASSERT_TRUE(read) << text;
      if (text[0] == '0' && text[1] == 'x') {
        ASSERT_EQ(*read, std::abs(value)) << text;
      } else {
        ASSERT_EQ(std::memcmp(&*read, &value, sizeof value), 0) << text;  // -0 stays -0
      }
    }
  }
  EXPECT_GT(subnormals, 40000);
}

TEST(NumberText, TextThatIsNotOneWholeNumberIsRefused) {
  EXPECT_EQ(parseDouble("1e-310"), 1e-310);  // std::stod threw out_of_range here
  EXPECT_EQ(parseDouble("4.9406564584124654e-324"), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(parseDouble("1e-400"), 0.0);  // rounds to 0, as any value below half the least
  EXPECT_EQ(parseDouble(" 2.5"), 2.5);
  EXPECT_TRUE(std::isinf(*parseDouble("inf")));  // callers refuse what is not finite
  EXPECT_TRUE(std::isnan(*parseDouble("nan")));
  for (const char* bad : {"", " ", "1e400", "-1e400", "1 ", "1,", "1.2.3", "abc", "0x", "--1"}) {
    EXPECT_FALSE(parseDouble(bad)) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace ssch
