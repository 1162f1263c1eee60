#include "ssch/fit/nlopt_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <span>
#include <stdexcept>

#include "ssch/point_distance.hpp"

namespace ssch::fit {
namespace {

/// The problem in NLopt's variables x = ((P - centre) / scale, r / scale).
struct Scaled {
  const FitObjective& objective;
  Vec3 centre;
  double scale = 1.0;
  double volume_unit = 1.0;  ///< the start's volume
  std::size_t n = 0;
  std::vector<Vec3> points;    // P at the current x
  std::vector<Vec3> gradient;  // scratch for pointDistanceGradient
  int evaluations = 0;
  StallGuard::Run& watch;

  void unpack(const double* x) {
    for (std::size_t i = 0; i < n; ++i) {
      points[i] = centre + scale * Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    }
  }
};

double volumeFunction(unsigned dimension, const double* x, double* grad, void* data) {
  Scaled& s = *static_cast<Scaled*>(data);
  ++s.evaluations;
  s.watch.beat();
  s.unpack(x);
  const double r = std::max(x[dimension - 1], 0.0) * s.scale;
  if (grad) {
    // d/dx = d/dP * scale / volume_unit.
    const VolumeGradient g = s.objective.volumeGradient(s.points, r);
    const double factor = s.scale / s.volume_unit;
    for (std::size_t i = 0; i < s.n; ++i) {
      for (int k = 0; k < 3; ++k) grad[3 * i + k] = g.points[i][k] * factor;
    }
    grad[dimension - 1] = g.radius * factor;
  }
  return s.objective.volume(s.points, r) / s.volume_unit;
}

/// c_j = (d(p*_j, conv P) - r) / scale.
void constraintFunction(unsigned m, double* result, unsigned dimension, const double* x,
                        double* grad, void* data) {
  Scaled& s = *static_cast<Scaled*>(data);
  s.watch.beat();
  s.unpack(x);
  const std::span<const Vec3> targets = s.objective.targets();
  for (unsigned j = 0; j < m; ++j) {
    const PointDistance pd = pointDistance({s.points, 0.0}, targets[j]);
    result[j] = pd.hull_distance / s.scale - x[dimension - 1];
    if (grad) {
      double* row = grad + static_cast<std::size_t>(j) * dimension;
      std::fill(row, row + dimension, 0.0);
      // d c_j / d x = (d d_j / d P) (scale) / scale; zero inside conv P.
      pointDistanceGradient(pd, s.gradient);
      for (int k = 0; k < pd.count; ++k) {
        const std::uint32_t i = pd.index[k];
        for (int a = 0; a < 3; ++a) row[3 * i + a] = s.gradient[i][a];
      }
      row[dimension - 1] = -1.0;
    }
  }
}

nlopt::algorithm toNlopt(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::kSlsqp:
      return nlopt::LD_SLSQP;
    case NloptAlgorithm::kMma:
      return nlopt::LD_MMA;
    case NloptAlgorithm::kCobyla:
      return nlopt::LN_COBYLA;
  }
  throw std::invalid_argument("unknown NLopt algorithm");
}

}  // namespace

std::string nloptName(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::kSlsqp:
      return "nlopt-slsqp";
    case NloptAlgorithm::kMma:
      return "nlopt-mma";
    case NloptAlgorithm::kCobyla:
      return "nlopt-cobyla";
  }
  throw std::invalid_argument("unknown NLopt algorithm");
}

LocalResult optimizeNlopt(const FitObjective& objective, std::vector<Vec3> start,
                          const NloptOptions& options) {
  const std::span<const Vec3> targets = objective.targets();
  LocalResult result;
  result.points = std::move(start);
  result.radius = objective.radius(result.points);
  result.volume = objective.volume(result.points, result.radius);
  if (!(result.volume > 0.0)) {  // a flat hull at r = 0: nothing to shrink
    result.converged = true;
    return result;
  }

  const std::string name = nloptName(options.algorithm);
  StallGuard::Run watch(options.stall_guard,
                        options.watch_label.empty() ? name : options.watch_label + ": " + name);
  Scaled s{objective,
           Vec3::Zero(),
           objective.scale() > 0.0 ? objective.scale() : 1.0,
           result.volume,
           result.points.size(),
           result.points,
           std::vector<Vec3>(result.points.size()),
           0,
           watch};
  for (const Vec3& p : targets) s.centre += p;
  s.centre /= static_cast<double>(targets.size());
  const unsigned dimension = static_cast<unsigned>(3 * s.n + 1);
  std::vector<double> x(dimension);
  for (std::size_t i = 0; i < s.n; ++i) {
    for (int k = 0; k < 3; ++k) x[3 * i + k] = (result.points[i][k] - s.centre[k]) / s.scale;
  }
  x[dimension - 1] = result.radius / s.scale;

  nlopt::opt opt(toNlopt(options.algorithm), dimension);
  std::vector<double> lower(dimension, -HUGE_VAL);
  lower[dimension - 1] = 0.0;
  opt.set_lower_bounds(lower);
  opt.set_min_objective(volumeFunction, &s);
  opt.add_inequality_mconstraint(constraintFunction, &s,
                                 std::vector<double>(targets.size(), 1e-12));
  opt.set_ftol_rel(options.relative_tolerance);
  opt.set_xtol_rel(options.relative_tolerance);
  opt.set_maxeval(options.max_evaluations);
  if (options.algorithm == NloptAlgorithm::kCobyla) opt.set_initial_step(options.initial_step);
  if (options.algorithm == NloptAlgorithm::kMma) {
    opt.set_param("inner_maxeval", options.mma_inner_evaluations);
    opt.set_param("dual_maxeval", options.mma_dual_evaluations);
  }
  double value = 0.0;
  nlopt::result status = nlopt::FAILURE;
  try {
    status = opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    status = nlopt::SUCCESS;  // x holds the best point found; it is checked below
  } catch (const std::runtime_error&) {
    // NLopt's generic failure (e.g. SLSQP's "more than 3*n iterations in LSQ subproblem"): x
    // holds the last iterate, which is made feasible and compared below.
  }
  result.iterations = s.evaluations;
  result.converged = status != nlopt::MAXEVAL_REACHED && status != nlopt::FAILURE;

  s.unpack(x.data());
  const double radius = objective.radius(s.points);  // eq. 34: feasible whatever NLopt's r was
  const double volume = objective.volume(s.points, radius);
  if (volume < result.volume) {
    result.points = s.points;
    result.radius = radius;
    result.volume = volume;
  }
  return result;
}

}  // namespace ssch::fit
