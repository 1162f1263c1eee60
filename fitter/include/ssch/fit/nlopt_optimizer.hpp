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
