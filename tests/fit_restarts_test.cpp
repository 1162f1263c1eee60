// Tests of the search's blocks of restarts (fitter.hpp, kRestartBlock): a block's random picks and
// its best guesses do not depend on the total number of restarts (checked against a brute-force
// scan), and a fit with more restarts is never larger than one with a multiple of kRestartBlock
// fewer, on seeded random bodies and on the icub foot whose fit used to grow by 13 % from 1000 to
// 2000 restarts. The fit stays bit-identical for any thread count with several blocks. Baxter's
// torso reaches, by the contracted starts, the basin an independent search finds. The progress
// reports of a fit rise steadily to 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fit_support/robot_bodies.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/initial_guess.hpp"
#include "ssch/fit/radius.hpp"
#include "ssch/volume.hpp"
#include "support/cpu_seconds.hpp"
#include "support/source_dir.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using ssch::test::processCpuSeconds;
using ssch::test::Random;

std::vector<Vec3> cloud(Random& random, int count) {
  std::vector<Vec3> points;
  for (int i = 0; i < count; ++i)
    points.push_back(random.inBox(1.0).cwiseProduct(Vec3(1, 0.5, 0.3)));
  return points;
}

TEST(FitRestarts, RandomPicksDoNotDependOnTheirNumber) {
  const std::vector<std::uint32_t> short_run = randomPicks(50, 4, 1000, 7);
  const std::vector<std::uint32_t> long_run = randomPicks(50, 4, 2500, 7);
  ASSERT_EQ(long_run.size(), 2500u * 4u);
  EXPECT_TRUE(std::equal(short_run.begin(), short_run.end(), long_run.begin()));
}

// The best picks of restarts 1000 .. 1999 of 2000, against a brute-force scan of those restarts
// that computes every pick's radius (eq. 34) and volume directly.
TEST(FitRestarts, ABlocksGuessesAreTheBestOfItsRange) {
  Random random(11);
  const BodyPoints body = prepareBody(cloud(random, 40), "cloud");
  const FitObjective objective(body.hull);
  InitialGuessOptions options;
  options.points = 4;
  options.first_restart = 1000;
  options.restarts = 2000;
  options.seed = 3;
  options.keep = 3;
  options.threads = 2;
  const std::vector<InitialGuess> guesses = randomInitialGuesses(objective, options);

  const std::vector<std::uint32_t> picks =
      randomPicks(body.hull.size(), options.points, options.restarts, options.seed);
  struct Scored {
    double volume;
    std::vector<std::uint32_t> pick;
  };
  std::vector<Scored> scored;
  for (int k = options.first_restart; k < options.restarts; ++k) {
    const auto first = picks.begin() + static_cast<std::ptrdiff_t>(k) * options.points;
    std::vector<std::uint32_t> pick(first, first + options.points);
    if (std::any_of(scored.begin(), scored.end(), [&](const Scored& s) { return s.pick == pick; }))
      continue;  // the guesses are distinct picks
    std::vector<Vec3> points;
    for (const std::uint32_t i : pick) points.push_back(body.hull[i]);
    const double r = enclosingRadius(points, body.hull);
    scored.push_back({measure({points, r}).volume, pick});
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const Scored& a, const Scored& b) { return a.volume < b.volume; });
  ASSERT_EQ(guesses.size(), 3u);
  for (std::size_t g = 0; g < guesses.size(); ++g) {
    EXPECT_GE(guesses[g].restart, options.first_restart);
    EXPECT_LT(guesses[g].restart, options.restarts);
    EXPECT_NEAR(guesses[g].volume, scored[g].volume, 1e-12 * scored[g].volume) << g;
  }
}

double fittedVolume(const BodyPoints& body, int n, int restarts, int threads = 2) {
  FitOptions options;
  options.points = n;
  options.restarts = restarts;
  options.threads = threads;
  return fitBody(body, "body", options).stats.volume;
}

// The fit at 1000, 2000 and 3000 restarts never grows (the exact validation after the search
// may raise r by a rounding step: 1e-9 relative).
TEST(FitRestarts, MoreBlocksNeverGiveALargerFit) {
  Random random(23);
  for (int body = 0; body < 2; ++body) {
    const BodyPoints points = prepareBody(cloud(random, 30), "cloud");
    for (const int n : {4}) {
      const double one = fittedVolume(points, n, kRestartBlock);
      const double two = fittedVolume(points, n, 2 * kRestartBlock);
      const double three = fittedVolume(points, n, 3 * kRestartBlock);
      EXPECT_LE(two, one * (1 + 1e-9)) << "body " << body << " n " << n;
      EXPECT_LE(three, two * (1 + 1e-9)) << "body " << body << " n " << n;
    }
  }
}

