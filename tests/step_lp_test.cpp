// Tests of the SLP's step LP (step_lp.hpp): its optimum is the exact optimum of the LP (CGAL's
// exact LP solver), solved by constraint generation it reaches the optimum of the LP solved with
// every row at once, and its solution satisfies every row. The problems are those of
// tests/support/step_problem.hpp: a smooth body of many hull corners.
#include "ssch/fit/step_lp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "oracle/exact_linear_program.hpp"
#include "support/step_problem.hpp"
#include "test_random.hpp"

namespace ssch::fit {
namespace {

using test::Random;
using test::StepProblem;
using test::stepProblem;

double objective(const StepProblem& problem, const std::vector<double>& y) {
  double value = problem.cost.radius * y.back();
  for (std::size_t i = 0; i < problem.cost.points.size(); ++i) {
    value += problem.cost.points[i].dot(Vec3(y[3 * i], y[3 * i + 1], y[3 * i + 2]));
  }
  return value;
}

/// The largest violation of a row or a bound by y, in units of s.
double largestViolation(const StepProblem& problem, const std::vector<double>& y) {
  double worst = 0.0;
  for (const Linearised& row : problem.rows) {
    double value = -y.back();
    for (std::size_t k = 0; k < row.index.size(); ++k) {
      const std::size_t first = 3 * row.index[k];
      value += row.gradient[k].dot(Vec3(y[first], y[first + 1], y[first + 2]));
    }
    worst = std::max(worst, value - (problem.r - row.distance) / problem.s);
  }
  for (std::size_t c = 0; c + 1 < y.size(); ++c) worst = std::max(worst, std::abs(y[c]) - 1.0);
  worst = std::max(worst, y.back() - kRadiusReach);
  worst = std::max(worst, std::max(-problem.r / problem.s, -kRadiusReach) - y.back());
  return worst;
}

/// The largest value the objective can take in the step box: the scale of its rounding.
double objectiveSize(const StepProblem& problem) {
  double sum = problem.cost.radius * kRadiusReach;
  for (const Vec3& g : problem.cost.points) sum += g.lpNorm<1>();
  return sum;
}

/// The whole LP that solveStepLp solves (step_lp.hpp), as the oracle takes it.
oracle::LinearProgram wholeLp(const StepProblem& problem) {
  const std::size_t columns = 3 * problem.cost.points.size() + 1;
  oracle::LinearProgram lp;
  for (const Vec3& g : problem.cost.points) lp.cost.insert(lp.cost.end(), {g.x(), g.y(), g.z()});
  lp.cost.push_back(problem.cost.radius);
  for (const Linearised& row : problem.rows) {
    std::vector<double> dense(columns, 0.0);
    for (std::size_t k = 0; k < row.index.size(); ++k) {
      for (int axis = 0; axis < 3; ++axis) dense[3 * row.index[k] + axis] = row.gradient[k][axis];
    }
    dense.back() = -1.0;
    lp.rows.push_back(std::move(dense));
    lp.bounds.push_back((problem.r - row.distance) / problem.s);
  }
  lp.lower.assign(columns, -1.0);
  lp.upper.assign(columns, 1.0);
  lp.lower.back() = std::max(-problem.r / problem.s, -kRadiusReach);
  lp.upper.back() = kRadiusReach;
  return lp;
}

TEST(StepLp, TheOptimumIsTheExactOne) {
  Random random(20261218);
  int large = 0;  // problems with more rows than the default working set
  for (int instance = 0; instance < 16; ++instance) {
    const int n = instance % 2 == 0 ? 4 : 8;
    const double s = (instance % 4 < 2 ? 0.002 : 0.02) * 0.45;  // the scale is about 0.45 m
    const StepProblem problem = stepProblem(random, 8000, n, s);
    large += problem.rows.size() > StepLpOptions{}.working_rows ? 1 : 0;
    const std::optional<double> exact = oracle::exactMinimum(wholeLp(problem));
    ASSERT_TRUE(exact) << "instance " << instance;
    const auto y = solveStepLp(problem.cost, problem.rows, problem.r, problem.s);
    ASSERT_TRUE(y) << "instance " << instance;
    EXPECT_LE(largestViolation(problem, *y), 1e-8) << "instance " << instance;
    // Measured: within 1.7e-13 of the objective's size; lp_solve's own tolerances allow more.
    EXPECT_NEAR(objective(problem, *y), *exact, 1e-10 * objectiveSize(problem))
        << "instance " << instance << " (" << problem.rows.size() << " rows)";
  }
  EXPECT_GE(large, 4);  // the generation's rounds are checked too
}

TEST(StepLp, GenerationReachesTheOptimumOfTheWholeLp) {
  Random random(20261217);
  const StepLpOptions whole{std::numeric_limits<std::size_t>::max(), 1};
  // The default working set; a small one that needs many rounds; one row at a time.
  const StepLpOptions generated[] = {StepLpOptions{}, StepLpOptions{40, 10}, StepLpOptions{8, 1}};
  int large = 0;  // problems with more rows than the default working set
  for (int instance = 0; instance < 24; ++instance) {
    const int n = instance % 2 == 0 ? 4 : 8;
    const double s = (instance % 3 == 0 ? 0.002 : 0.02) * 0.45;  // the scale is about 0.45 m
    const StepProblem problem = stepProblem(random, 8000, n, s);
    large += problem.rows.size() > StepLpOptions{}.working_rows ? 1 : 0;
    const auto reference = solveStepLp(problem.cost, problem.rows, problem.r, problem.s, whole);
    ASSERT_TRUE(reference) << "instance " << instance;
    const double best = objective(problem, *reference);
    const double size = objectiveSize(problem);
    for (const StepLpOptions& options : generated) {
      const auto y = solveStepLp(problem.cost, problem.rows, problem.r, problem.s, options);
      ASSERT_TRUE(y) << "instance " << instance << ", working rows " << options.working_rows;
      EXPECT_LE(largestViolation(problem, *y), 1e-8)
          << "instance " << instance << " (" << problem.rows.size() << " rows), working rows "
          << options.working_rows;
      // Equal optima, relative to the largest value the objective can take in the box.
      EXPECT_NEAR(objective(problem, *y), best, 1e-9 * size)
          << "instance " << instance << " (" << problem.rows.size() << " rows), working rows "
          << options.working_rows;
    }
  }
  EXPECT_GE(large, 12);  // the generation is exercised at the default too
}

TEST(StepLp, FewRowsAreOneLp) {
  Random random(7);
  const StepProblem problem = stepProblem(random, 200, 4, 0.01);
  ASSERT_LE(problem.rows.size(), StepLpOptions{}.working_rows);
  const auto y = solveStepLp(problem.cost, problem.rows, problem.r, problem.s);
  const auto whole = solveStepLp(problem.cost, problem.rows, problem.r, problem.s,
                                 {std::numeric_limits<std::size_t>::max(), 1});
  ASSERT_TRUE(y && whole);
  EXPECT_EQ(*y, *whole);  // bit for bit: the same rows in the same order
}

TEST(StepLp, AZeroOrNonFiniteCostIsNoStep) {
  Random random(3);
  StepProblem problem = stepProblem(random, 200, 4, 0.01);
  for (Vec3& g : problem.cost.points) g.setZero();
  problem.cost.radius = 0.0;
  EXPECT_FALSE(solveStepLp(problem.cost, problem.rows, problem.r, problem.s));
  problem.cost.radius = 1.0;
  problem.cost.points[2].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(solveStepLp(problem.cost, problem.rows, problem.r, problem.s));
}

}  // namespace
}  // namespace ssch::fit
