#include "ssch/ssch.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "test_random.hpp"

namespace ssch {
namespace {

TEST(Ssch, ValidatesUntrustedData) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Ssch({}, 0.1, "b"), InputError);
  EXPECT_THROW(Ssch({Vec3::Zero()}, -1e-9, "b"), InputError);
  EXPECT_THROW(Ssch({Vec3::Zero()}, nan, "b"), InputError);
  EXPECT_THROW(Ssch({Vec3::Zero()}, inf, "b"), InputError);
  EXPECT_THROW(Ssch({Vec3(0, nan, 0)}, 0.0, "b"), InputError);
  EXPECT_THROW(Ssch({Vec3::Zero(), Vec3(inf, 0, 0)}, 0.0, "b"), InputError);
  EXPECT_NO_THROW(Ssch({Vec3::Zero()}, 0.0, "b"));
}

TEST(Ssch, ErrorNamesTheContextAndTheProblem) {
  try {
    Ssch({Vec3(1, 2, std::numeric_limits<double>::quiet_NaN())}, 0.0, "model.json: /bodies/3");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "model.json: /bodies/3: point 0 has a non-finite coordinate");
  }
}

// what() is a C string: a NUL quoted from hostile input would end the message there.
TEST(InputErrorTest, ANulByteInTheMessageIsShownNotTheEnd) {
  EXPECT_STREQ(InputError(std::string("f.csv: 'a\0b\0'", 13)).what(), "f.csv: 'a\\x00b\\x00'");
  EXPECT_STREQ(InputError("plain").what(), "plain");
}

TEST(Ssch, SupportPicksTheExtremePointWithLowestIndexOnTies) {
  const std::vector<Vec3> points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-2, 0, 0}};
  EXPECT_EQ(supportIndex(points, Vec3(1, 0, 0)), 1u);
  EXPECT_EQ(supportIndex(points, Vec3(-1, 0, 0)), 3u);
  EXPECT_EQ(supportIndex(points, Vec3(1, 1, 0)), 2u);
  const Ssch s(points, 0.5);
  EXPECT_TRUE(supportPoint(s.view(), Vec3(0, 2, 0)).isApprox(Vec3(1, 1.5, 0)));
  EXPECT_TRUE(supportPoint(s.view(), Vec3::Zero()).isApprox(Vec3(0, 0, 0)));
}

TEST(Ssch, SupportIndexEqualsASingleScanIncludingTies) {
  test::Random random(17);
  for (int trial = 0; trial < 5000; ++trial) {
    std::vector<Vec3> points;
    const int n = random.integer(1, 40);
    for (int i = 0; i < n; ++i) {
      // Coarse coordinates make exact ties frequent.
      points.emplace_back(random.integer(-2, 2), random.integer(-2, 2), random.integer(-2, 2));
    }
    const Vec3 direction(random.integer(-1, 1), random.integer(-1, 1), random.integer(-1, 1));
    std::size_t expected = 0;
    for (std::size_t i = 1; i < points.size(); ++i) {
      if (points[i].dot(direction) > points[expected].dot(direction)) expected = i;
    }
    ASSERT_EQ(supportIndex(points, direction), expected) << "trial " << trial;
  }
}

}  // namespace
}  // namespace ssch
