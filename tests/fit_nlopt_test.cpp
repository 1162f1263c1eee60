// NLopt's optimizers on the fitting problem (nlopt_optimizer.hpp), the paper's numerical SLP
// derivatives and the support-grid volume (eq. 32): every variant descends from its start, ends
// feasible (r from eq. 34), goes through the exact validation in fitBody, and recovers a capsule
// whose volume is known in closed form.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "box_corners.hpp"
#include "ssch/fit/canonical_frame.hpp"
#include "ssch/fit/fitter.hpp"
#include "ssch/fit/initial_guess.hpp"
#include "ssch/fit/nlopt_optimizer.hpp"
#include "ssch/fit/validation.hpp"
#include "ssch/support_mesh.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using test::Random;

std::vector<Vec3> cloud(std::uint64_t seed) {
  Random random(seed);
  std::vector<Vec3> points;
  for (int i = 0; i < 150; ++i) {
    points.push_back(Vec3(0.3, 0.1, 0.05).cwiseProduct(random.inBox(1.0)) + Vec3(0.1, 0.2, 0.3));
  }
  return points;
}

/// A rod: points on a cylinder of radius R around the segment (0,0,0)-(L,0,0) and on the two
/// hemispheres; the optimal SSCH at n = 2 is (close to) that capsule.
std::vector<Vec3> rod(double length, double radius) {
  std::vector<Vec3> points;
  for (int i = 0; i <= 8; ++i) {
    for (int k = 0; k < 16; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 16;
      points.push_back(Vec3(length * i / 8, radius * std::cos(phi), radius * std::sin(phi)));
    }
  }
  for (int ring = 1; ring <= 4; ++ring) {
    const double theta = 0.5 * std::numbers::pi * ring / 5;
    for (int k = 0; k < 16; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 16;
      const Vec3 across(0.0, std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi));
      points.push_back(Vec3(-radius * std::sin(theta), 0, 0) + radius * across);
      points.push_back(Vec3(length + radius * std::sin(theta), 0, 0) + radius * across);
    }
  }
  points.push_back(Vec3(-radius, 0, 0));
  points.push_back(Vec3(length + radius, 0, 0));
  return points;
}

// Every algorithm descends and ends feasible. Every run also beats its stall guard
// (stall_guard.hpp), and being watched changes nothing.
TEST(FitNlopt, EveryAlgorithmDescendsAndEndsFeasible) {
  const BodyPoints body = prepareBody(cloud(3), "cloud");
  const FitObjective objective(body.hull);
  const InitialGuess start = greedyInitialGuess(objective, 4);
  std::atomic<int> stalls{0};
  StallGuard guard(0.05, [&](const std::string&, double) { ++stalls; });
  std::uint64_t runs = 0;
  for (NloptAlgorithm algorithm :
       {NloptAlgorithm::kSlsqp, NloptAlgorithm::kMma, NloptAlgorithm::kCobyla}) {
    NloptOptions options;
    options.algorithm = algorithm;
    options.max_evaluations = 300;
    const LocalResult result = optimizeNlopt(objective, start.points, options);
    EXPECT_LE(result.volume, start.volume) << nloptName(algorithm);
    EXPECT_LT(result.volume, 0.99 * start.volume) << nloptName(algorithm);  // it does move
    EXPECT_EQ(result.radius, objective.radius(result.points)) << nloptName(algorithm);
    EXPECT_GT(result.iterations, 0);
    std::printf("%s: volume / start %.4f after %d evaluations\n", nloptName(algorithm).c_str(),
                result.volume / start.volume, result.iterations);

    options.stall_guard = &guard;
    const LocalResult watched = optimizeNlopt(objective, start.points, options);
    EXPECT_EQ(guard.runsStarted(), ++runs) << nloptName(algorithm);
    EXPECT_EQ(watched.volume, result.volume) << nloptName(algorithm);
    EXPECT_EQ(watched.points, result.points) << nloptName(algorithm);
    EXPECT_EQ(watched.iterations, result.iterations) << nloptName(algorithm);
  }
  EXPECT_EQ(stalls, 0);
}

