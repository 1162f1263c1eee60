#include "ssch/ssch.hpp"

#include <gtest/gtest.h>

#include <limits>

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

TEST(Ssch, SupportPicksTheExtremePointWithLowestIndexOnTies) {
  const std::vector<Vec3> points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-2, 0, 0}};
  EXPECT_EQ(supportIndex(points, Vec3(1, 0, 0)), 1u);
  EXPECT_EQ(supportIndex(points, Vec3(-1, 0, 0)), 3u);
  EXPECT_EQ(supportIndex(points, Vec3(1, 1, 0)), 2u);
  const Ssch s(points, 0.5);
  EXPECT_TRUE(supportPoint(s.view(), Vec3(0, 2, 0)).isApprox(Vec3(1, 1.5, 0)));
  EXPECT_TRUE(supportPoint(s.view(), Vec3::Zero()).isApprox(Vec3(0, 0, 0)));
}

}  // namespace
}  // namespace ssch
