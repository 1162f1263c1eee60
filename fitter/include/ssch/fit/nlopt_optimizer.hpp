// NLopt's constrained optimizers on the fitting problem (fit_objective.hpp), for comparison with
// the SLP (issue 4, DESIGN.md "--optimizer"). Unlike the SLP's line search, r is a variable here:
//
//   minimise vol V(r; P) over (P, r)   subject to   d(p*_j, conv P) - r <= 0 for every j (eq. 33)
//
// with the gradients the SLP uses: the volume's by central differences (fit_objective.hpp), the
// constraints' from core's pointDistanceGradient (point_distance.hpp); COBYLA uses none.
// Variables are scaled to the objective's length scale around the targets' centroid, and the
// volume is divided by its value at the start, so NLopt's tolerances are relative. NLopt may stop
// slightly infeasible (within its constraint tolerance), so the result's radius is r(P) of eq. 34
// at the final points, not the variable r; validation.hpp then makes it exact.
#pragma once

#include <string>
#include <vector>

#include "ssch/fit/fit_objective.hpp"
#include "ssch/fit/stall_guard.hpp"

namespace ssch::fit {

enum class NloptAlgorithm {
  kSlsqp,   ///< NLOPT_LD_SLSQP: sequential quadratic programming (Kraft)
  kMma,     ///< NLOPT_LD_MMA: method of moving asymptotes (Svanberg)
  kCobyla,  ///< NLOPT_LN_COBYLA: linear approximations, derivative-free (Powell)
};

struct NloptOptions {
  NloptAlgorithm algorithm = NloptAlgorithm::kSlsqp;
  int max_evaluations = 2000;        ///< of the objective
  double relative_tolerance = 1e-9;  ///< on the volume (NLopt's ftol_rel) and on x (xtol_rel)
  double initial_step = 0.05;        ///< COBYLA's first step, as a fraction of the scale
  /// MMA's inner iterations at one point: it raises its penalty until its approximation is
  /// conservative, i.e. not below the function's value at the trial point (NLopt's
  /// "inner_maxeval", unlimited by default). A constraint's rounding error does not shrink with
  /// the step, so where the problem is flat to rounding that may never happen: at the centre of
  /// a 1000 m cube (its minimum sphere's, where the fitter starts n = 1 and n = 2), MMA spent all
  /// 2000 evaluations there, about 100 s (fit_nlopt_test). NLopt's manual suggests 5 or 10 for
  /// such inaccuracies; on the cube 5 ends higher at some sizes, 10 and 20 do not.
  int mma_inner_evaluations = 20;
  /// Evaluations of the nested optimizer that solves MMA's dual problem at every evaluation
  /// (NLopt's "dual_maxeval", 100000 by default, to a relative tolerance of 1e-14 that it rarely
  /// meets here): that dual solve was 95 % of MMA's time. 100 and 30 end higher and are not much
  /// faster, as MMA then takes more evaluations. With both caps, ssch-fit on the 1000 m cube takes
  /// 0.3 s of CPU instead of 186 s, and on panda's link3, hand and finger (n = 4, 100 restarts)
  /// 33 s instead of 260 s, at the same volumes to 6 digits.
  int mma_dual_evaluations = 1000;
  /// Watches each run, which beats at every evaluation (COBYLA can loop forever without one,
  /// stall_guard.hpp); null: not watched.
  StallGuard* stall_guard = nullptr;
  /// What the guard's report calls a run: this, ": " and the algorithm's name (nloptName), or
  /// the name alone if empty. ssch-fit puts the body here, as several bodies run at once.
  std::string watch_label;
};

/// "nlopt-slsqp", "nlopt-mma", "nlopt-cobyla".
std::string nloptName(NloptAlgorithm algorithm);

/// Optimises from `start` (n points) with r starting at r(start).
LocalResult optimizeNlopt(const FitObjective& objective, std::vector<Vec3> start,
                          const NloptOptions& options = {});

}  // namespace ssch::fit
