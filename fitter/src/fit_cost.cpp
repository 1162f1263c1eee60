#include "ssch/fit/fit_cost.hpp"

#include <cmath>
#include <stdexcept>

namespace ssch::fit {
namespace {

/// The law's constants: least squares of log(CPU s) over the 669 (link, n) fits with more hull
/// corners than n in the CSV of `scripts/bench-fit --threads 1 --points 1 2 3 4 5 6 7 8
/// --restarts 1000` on c1bde15 (docs/fit-benchmark.md), the exponents on a grid of 0.05 (hull)
/// and 0.25 (n), the factor rounded. Log residuals: root mean square 0.31, 0.23 to 0.40 per n,
/// with means of -0.13 to 0.15 per n.
constexpr double kSecondsPerUnit = 0.0012;
constexpr double kHullExponent = 0.7;

/// A hull of at most n corners is not searched; it still takes a step of the bar.
constexpr double kUnsearchedSeconds = 1e-3;

}  // namespace

double expectedFitSeconds(std::size_t hull_vertices, int n) {
  if (n < 1 || hull_vertices <= static_cast<std::size_t>(n)) return kUnsearchedSeconds;
  const double points = n;
  const double picks = points * std::pow(static_cast<double>(hull_vertices), kHullExponent);
  const double local_optimizations = points * points * points;
  return kSecondsPerUnit * (picks + local_optimizations);
}

double expectedFitSeconds(std::size_t hull_vertices, const FitOptions& options) {
  if (!options.points_auto) return expectedFitSeconds(hull_vertices, options.points);
  double sum = 0.0;
  for (int n = 1; n <= kAutoMaxPoints; ++n) sum += expectedFitSeconds(hull_vertices, n);
  return sum;
}

ProgressShares::ProgressShares(const std::vector<double>& expected_seconds) : before_{0.0} {
  for (double seconds : expected_seconds) {
    if (!(seconds > 0.0))
      throw std::invalid_argument("ProgressShares: a part's seconds are not > 0");
    before_.push_back(before_.back() + seconds);
  }
}

double ProgressShares::at(std::size_t part, double fraction) const {
  if (part + 1 >= before_.size()) return 1.0;
  return (before_[part] + fraction * (before_[part + 1] - before_[part])) / before_.back();
}

}  // namespace ssch::fit