// MMA's inner iterations are capped (NloptOptions::mma_inner_evaluations). Started at the centre
// of a 1000 m cube at n = 1, which is already its minimum sphere, MMA without the cap spent all its
// evaluations in one inner loop (the constraints' rounding kept its approximation from ever being
// conservative) and took 97 to 139 s; the same run on a 1 m cube converged in 10 evaluations.
TEST(FitNlopt, MmaConvergesAtTheMinimumSphereOfABodyOfAnySize) {
  for (const double size : {1.0, 3.0, 1000.0}) {
    const std::vector<Vec3> corners = test::boxCorners(Vec3::Constant(size / 2));
    // In the fitter's frame (canonical_frame.hpp), where the centre is the origin.
    const BodyPoints body = prepareBody(canonicalPoints(canonicalFrame(corners), corners), "cube");
    const FitObjective objective(body.hull);
    const std::vector<Vec3> centre{Vec3::Zero()};
    const double sphere = objective.volume(centre, objective.radius(centre));
    NloptOptions options;
    options.algorithm = NloptAlgorithm::kMma;
    const LocalResult result = optimizeNlopt(objective, centre, options);
    std::printf("%g m cube: %d evaluations, volume / minimum sphere's %.12f\n", size,
                result.iterations, result.volume / sphere);
    EXPECT_TRUE(result.converged) << size;
    EXPECT_LT(result.iterations, 200) << size;
    EXPECT_NEAR(result.volume, sphere, 1e-9 * sphere) << size;
  }
}

TEST(FitNlopt, NamesRoundTrip) {
  for (Optimizer o :
       {Optimizer::kSlp, Optimizer::kNloptSlsqp, Optimizer::kNloptMma, Optimizer::kNloptCobyla}) {
    EXPECT_EQ(parseOptimizer(optimizerName(o)), o);
  }
  EXPECT_THROW(parseOptimizer("nlopt-bfgs"), std::invalid_argument);
}

// Every variant of the fit recovers a rod's capsule at n = 2 (within 1% of its closed-form
// volume, never above it: the points lie on it) and passes the exact validation.
TEST(FitNlopt, EveryVariantRecoversARodAndIsValidated) {
  const double length = 0.3;
  const double radius = 0.04;
  const std::vector<Vec3> points = rod(length, radius);
  const double capsule = std::numbers::pi * radius * radius * length +
                         4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const BodyPoints body = prepareBody(points, "rod");
  // tolerance: how far above the capsule the optimizer may stop (MMA and COBYLA converge
  // slowly near the end; their evaluations are capped to keep the test fast). 3e-8 for the
  // others: the search sees the hull vertices snapped to 2^-30 of the body's size
  // (canonical_frame.hpp), and the validation raises r to contain the original ones (measured:
  // about 1e-8 above the capsule).
  struct Variant {
    const char* name;
    Optimizer optimizer;
    Derivatives derivatives;
    double tolerance;
  };
  for (const Variant& v :
       {Variant{"slp analytic", Optimizer::kSlp, Derivatives::kAnalytic, 3e-8},
        Variant{"slp numeric", Optimizer::kSlp, Derivatives::kNumeric, 3e-8},
        Variant{"nlopt-slsqp", Optimizer::kNloptSlsqp, Derivatives::kAnalytic, 3e-8},
        Variant{"nlopt-mma", Optimizer::kNloptMma, Derivatives::kAnalytic, 1e-3},
        Variant{"nlopt-cobyla", Optimizer::kNloptCobyla, Derivatives::kAnalytic, 1e-3}}) {
    FitOptions options;
    options.points = 2;
    options.restarts = 50;
    options.slp_starts = 1;
    options.optimizer = v.optimizer;
    options.slp.derivatives = v.derivatives;
    options.nlopt.max_evaluations = 150;
    const FittedBody fit = fitBody(body, "rod", options);
    EXPECT_LE(fit.stats.volume, capsule * (1 + v.tolerance)) << v.name;
    EXPECT_GT(fit.stats.volume, 0.99 * capsule) << v.name;
    EXPECT_EQ(fit.stats.optimizer, optimizerName(v.optimizer));
    EXPECT_EQ(validateExact(fit.shape.points(), fit.shape.radius(), points).violations, 0u)
        << v.name;
    std::printf("%-13s volume / capsule %.6f, %.3f s\n", v.name, fit.stats.volume / capsule,
                fit.stats.seconds);
  }
}

