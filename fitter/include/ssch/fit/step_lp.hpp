// The LP of one SLP iteration (slp_optimizer.hpp, step 3), solved by constraint generation.
//
// In units of the step-box size s (y = dx / s, which keeps lp_solve's absolute tolerances
// meaningful at any scale), over the 3n point coordinates y_P and the radius y_r:
//
//   minimise  c . y   subject to   sum_k g_k . y_{P, index_k} - y_r <= (r - d) / s   per row,
//             |y_P|_inf <= 1,   max(-r / s, -kRadiusReach) <= y_r <= kRadiusReach,
//
// one row per linearised constraint of eq. 33 (d + g . dP <= r + dr), the bounds on dr as
// slp_optimizer.hpp derives them.
//
// Why generation. A smooth body of many hull corners keeps thousands of targets within the
// pruning reach of the SSCH's surface, and lp_solve's LU factorisation of such a basis then
// dominates the fit: on a 45,000-corner ellipsoid at n = 4, 120 of 140 CPU seconds, in LUSOL's
// LU1FAD. Yet at most 3n + 1 rows are active at an optimal vertex. So the LP is first solved on
// the `working_rows` rows of least slack (the largest d), then the rows its solution violates
// are added, the most violated first, `rows_per_round` at a time, and it is solved again, until
// the solution satisfies every row. That solution is optimal for the full LP: the working LP is
// a relaxation of it, so its optimum is no worse, and it is feasible for the full LP.
//
// A row counts as satisfied when it is violated by at most kRowTolerance (in units of s). The
// LP only chooses the search direction: the line search that follows takes r from eq. 34 at
// every trial point, so a row off by 1e-9 s cannot make a step infeasible.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ssch/fit/fit_objective.hpp"

namespace ssch::fit {

/// A linearised constraint of eq. 33: d + sum_k gradient[k] . dP[index[k]] <= r + dr.
struct Linearised {
  double distance = 0.0;             ///< d = d(p*_j, conv P) at the current points
  std::vector<std::uint32_t> index;  ///< the points the distance depends on
  std::vector<Vec3> gradient;        ///< d d / d p_index[k]
};

struct StepLpOptions {
  /// Rows of the first LP, those of least slack. When there are no more rows than this, all of
  /// them are solved at once, in the given order.
  std::size_t working_rows = 400;
  /// Violated rows added per round, the most violated first.
  std::size_t rows_per_round = 25;
};

/// The bound on |dr| / s: sqrt 3 (slp_optimizer.hpp), with 1 % to spare.
inline const double kRadiusReach = 1.01 * std::sqrt(3.0);

/// A row violated by at most this (in units of s) counts as satisfied.
inline constexpr double kRowTolerance = 1e-9;

/// Solves the LP above for the cost `cost` (normalised here; the minimiser does not depend on a
/// positive factor), the current radius r and the step-box size s. Returns y (3n point
/// coordinates, then y_r), or nothing when lp_solve fails, gives up, or returns a non-finite y.
std::optional<std::vector<double>> solveStepLp(const VolumeGradient& cost,
                                               std::span<const Linearised> constraints, double r,
                                               double s, const StepLpOptions& options = {});

}  // namespace ssch::fit
