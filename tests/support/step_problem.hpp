// A step LP (step_lp.hpp) as an SLP iteration builds it on a smooth body of many hull corners,
// where most targets stay within the pruning reach: targets on an ellipsoid, linearised by core's
// point-distance gradient at random generating points inside it. For step_lp_test and
// step_lp_bench.
#pragma once

#include <algorithm>
#include <vector>

#include "ssch/fit/fit_objective.hpp"
#include "ssch/fit/step_lp.hpp"
#include "ssch/point_distance.hpp"
#include "test_random.hpp"

namespace ssch::test {

struct StepProblem {
  fit::VolumeGradient cost;
  std::vector<fit::Linearised> rows;
  double r = 0.0;
  double s = 0.0;
};

/// `corners` targets on the ellipsoid with semi-axes (0.1, 0.05, 0.2) m, n generating points
/// inside it, r from eq. 34, step box s, and the rows of every target within the SLP's pruning
/// reach (slp_optimizer.hpp).
inline StepProblem stepProblem(Random& random, int corners, int n, double s) {
  std::vector<Vec3> targets;
  for (int j = 0; j < corners; ++j) {
    targets.push_back(random.onSphere().cwiseProduct(Vec3(0.1, 0.05, 0.2)));
  }
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) {
    points.push_back(0.8 * random.onSphere().cwiseProduct(Vec3(0.1, 0.05, 0.2)));
  }
  std::vector<PointDistance> distances;
  StepProblem problem;
  for (const Vec3& x : targets) {
    distances.push_back(pointDistance({points, 0.0}, x));
    problem.r = std::max(problem.r, distances.back().hull_distance);
  }
  problem.s = s;
  problem.cost = fit::FitObjective(targets).volumeGradient(points, problem.r);
  std::vector<Vec3> gradient(points.size());
  for (const PointDistance& pd : distances) {
    if (!(pd.hull_distance > 0.0) || problem.r - pd.hull_distance > 2.0 * fit::kRadiusReach * s) {
      continue;
    }
    pointDistanceGradient(pd, gradient);
    fit::Linearised row;
    row.distance = pd.hull_distance;
    for (int k = 0; k < pd.count; ++k) {
      row.index.push_back(pd.index[k]);
      row.gradient.push_back(gradient[pd.index[k]]);
    }
    problem.rows.push_back(row);
  }
  return problem;
}

}  // namespace ssch::test
