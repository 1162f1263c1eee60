#include "ssch/fit/refinement.hpp"

#include <cmath>
#include <random>

#include "ssch/fit/radius.hpp"

namespace ssch::fit {
namespace {

/// A uniform double in [-1, 1) from the generator's raw 64 bits (53 of them), so the draws do not
/// depend on the standard library's distributions.
double symmetricUnit(std::mt19937_64& engine) {
  return std::ldexp(static_cast<double>(engine() >> 11), -52) - 1.0;
}

}  // namespace

std::vector<Vec3> relocateLeastUsefulPoint(const FitObjective& objective,
                                           const std::vector<Vec3>& points) {
  if (points.size() < 2) return points;
  // The point whose removal leaves the smallest objective (eq. 34's radius for the others); ties:
  // the lowest index.
  std::size_t least = 0;
  double least_volume = 0.0;
  std::vector<Vec3> others;
  for (std::size_t i = 0; i < points.size(); ++i) {
    others.assign(points.begin(), points.end());
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(i));
    const double volume = objective.objective(others);
    if (i == 0 || volume < least_volume) {
      least = i;
      least_volume = volume;
    }
  }
  others.assign(points.begin(), points.end());
  others.erase(others.begin() + static_cast<std::ptrdiff_t>(least));
  // The target that decides the others' radius (eq. 34): the farthest; ties: the lowest index.
  const std::span<const Vec3> targets = objective.targets();
  std::size_t farthest = 0;
  double distance = -1.0;
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const double d = hullDistance(others, targets[j]);
    if (d > distance) {
      farthest = j;
      distance = d;
    }
  }
  std::vector<Vec3> moved = points;
  moved[least] = targets[farthest];
  return moved;
}

Refined refine(const FitObjective& objective, const LocalResult& best, const RefineOptions& options,
               const BatchOptimizer& optimize) {
  Refined result{best, 0, 0};
  const std::size_t n = best.points.size();
  // At n = 1 the problem is convex (r(p) = max_j |p - p*_j| is convex, the volume increasing in
  // r): its local minimum is the global one, the minimum enclosing sphere.
  if (options.rounds <= 0 || n < 2 || !(best.volume > 0.0)) return result;
  // One stream per (seed, n): the fits at different n of one body draw independently.
  std::mt19937_64 engine(options.seed * 0x9E3779B97F4A7C15ull + n);
  bool relocated = false;  // the current best has been relocated (relocation is deterministic)
  for (int round = 0; round < options.rounds; ++round) {
    std::vector<std::vector<Vec3>> starts;
    if (!relocated) {
      starts.push_back(relocateLeastUsefulPoint(objective, result.best.points));
      relocated = true;
    }
    const double half = options.initial_scale * std::ldexp(1.0, -round) * objective.scale();
    for (int k = 0; k < options.perturbations; ++k) {
      std::vector<Vec3> moved = result.best.points;
      for (Vec3& p : moved) {
        for (int axis = 0; axis < 3; ++axis) p[axis] += half * symmetricUnit(engine);
      }
      starts.push_back(std::move(moved));
    }
    if (starts.empty()) continue;
    const std::vector<LocalResult> found = optimize(starts);
    result.candidates += static_cast<int>(found.size());
    for (const LocalResult& candidate : found) {  // in start order: thread-independent
      if (candidate.volume < (1.0 - kRefineMinGain) * result.best.volume) {
        result.best = candidate;
        ++result.accepted;
        relocated = false;
      }
    }
  }
  return result;
}

}  // namespace ssch::fit
