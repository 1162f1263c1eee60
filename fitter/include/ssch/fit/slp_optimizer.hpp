// Sequential linear programming for the fitting problem (paper Sec. V-B).
//
// Variables: the 3n coordinates of P and r. Each iteration, at the current P with r = r(P)
// (eq. 34):
//  1. Linearise the cost: c = (d vol/d P, d vol/d r), the first by central differences of the
//     exact Steiner volume, the second analytically (fit_objective.hpp).
//  2. Linearise every constraint of eq. 33 with core's analytic point-distance gradient
//     (point_distance.hpp): d_j + g_j . dP <= r + dr, g_j = d d(p*_j, conv P) / d P.
//  3. lp_solve: minimise c . (dP, dr) subject to all of them and the step box |dP|_inf <= s.
//  4. Brent line search along the LP's dP on t in (0, kLineSearchReach), with r following eq. 34
//     at every trial point: phi(t) = vol V(r(P + t dP); P + t dP).
//  5. The next step size is the change achieved, |t* dP|_inf, but at least the floor. When the
//     line search finds no decrease at all, the box shrinks tenfold instead (down to the floor).
// Stop when the relative volume decrease of two successive steps is below `relative_tolerance`,
// when the LP step vanishes, when a box at the floor brings no decrease, or at the cap.
//
// The LP omits constraints that provably cannot bind inside the box: |g_j . dP| <= sqrt(3) s
// (the gradient of a distance to conv P is a convex combination of unit vectors), and at the LP
// optimum r + dr >= r - sqrt(3) s, so a constraint with d_j < r - 2 sqrt(3) s is slack; dr is
// bounded to [max(-r, -sqrt(3) s), sqrt(3) s], which holds at the optimum. Constraints of
// targets inside conv P (d_j = 0, zero gradient) reduce to r + dr >= 0, a bound.
#pragma once

#include <functional>
#include <vector>

#include "ssch/fit/fit_objective.hpp"

namespace ssch::fit {

struct SlpOptions {
  int max_iterations = 200;
  double relative_tolerance = 1e-9;
  double initial_step = 0.05;  ///< first step box, as a fraction of the objective's scale
  double min_step = 1e-9;      ///< floor of the step box, as a fraction of the scale
  std::function<void(int iteration)> on_iteration;  ///< after each iteration, if set
};

struct SlpResult {
  std::vector<Vec3> points;
  double radius = 0.0;  ///< r(P) of eq. 34 (GJK precision; validation.hpp makes it exact)
  double volume = 0.0;
  int iterations = 0;
  int lp_failures = 0;     ///< iterations whose LP lp_solve could not solve (treated as no step)
  bool converged = false;  ///< stopped by a tolerance, not by the iteration cap
};

/// Optimises from `start` (n points).
SlpResult optimizeSlp(const FitObjective& objective, std::vector<Vec3> start,
                      const SlpOptions& options = {});

/// How far the line search looks along the LP step (t in (0, kLineSearchReach)); beyond 1 so the
/// step size can grow again.
inline constexpr double kLineSearchReach = 2.0;

}  // namespace ssch::fit
