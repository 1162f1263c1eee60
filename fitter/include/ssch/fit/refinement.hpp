// Refinement of the best local minimum (an extension of the paper, issue 4): iterated local
// search. The search of fitter.hpp ends in the best of a few local minima of
//   min_P vol V(r(P); P)   (eq. 33 with r from eq. 34);
// more random restarts end in the same minima (session 5: 20,000 restarts found what 1000 did),
// so the refinement moves away from the best minimum and runs the local optimizer again,
// keeping a result only if its volume is smaller by more than kRefineMinGain (relative). Each
// round tries, in this order:
//  1. relocation (only while the current points have not been relocated yet): the point whose
//     removal raises the objective least is moved onto the target farthest from the hull of the
//     others (where the others' eq. 34 radius is attained), i.e. a point that hardly shapes conv P
//     is spent where the radius is decided;
//  2. `perturbations` perturbations: every coordinate of every point moved by a uniform offset in
//     [-s, s], s = initial_scale x 2^-round x the objective's scale (shrinking from round to
//     round).
// Every random draw comes from one std::mt19937_64 seeded from (seed, n), its raw 64-bit output
// turned into doubles by bit arithmetic (no standard-library distribution), in a fixed order; the
// candidates of one round are optimized as one batch whose results are taken in candidate order.
// So the result depends only on the inputs' bits: bit-identical for any thread count, and, since
// the fitter passes targets in their canonical frame, independent of the body's orientation.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "ssch/fit/fit_objective.hpp"

namespace ssch::fit {

/// The smallest relative gain a candidate must bring. The volumes compared are at GJK precision
/// (radius.hpp), and the exact validation later raises r by up to half a snap step of the
/// canonical frame (canonical_frame.hpp, about 5e-10 of the size); a smaller gain could be undone
/// by that, and would be worth nothing anyway.
inline constexpr double kRefineMinGain = 1e-6;

struct RefineOptions {
  int rounds = 0;              ///< 0: no refinement
  int perturbations = 2;       ///< perturbed starts per round
  double initial_scale = 0.1;  ///< perturbation half-width in round 0, fraction of the scale
  std::uint64_t seed = 1;
};

/// Optimizes every start of a batch locally; results in start order.
using BatchOptimizer =
    std::function<std::vector<LocalResult>(const std::vector<std::vector<Vec3>>& starts)>;

struct Refined {
  LocalResult best;
  int accepted = 0;    ///< candidates that lowered the volume
  int candidates = 0;  ///< local optimizations run
};

/// Move 1 above (relocation), from `points` (n >= 2 points); `points` itself if it
/// has fewer than 2 points.
std::vector<Vec3> relocateLeastUsefulPoint(const FitObjective& objective,
                                           const std::vector<Vec3>& points);

/// Refines `best` (a local minimum at n = best.points.size() points; at n = 1, where the local
/// minimum is global, it is returned as it is): the result is `best` itself
/// (accepted == 0) or has a volume below (1 - kRefineMinGain) x best.volume.
Refined refine(const FitObjective& objective, const LocalResult& best, const RefineOptions& options,
               const BatchOptimizer& optimize);

}  // namespace ssch::fit
