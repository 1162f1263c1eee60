// Tests of the fitter's cost law and the progress shares built on it (fit_cost.hpp): the law
// grows with the hull and with n, matches times the benchmark measured, and sums over n for
// --points auto; the shares split a bar in proportion; and --points auto's progress now follows
// the CPU time, where equal shares per n put the bar at 50 % after a fourteenth of the work.
#include "ssch/fit/fit_cost.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <vector>

#include "support/cpu_seconds.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using ssch::test::processCpuSeconds;
using ssch::test::Random;

TEST(FitCost, AHullOfAtMostNCornersIsNotSearched) {
  const double floor = expectedFitSeconds(4, 4);
  EXPECT_GT(floor, 0.0);
  EXPECT_EQ(expectedFitSeconds(1, 4), floor);
  EXPECT_EQ(expectedFitSeconds(0, 1), floor);
  EXPECT_EQ(expectedFitSeconds(100, 0), floor);  // no search either
  EXPECT_GT(expectedFitSeconds(5, 4), 5.0 * floor);
}

TEST(FitCost, GrowsWithTheHullAndWithN) {
  for (int n = 1; n <= kMaxPoints; ++n) {
    for (std::size_t hull = n + 1; hull < 100000; hull = hull * 3 / 2 + 1) {
      EXPECT_LT(expectedFitSeconds(hull, n), expectedFitSeconds(hull * 3 / 2 + 1, n))
          << hull << " corners, n = " << n;
      if (n < kMaxPoints && hull > static_cast<std::size_t>(n) + 1) {
        EXPECT_LT(expectedFitSeconds(hull, n), expectedFitSeconds(hull, n + 1));
      }
    }
  }
}

// CPU seconds measured by `scripts/bench-fit --threads 1 --points 1 2 3 4 5 6 7 8 --restarts
// 1000` on c1bde15 (docs/fit-benchmark.md; one thread, 1000 restarts): the largest and smallest
// hulls of the robots and the link types between. 649 of the 669 (link, n) fits with a search are
// within 2 x the law; the worst are 0.42 x and 4.2 x, icub's 16-corner shoulders at n = 3.
TEST(FitCost, MatchesTimesTheBenchmarkMeasured) {
  struct Measured {
    const char* link;
    std::size_t hull;
    int n;
    double seconds;
  };
  const Measured measured[] = {
      {"baxter head", 2562, 1, 0.463},
      {"baxter head", 2562, 4, 1.300},
      {"baxter head", 2562, 8, 2.570},
      {"baxter right_upper_elbow", 100, 1, 0.028},
      {"baxter right_upper_elbow", 100, 4, 0.262},
      {"baxter right_upper_elbow", 100, 8, 0.911},
      {"panda panda_link6", 260, 1, 0.035},
      {"panda panda_link6", 260, 4, 0.293},
      {"panda panda_link6", 260, 8, 1.334},
      {"icub neck_1", 16, 1, 0.0087},
      {"icub neck_1", 16, 4, 0.109},
      {"icub neck_1", 16, 8, 0.642},
      {"ur5 shoulder_link", 163, 1, 0.029},
      {"ur5 shoulder_link", 163, 4, 0.289},
      {"ur5 shoulder_link", 163, 8, 1.558},
      {"icub r_hand", 38, 1, 0.016},
      {"icub r_hand", 38, 4, 0.085},
      {"icub r_hand", 38, 8, 0.482},
  };
  for (const Measured& m : measured) {
    const double ratio = m.seconds / expectedFitSeconds(m.hull, m.n);
    EXPECT_GT(ratio, 0.5) << m.link << " at n = " << m.n;
    EXPECT_LT(ratio, 2.0) << m.link << " at n = " << m.n;
  }
}

TEST(FitCost, PointsAutoIsTheSumOverN) {
  FitOptions options;
  options.points_auto = true;
  double sum = 0.0;
  for (int n = 1; n <= kAutoMaxPoints; ++n) sum += expectedFitSeconds(300, n);
  EXPECT_DOUBLE_EQ(expectedFitSeconds(300, options), sum);
  options.points_auto = false;
  options.points = 3;
  EXPECT_EQ(expectedFitSeconds(300, options), expectedFitSeconds(300, 3));
}

TEST(FitCost, SharesSplitTheBarInProportion) {
  const ProgressShares shares({1.0, 3.0, 6.0});
  EXPECT_EQ(shares.at(0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(shares.at(0, 1.0), 0.1);
  EXPECT_DOUBLE_EQ(shares.at(1, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(shares.at(1, 0.5), 0.25);
  EXPECT_DOUBLE_EQ(shares.at(2, 0.5), 0.7);
  EXPECT_EQ(shares.at(2, 1.0), 1.0);
  EXPECT_EQ(shares.at(3, 0.0), 1.0);  // past the last part
  EXPECT_EQ(ProgressShares({}).at(0, 0.5), 1.0);
  EXPECT_THROW(ProgressShares({1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(ProgressShares({1.0, std::nan("")}), std::invalid_argument);
}

// With TOL = 0 the search runs n = 1..8 (a volume is never exactly that at n + 1 here), so the
// bar's whole course can be compared with the CPU time.
TEST(FitCost, PointsAutoProgressFollowsTheCpuTime) {
  Random random(21);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 120; ++i) cloud.push_back(random.inBox(1.0).cwiseProduct(Vec3(1, 0.6, 0.3)));
  const BodyPoints body = prepareBody(cloud, "cloud");
  FitOptions options;
  options.points_auto = true;
  options.points_tolerance = 0.0;
  options.threads = 1;
  std::vector<std::pair<double, double>> reports;  // (fraction, CPU seconds)
  const double start = processCpuSeconds();
  const FittedBody fit = fitBody(body, "cloud", options, [&](double fraction) {
    reports.emplace_back(fraction, processCpuSeconds() - start);
  });
  const double total = processCpuSeconds() - start;
  ASSERT_EQ(fit.stats.auto_volumes.size(), static_cast<std::size_t>(kAutoMaxPoints));
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.back().first, 1.0);
  double largest_gap = 0.0;  // between the bar and the share of the CPU time spent
  for (std::size_t k = 0; k < reports.size(); ++k) {
    if (k > 0) {
      EXPECT_GE(reports[k].first, reports[k - 1].first) << "report " << k;
    }
    largest_gap = std::max(largest_gap, std::abs(reports[k].first - reports[k].second / total));
  }
  std::printf("%zu reports in %.2f s of CPU (%zu hull corners); the largest gap %.3f\n",
              reports.size(), total, body.hull.size(), largest_gap);
  // Measured: 0.17 to 0.20, most of it inside one n (the stages of a fit have fixed shares,
  // fitter.cpp). With equal shares per n (before) it was 0.44: the bar stood at 0.5 after n = 4,
  // at 0.07 of the CPU time.
  EXPECT_LT(largest_gap, 0.3);
}

}  // namespace
}  // namespace ssch::fit