/// The body of `robot`'s `link` as ssch-fit sees it; none if ../shared/robots lacks the robot.
std::optional<BodyPoints> robotLink(const std::string& robot, const std::string& link) {
  namespace fs = std::filesystem;
  const fs::path dir = fit::test::robotsDir(ssch::test::sourceDir()) / robot;
  if (!fs::exists(dir / "robot.urdf")) return std::nullopt;
  for (const fit::test::RobotBody& b : fit::test::loadRobotBodies(dir, robot)) {
    if (b.link == link) return prepareBody(b.vertices, b.link);
  }
  throw std::invalid_argument(robot + " has no " + link);
}

// Keeping the 4 best picks of all restarts made icub's l_foot at n = 8 grow from 1.171 x hull at
// 1000 restarts to 1.325 at 2000 (the pick that led to 1.171 was pushed out of the best 4).
TEST(FitRestarts, IcubFootDoesNotGrowWithMoreRestarts) {
  const std::optional<BodyPoints> body = robotLink("icub", "l_foot");
  if (!body) GTEST_SKIP() << "icub is absent";
  const double one = fittedVolume(*body, 8, kRestartBlock);
  const double two = fittedVolume(*body, 8, 2 * kRestartBlock);
  EXPECT_LE(two, one * (1 + 1e-9))
      << "vol/hull " << one / body->hull_volume << " -> " << two / body->hull_volume;
}

// Baxter's torso at n = 4: the picks of hull vertices and every other start ended at 1.577 x the
// hull; an independent search (fit_second_opinion --links baxter/torso: multistart COBYLA from
// random points in the bounding box) ends at 1.4984 from 40 of 50 starts, with all four points
// well inside the body and r = 0.208 m. The contracted starts reach that basin.
TEST(FitRestarts, BaxterTorsoReachesTheBasinOfTheSecondOpinion) {
  const std::optional<BodyPoints> body = robotLink("baxter", "torso");
  if (!body) GTEST_SKIP() << "baxter is absent";
  EXPECT_LE(fittedVolume(*body, 4, kRestartBlock) / body->hull_volume, 1.50);
}

TEST(FitRestarts, SeveralBlocksAreBitIdenticalForAnyThreadCount) {
  Random random(5);
  const BodyPoints body = prepareBody(cloud(random, 40), "cloud");
  FitOptions options;
  options.points = 5;
  options.restarts = 2 * kRestartBlock + 500;
  options.threads = 1;
  const FittedBody one = fitBody(body, "cloud", options);
  options.threads = 3;
  const FittedBody three = fitBody(body, "cloud", options);
  EXPECT_EQ(one.shape.radius(), three.shape.radius());
  EXPECT_EQ(one.shape.points(), three.shape.points());
  EXPECT_EQ(one.stats.best_start, three.stats.best_start);
  EXPECT_EQ(one.stats.slp_starts, three.stats.slp_starts);
}

// The progress bar of ssch-fit: a fit's progress never goes back, ends at 1, no stage of the
// fit runs long without reporting, and it does not leap while work is left. Before, the capsule
// search of the fewer-points start, the contracted picks' ranking and the refinement reported
// nothing: the longest silence was 30 % of this fit (the capsule search), now it is about 2 %.
// And an SLP run that converged kept only its iterations' part of its share (16 of 200, say)
// until its whole stage ended: the bar leapt by 13 % of its length at 43 % of the CPU time; the
// largest leap before the end is now 3 %. Measured in the process's CPU time on one thread,
// which a loaded machine does not stretch.
TEST(FitRestarts, ProgressRisesThroughEveryStageOfTheSearch) {
  Random random(9);
  const BodyPoints body = prepareBody(cloud(random, 400), "cloud");
  FitOptions options;
  options.points = 4;
  options.restarts = 2 * kRestartBlock;
  options.threads = 1;
  std::vector<std::pair<double, double>> reports;  // (fraction, CPU seconds)
  const double start = processCpuSeconds();
  fitBody(body, "cloud", options,
          [&](double fraction) { reports.emplace_back(fraction, processCpuSeconds() - start); });
  const double total = processCpuSeconds() - start;
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.back().first, 1.0);
  double longest_silence = reports.front().second;
  for (std::size_t k = 1; k < reports.size(); ++k) {
    EXPECT_GE(reports[k].first, reports[k - 1].first) << "report " << k;
    longest_silence = std::max(longest_silence, reports[k].second - reports[k - 1].second);
  }
  longest_silence = std::max(longest_silence, total - reports.back().second);
  // At the end a rise may be large and immediate: a block whose best repeats an earlier one's
  // needs no refinement.
  double largest_leap = 0.0;
  for (std::size_t k = 1; k < reports.size(); ++k) {
    if (reports[k].second < 0.99 * total) {
      largest_leap = std::max(largest_leap, reports[k].first - reports[k - 1].first);
    }
  }
  std::printf(
      "%zu reports in %.2f s of CPU; the longest silence %.3f s (%.1f %%); the largest "
      "leap before the end %.3f\n",
      reports.size(), total, longest_silence, 100.0 * longest_silence / total, largest_leap);
  EXPECT_LT(longest_silence, 0.1 * total);
  EXPECT_LT(largest_leap, 0.08);
}

}  // namespace
}  // namespace ssch::fit
