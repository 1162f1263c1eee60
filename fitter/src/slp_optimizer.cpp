#include "ssch/fit/slp_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ssch/fit/line_search.hpp"
#include "ssch/fit/radius.hpp"
#include "ssch/fit/step_lp.hpp"
#include "ssch/point_distance.hpp"

namespace ssch::fit {
namespace {

/// A line search minimum at t >= kFullStep took the whole LP step: the box limited it.
constexpr double kFullStep = 0.9;

/// Step 2 with the paper's numerical derivatives: central differences of the distances of the
/// targets `constrained` with step h, one coordinate of P at a time.
void numericConstraintGradients(std::span<const Vec3> points, std::span<const Vec3> targets,
                                const std::vector<std::uint32_t>& constrained, double h,
                                std::span<Linearised> constraints) {
  std::vector<Vec3> moved(points.begin(), points.end());
  for (Linearised& a : constraints) {
    a.index.resize(points.size());
    a.gradient.assign(points.size(), Vec3::Zero());
    for (std::size_t i = 0; i < points.size(); ++i) a.index[i] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double plus = points[i][k] + h;
      const double minus = points[i][k] - h;
      for (std::size_t c = 0; c < constrained.size(); ++c) {
        const Vec3& x = targets[constrained[c]];
        moved[i][k] = plus;
        const double up = hullDistance(moved, x);
        moved[i][k] = minus;
        const double down = hullDistance(moved, x);
        constraints[c].gradient[i][k] = (up - down) / (plus - minus);
      }
      moved[i][k] = points[i][k];
    }
  }
}

}  // namespace

LocalResult optimizeSlp(const FitObjective& objective, std::vector<Vec3> start,
                        const SlpOptions& options) {
  const std::span<const Vec3> targets = objective.targets();
  const std::size_t n = start.size();
  const double scale = objective.scale() > 0.0 ? objective.scale() : 1.0;
  const double floor = options.min_step * scale;

  LocalResult result;
  result.points = std::move(start);
  // The constraint distances: measured where they can bind (the rows of step 2) or decide r(P).
  TargetDistances distances(targets);
  // r(P) of eq. 34 and the volume at the current points; `threshold` as in update: a lower bound
  // on r(P) makes it measure few targets.
  auto evaluate = [&](double threshold) {
    result.radius = distances.update(result.points, threshold);
    result.volume = objective.volume(result.points, result.radius);
  };
  evaluate(0.0);

  std::vector<Vec3> gradient(n);
  std::vector<Linearised> constraints;
  std::vector<std::uint32_t> constrained;  // the target of each constraint
  std::vector<Vec3> direction(n);
  std::vector<Vec3> trial(n);
  double step = std::max(options.initial_step * scale, floor);
  std::vector<double> accepted{result.volume};  // the volume after each accepted step
  while (result.iterations < options.max_iterations) {
    const double r = result.radius;
    const double volume = result.volume;
    if (!(volume > 0.0)) {  // a flat hull at r = 0: nothing to shrink
      result.converged = true;
      break;
    }
    ++result.iterations;

    // Steps 1-2: linearise the cost and every constraint that can bind inside the box.
    const bool numeric = options.derivatives == Derivatives::kNumeric;
    const VolumeGradient cost = numeric ? objective.volumeGradient(result.points, r, step)
                                        : objective.volumeGradient(result.points, r);
    // Rows [0, rows) of `constraints` are this step's; the others keep their vectors' capacity, so
    // a step allocates nothing per row (on the ellipsoid, thousands of rows each took two mallocs).
    std::size_t rows = 0;
    constrained.clear();
    const double reach = 2.0 * kRadiusReach * step;
    distances.update(result.points, r - reach);  // the same P: measures what may now bind
    const std::span<const PointDistance> pd = distances.distances();
    for (std::size_t j = 0; j < targets.size(); ++j) {
      // A target not measured is below r - reach.
      if (!distances.measured(j)) continue;
      const double distance = pd[j].hull_distance;
      if (!(distance > 0.0) || r - distance > reach) continue;
      if (rows == constraints.size()) constraints.emplace_back();
      Linearised& a = constraints[rows++];
      a.distance = distance;
      a.index.clear();
      a.gradient.clear();
      if (!numeric) {
        pointDistanceGradient(pd[j], gradient);
        for (int k = 0; k < pd[j].count; ++k) {
          a.index.push_back(pd[j].index[k]);
          a.gradient.push_back(gradient[pd[j].index[k]]);
        }
      }
      constrained.push_back(static_cast<std::uint32_t>(j));
    }
    const std::span<Linearised> step_rows(constraints.data(), rows);
    if (numeric) numericConstraintGradients(result.points, targets, constrained, step, step_rows);

    // Step 3: the LP step.
    const std::optional<std::vector<double>> y = solveStepLp(cost, step_rows, r, step);
    double achieved = 0.0;
    bool grow = false;  // the line search took (about) the whole LP step
    if (!y) {
      ++result.lp_failures;
    } else {
      double largest = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        direction[i] = step * Vec3((*y)[3 * i], (*y)[3 * i + 1], (*y)[3 * i + 2]);
        largest = std::max(largest, direction[i].cwiseAbs().maxCoeff());
      }
      if (!(largest > 1e-12 * step)) {
        result.converged = true;  // the current points are optimal for the linearisation
        break;
      }
      // Step 4: Brent along the direction, r from eq. 34 at every trial point.
      const RadiusNear radius_near(result.points, targets, pd);
      auto phi = [&](double t) {
        for (std::size_t i = 0; i < n; ++i) trial[i] = result.points[i] + t * direction[i];
        return objective.volume(trial, radius_near(trial));
      };
      BrentOptions brent;
      brent.relative_tolerance = 1e-4;
      brent.absolute_tolerance = 1e-6;
      brent.max_evaluations = 40;
      const BrentResult best = brentMinimize(phi, 0.0, kLineSearchReach, 1.0, brent);
      if (best.value < volume) {
        const std::vector<Vec3> previous = result.points;
        for (std::size_t i = 0; i < n; ++i) result.points[i] += best.x * direction[i];
        // The line search's r at these points; measured again here, exactly.
        evaluate(radius_near(result.points));
        if (result.volume < volume) {
          achieved = best.x * largest;
          grow = best.x >= kFullStep;
        } else {  // the pruned radius of the line search was a rounding error too optimistic
          result.points = previous;
          evaluate(r);
        }
      }
    }

    if (options.on_iteration) options.on_iteration(result.iterations);

    // Step 5: the next step size, and the stopping rules.
    if (achieved > 0.0) {
      step = std::max(grow ? 2.0 * achieved : achieved, floor);
    } else if (step <= floor) {
      result.converged = true;  // not even the smallest step decreases the volume
      break;
    } else {
      step = std::max(0.1 * step, floor);  // no decrease found: retry in a smaller box
      continue;
    }
    accepted.push_back(result.volume);
    if (accepted.size() > static_cast<std::size_t>(options.window)) {
      const double before = accepted[accepted.size() - 1 - options.window];
      if ((before - result.volume) / before < options.relative_tolerance) {
        result.converged = true;
        break;
      }
    }
  }
  return result;
}

}  // namespace ssch::fit
