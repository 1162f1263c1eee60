// Sequential linear programming for the fitting problem (paper Sec. V-B).
//
// Variables: the 3n coordinates of P and r. Each iteration, at the current P with r = r(P)
// (eq. 34):
//  1. Linearise the cost: c = (d vol/d P, d vol/d r) (fit_objective.hpp).
//  2. Linearise every constraint of eq. 33: d_j + g_j . dP <= r + dr,
//     g_j = d d(p*_j, conv P) / d P.
//  Derivatives::kAnalytic (the default): g_j from core's analytic point-distance gradient
//  (point_distance.hpp), the cost by central differences with a tiny step (1e-6 x scale), i.e.
//  the derivatives at the point. Derivatives::kNumeric is the paper's "numerical derivatives with
//  a given step size": central differences of the cost and of every distance with the step-box
//  size s as the step, i.e. secants over the region the LP may move in.
//  3. lp_solve: minimise c . (dP, dr) subject to all of them and the step box |dP|_inf <= s,
//     by constraint generation when many rows remain (step_lp.hpp).
//  4. Brent line search along the LP's dP on t in (0, kLineSearchReach), with r following eq. 34
//     at every trial point: phi(t) = vol V(r(P + t dP); P + t dP).
//  5. The next step size is the change achieved, |t* dP|_inf (the paper's rule), doubled when the
//     line search took the whole LP step (t* >= 0.9: the box, not the model, limited the step),
//     and at least the floor. Without the doubling the box can only grow through t* > 1, and on
//     kinks of eq. 34 the line search stops at t* = 1: measured on icub l_hip_2 at n = 8, a run
//     crawled at a constant box for 150 iterations. When the line search finds no decrease at
//     all, the box shrinks tenfold instead (down to the floor).
// Stop when the last `window` accepted steps together decreased the volume by less than
// `relative_tolerance` (relative), when the LP step vanishes, when a box at the floor brings no
// decrease, or at the cap. The window matters: in curved valleys the L-infinity box makes the
// SLP zigzag with tiny but steady decreases per step, so a per-step test either stops in the
// middle of a long descent or (at 1e-9, the former rule) crawls on to the cap: on panda_hand at
// n = 8 the last 100 of 200 iterations gained 1e-4 of the volume.
//
// The LP omits constraints that provably cannot bind inside the box: |g_j . dP| <= sqrt(3) s
// (the gradient of a distance to conv P is a convex combination of unit vectors; a central
// difference of a 1-Lipschitz function has the same bound), and at the LP
// optimum r + dr >= r - sqrt(3) s, so a constraint with d_j < r - 2 sqrt(3) s is slack; dr is
// bounded to [max(-r, -sqrt(3) s), sqrt(3) s], which holds at the optimum. Constraints of
// targets inside conv P (d_j = 0, zero gradient) reduce to r + dr >= 0, a bound. A target whose
// distance an upper bound already puts below r - 2 sqrt(3) s is not measured at all
// (TargetDistances, radius.hpp): the LP is the same, row for row.
#pragma once

#include <functional>
#include <vector>

#include "ssch/fit/fit_objective.hpp"

namespace ssch::fit {

enum class Derivatives {
  kAnalytic,  ///< core's point-distance gradient; the cost's derivative (default)
  kNumeric,   ///< the paper's: central differences with the step-box size as the step
};

struct SlpOptions {
  Derivatives derivatives = Derivatives::kAnalytic;
  int max_iterations = 200;
  /// Stop when the last `window` accepted steps together decreased the volume by less than this
  /// (relative).
  double relative_tolerance = 1e-7;
  int window = 5;
  double initial_step = 0.05;  ///< first step box, as a fraction of the objective's scale
  double min_step = 1e-9;      ///< floor of the step box, as a fraction of the scale
  std::function<void(int iteration)> on_iteration;  ///< after each iteration, if set
};

/// Optimises from `start` (n points).
LocalResult optimizeSlp(const FitObjective& objective, std::vector<Vec3> start,
                        const SlpOptions& options = {});

/// How far the line search looks along the LP step (t in (0, kLineSearchReach)); beyond 1 so the
/// step size can grow again.
inline constexpr double kLineSearchReach = 2.0;

}  // namespace ssch::fit
