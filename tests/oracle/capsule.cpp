#include "oracle/capsule.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <random>

namespace ssch::oracle {
namespace {

using Vec = Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

/// Parameter of the closest point of [a, b] to x.
double closestParameter(const Vec& x, const Vec& a, const Vec& b) {
  const Vec d = b - a;
  const double dd = d.squaredNorm();
  return dd > 0.0 ? std::clamp((x - a).dot(d) / dd, 0.0, 1.0) : 0.0;
}

/// The points' hull vertices (CGAL, exact predicates): only they constrain a convex body.
std::vector<Vec> hullVertices(const std::vector<Vec>& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> in;
  for (const Vec& p : points) in.emplace_back(p.x(), p.y(), p.z());
  std::vector<K::Point_3> out;
  CGAL::Object hull;
  CGAL::convex_hull_3(in.begin(), in.end(), hull);
  if (const auto* polyhedron = CGAL::object_cast<CGAL::Polyhedron_3<K>>(&hull)) {
    for (auto v = polyhedron->vertices_begin(); v != polyhedron->vertices_end(); ++v) {
      out.push_back(v->point());
    }
  } else {
    return points;  // flat or smaller: every point is a constraint (few enough in the tests)
  }
  // CGAL's vertex order depends on heap addresses (the run's earlier allocations), and the starts
  // below pick vertices by index: sorted, the capsule depends on the points alone.
  std::sort(out.begin(), out.end());
  std::vector<Vec> result;
  for (const K::Point_3& p : out) result.emplace_back(p.x(), p.y(), p.z());
  return result;
}

/// The problem in coordinates centred at the points' centroid and divided by their size, so
/// NLopt's tolerances are relative. x = (a, b, r).
struct Problem {
  std::vector<Vec> points;
};

double objective(unsigned, const double* x, double* grad, void*) {
  const Vec a(x[0], x[1], x[2]);
  const Vec b(x[3], x[4], x[5]);
  const double r = x[6];
  const double length = (b - a).norm();
  if (grad) {
    const Vec u = length > 0.0 ? Vec((b - a) / length) : Vec::Zero();
    for (int k = 0; k < 3; ++k) {
      grad[k] = -kPi * r * r * u[k];
      grad[3 + k] = kPi * r * r * u[k];
    }
    grad[6] = 2.0 * kPi * r * length + 4.0 * kPi * r * r;
  }
  return kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r;
}

/// g_j = |x_j - c_j|^2 - r^2 <= 0; by the envelope theorem the closest parameter t_j is held.
void constraints(unsigned m, double* result, unsigned, const double* x, double* grad, void* data) {
  const Problem& problem = *static_cast<const Problem*>(data);
  const Vec a(x[0], x[1], x[2]);
  const Vec b(x[3], x[4], x[5]);
  const double r = x[6];
  for (unsigned j = 0; j < m; ++j) {
    const Vec& p = problem.points[j];
    const double t = closestParameter(p, a, b);
    const Vec e = p - ((1.0 - t) * a + t * b);
    result[j] = e.squaredNorm() - r * r;
    if (grad) {
      double* g = grad + 7 * j;
      for (int k = 0; k < 3; ++k) {
        g[k] = -2.0 * (1.0 - t) * e[k];
        g[3 + k] = -2.0 * t * e[k];
      }
      g[6] = -2.0 * r;
    }
  }
}

Capsule feasible(const std::vector<Vec>& points, const Vec& a, const Vec& b) {
  return {a, b, largestSegmentDistance(points, a, b)};
}

}  // namespace

double Capsule::volume() const {
  return kPi * radius * radius * (b - a).norm() + 4.0 / 3.0 * kPi * radius * radius * radius;
}

double largestSegmentDistance(const std::vector<Vec>& points, const Vec& a, const Vec& b) {
  double largest = 0.0;
  for (const Vec& p : points) {
    const double t = closestParameter(p, a, b);
    largest = std::max(largest, (p - ((1.0 - t) * a + t * b)).norm());
  }
  return largest;
}

Capsule pcaCapsule(const std::vector<Vec>& points) {
  Vec centroid = Vec::Zero();
  for (const Vec& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Vec& p : points) covariance += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  const Vec axis = eigen.eigenvectors().col(2);  // largest eigenvalue last
  // Radius: the largest distance from the axis line; then the shortest segment on the line
  // whose capsule of that radius covers every point: a point at axial t and distance rho is
  // covered by an end at s if |t - s| <= sqrt(r^2 - rho^2).
  double radius = 0.0;
  for (const Vec& p : points) {
    const Vec d = p - centroid;
    radius = std::max(radius, (d - d.dot(axis) * axis).norm());
  }
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Vec& p : points) {
    const Vec d = p - centroid;
    const double t = d.dot(axis);
    const double reach = std::sqrt(std::max(radius * radius - (d - t * axis).squaredNorm(), 0.0));
    hi = std::max(hi, t - reach);
    lo = std::min(lo, t + reach);
  }
  if (lo > hi) lo = hi = 0.5 * (lo + hi);
  return feasible(points, centroid + lo * axis, centroid + hi * axis);
}

Capsule optimalCapsule(const std::vector<Vec>& input, int random_starts, std::uint64_t seed) {
  const std::vector<Vec> points = hullVertices(input);
  Vec centroid = Vec::Zero();
  for (const Vec& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  double size = 0.0;
  for (const Vec& p : points) size = std::max(size, (p - centroid).norm());
  if (!(size > 0.0)) return {centroid, centroid, 0.0};
  Problem problem;
  for (const Vec& p : points) problem.points.push_back((p - centroid) / size);

  std::vector<std::pair<Vec, Vec>> starts;
  const Capsule pca = pcaCapsule(problem.points);
  starts.push_back({pca.a, pca.b});
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Vec& p : problem.points) covariance += p * p.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  for (int axis = 0; axis < 3; ++axis) {
    for (double half : {0.1, 0.4}) {
      starts.push_back(
          {-half * eigen.eigenvectors().col(axis), half * eigen.eigenvectors().col(axis)});
    }
  }
  std::mt19937_64 engine(seed);
  for (int k = 0; k < random_starts; ++k) {
    const Vec& p = problem.points[engine() % problem.points.size()];
    const Vec& q = problem.points[engine() % problem.points.size()];
    if (p == q) continue;
    starts.push_back({0.5 * p, 0.5 * q});
  }

  Capsule best{centroid, centroid, std::numeric_limits<double>::infinity()};
  double best_volume = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : starts) {
    const Capsule start = feasible(problem.points, a, b);
    std::vector<double> x{a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), start.radius};
    nlopt::opt opt(nlopt::LD_SLSQP, 7);
    opt.set_min_objective(objective, nullptr);
    opt.add_inequality_mconstraint(constraints, &problem,
                                   std::vector<double>(problem.points.size(), 1e-12));
    opt.set_xtol_rel(1e-10);
    opt.set_ftol_rel(1e-14);
    opt.set_maxeval(3000);
    double value = 0.0;
    try {
      opt.optimize(x, value);
    } catch (const std::exception&) {
      // A roundoff-limited stop keeps the best point found in x; it is made feasible below.
    }
    const Capsule result = feasible(problem.points, Vec(x[0], x[1], x[2]), Vec(x[3], x[4], x[5]));
    for (const Capsule& c : {start, result}) {
      if (c.volume() < best_volume) {
        best_volume = c.volume();
        best = {centroid + size * c.a, centroid + size * c.b, 0.0};
      }
    }
  }
  // Back in the input's coordinates, the radius recomputed there (containment in double).
  return feasible(input, best.a, best.b);
}

}  // namespace ssch::oracle