// The paper's volume estimate (eq. 32): below the exact volume and close to it; a fit that
// minimises it still reports the exact volume and is validated.
TEST(FitSupportGrid, EstimatesTheVolumeAndFitsAreStillExact) {
  const BodyPoints body = prepareBody(cloud(5), "cloud");
  const FitObjective exact(body.hull);
  const FitObjective grid(body.hull, VolumeMode::kSupportGrid);
  const InitialGuess start = greedyInitialGuess(exact, 4);
  const double e = exact.volume(start.points, start.radius);
  const double g = grid.volume(start.points, start.radius);
  EXPECT_LT(g, e);
  EXPECT_GT(g, 0.97 * e);
  EXPECT_LT(grid.volume(start.points, 0.9 * start.radius), g);  // increasing in r

  FitOptions options;
  options.restarts = 50;
  options.volume = VolumeMode::kSupportGrid;
  const FittedBody fit = fitBody(body, "cloud", options);
  EXPECT_EQ(fit.stats.volume_mode, "support-grid");
  EXPECT_DOUBLE_EQ(fit.stats.volume, measure(fit.shape.view()).volume);
  EXPECT_EQ(validateExact(fit.shape.points(), fit.shape.radius(), body.vertices).violations, 0u);
  options.volume = VolumeMode::kExact;
  const FittedBody reference = fitBody(body, "cloud", options);
  EXPECT_LT(std::abs(fit.stats.volume / reference.stats.volume - 1.0), 0.05);
}

TEST(FitPointsAuto, ParsesTheSpec) {
  FitOptions options;
  applyPointsSpec("3", options);
  EXPECT_EQ(options.points, 3);
  EXPECT_FALSE(options.points_auto);
  applyPointsSpec("auto", options);
  EXPECT_TRUE(options.points_auto);
  EXPECT_EQ(options.points_tolerance, 0.05);
  applyPointsSpec("auto:0.1", options);
  EXPECT_EQ(options.points_tolerance, 0.1);
  for (const char* bad :
       {"0", "17", "x", "3x", "auto:", "auto:x", "auto0.1", "auto:-1", "auto:2"}) {
    EXPECT_THROW(applyPointsSpec(bad, options), std::invalid_argument) << bad;
  }
}

// A rod: one point is far worse than two, and three gain nothing, so auto picks n = 2.
TEST(FitPointsAuto, PicksTheSmallestNWithinTheTolerance) {
  const BodyPoints body = prepareBody(rod(0.3, 0.04), "rod");
  FitOptions options;
  options.restarts = 30;
  options.slp_starts = 1;
  applyPointsSpec("auto", options);
  const FittedBody fit = fitBody(body, "rod", options);
  ASSERT_EQ(fit.stats.points, 2);
  ASSERT_EQ(fit.stats.auto_volumes.size(), 3u);
  EXPECT_GT(fit.stats.auto_volumes[0], 1.05 * fit.stats.auto_volumes[1]);
  EXPECT_LE(fit.stats.auto_volumes[1], 1.05 * fit.stats.auto_volumes[2]);
  EXPECT_EQ(fit.stats.volume, fit.stats.auto_volumes[1]);
  EXPECT_TRUE(fitJson(fit.stats).contains("points_auto"));
  EXPECT_EQ(validateExact(fit.shape.points(), fit.shape.radius(), body.vertices).violations, 0u);
  // Auto reuses its fits at n = 1 and 2 as the next n's fewer-points starts: each of its fits
  // must be bit for bit the fit at that fixed n, which searches them anew.
  options.points_auto = false;
  for (std::size_t k = 0; k < fit.stats.auto_volumes.size(); ++k) {
    options.points = static_cast<int>(k + 1);
    EXPECT_EQ(fitBody(body, "rod", options).stats.volume, fit.stats.auto_volumes[k])
        << "n " << k + 1;
  }
}

}  // namespace
}  // namespace ssch::fit
