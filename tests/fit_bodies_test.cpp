// Tests of fitting many bodies at once (fit_bodies.hpp): every result is bit for bit the fit of
// its body alone on one thread, for 1, 2, 3 and 8 threads (more than the 7 bodies); the
// progress rises to 1 and counts every body; a body that fails stops the run with its error.
#include "ssch/fit/fit_bodies.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_random.hpp"

namespace ssch::fit {
namespace {

using ssch::test::Random;

/// Bodies of 5 to 400 points, flattened in different ways, so that their fits take different
/// times and end in a different order from the one they start in.
std::vector<BodyPoints> someBodies(int count) {
  Random random(31);
  std::vector<BodyPoints> bodies;
  for (int b = 0; b < count; ++b) {
    std::vector<Vec3> points;
    const int size = b % 3 == 0 ? 5 : random.integer(20, 400);
    const Vec3 axes(1.0, random.uniform(0.2, 1.0), random.uniform(0.1, 1.0));
    for (int i = 0; i < size; ++i) points.push_back(random.inBox(1.0).cwiseProduct(axes));
    bodies.push_back(prepareBody(points, "body " + std::to_string(b)));
  }
  return bodies;
}

std::vector<BodyToFit> toFit(const std::vector<BodyPoints>& bodies) {
  std::vector<BodyToFit> out(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    out[b].points = &bodies[b];
    out[b].source = "body " + std::to_string(b);
    out[b].options.restarts = 60;
    out[b].options.points = 2 + static_cast<int>(b % 3);
    out[b].options.refine_rounds = 1;
  }
  return out;
}

TEST(FitBodies, EveryResultIsItsBodysFitAloneForAnyThreads) {
  const std::vector<BodyPoints> bodies = someBodies(7);
  const std::vector<BodyToFit> to_fit = toFit(bodies);
  std::vector<FittedBody> alone;
  for (const BodyToFit& body : to_fit) {
    FitOptions options = body.options;
    options.threads = 1;
    alone.push_back(fitBody(*body.points, body.source, options));
  }
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::pair<double, std::size_t>> reports;
    const std::vector<FittedBody> all =
        fitBodies(to_fit, threads,
                  [&](double fraction, std::size_t done) { reports.emplace_back(fraction, done); });
    ASSERT_EQ(all.size(), alone.size());
    for (std::size_t b = 0; b < all.size(); ++b) {
      EXPECT_EQ(all[b].shape.points(), alone[b].shape.points()) << threads << " threads, " << b;
      EXPECT_EQ(all[b].shape.radius(), alone[b].shape.radius()) << threads << " threads, " << b;
      EXPECT_EQ(all[b].stats.volume, alone[b].stats.volume) << threads << " threads, " << b;
      EXPECT_EQ(all[b].stats.source, to_fit[b].source);
    }
    ASSERT_FALSE(reports.empty());
    for (std::size_t k = 1; k < reports.size(); ++k) {
      EXPECT_GE(reports[k].first, reports[k - 1].first) << threads << " threads, report " << k;
      EXPECT_GE(reports[k].second, reports[k - 1].second) << threads << " threads, report " << k;
    }
    EXPECT_EQ(reports.back().first, 1.0) << threads << " threads";
    EXPECT_EQ(reports.back().second, bodies.size()) << threads << " threads";
  }
}

TEST(FitBodies, AFailingBodyStopsTheRunWithItsError) {
  const std::vector<BodyPoints> bodies = someBodies(6);
  std::vector<BodyToFit> to_fit = toFit(bodies);
  to_fit[2].options.points = 0;  // fitBody refuses it
  for (int threads : {1, 2}) {
    EXPECT_THROW(fitBodies(to_fit, threads), std::invalid_argument) << threads << " threads";
  }
}

TEST(FitBodies, NoBodiesIsNoWork) {
  int reports = 0;
  EXPECT_TRUE(fitBodies({}, 2, [&](double, std::size_t) { ++reports; }).empty());
  EXPECT_EQ(reports, 0);
}

}  // namespace
}  // namespace ssch::fit
