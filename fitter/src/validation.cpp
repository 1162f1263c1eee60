#include "ssch/fit/validation.hpp"

#include <CGAL/FPU.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ssch/point_distance.hpp"

namespace ssch::fit {
namespace {

using Q = CGAL::Gmpq;
using Interval = CGAL::Interval_nt<false>;  // needs the rounding mode set by Protect_FPU_rounding

struct QVec {
  Q x, y, z;
};

QVec exact(const Vec3& p) {
  return {Q(p.x()), Q(p.y()), Q(p.z())};
}
QVec operator-(const QVec& a, const QVec& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
QVec operator+(const QVec& a, const QVec& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
QVec operator*(const Q& s, const QVec& a) {
  return {s * a.x, s * a.y, s * a.z};
}
Q dot(const QVec& a, const QVec& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/// GJK's closest-point representation of one vertex: up to four indices with weights.
struct Simplex {
  int count = 0;
  std::array<std::uint32_t, 4> index{};
  std::array<double, 4> weight{};
};

/// Step 1 (call with the rounding mode protected): true if the weighted point certifies x.
bool certifiedInside(std::span<const Vec3> points, double radius, const Vec3& x,
                     const Simplex& simplex) {
  Interval sum(0.0);
  Interval q[3] = {Interval(0.0), Interval(0.0), Interval(0.0)};
  for (int k = 0; k < simplex.count; ++k) {
    const double w = std::max(simplex.weight[k], 0.0);
    if (w == 0.0) continue;
    sum += w;
    for (int a = 0; a < 3; ++a) q[a] -= Interval(w) * points[simplex.index[k]][a];
  }
  if (!(sum.inf() > 0.0)) return false;
  for (int a = 0; a < 3; ++a) q[a] += sum * x[a];
  const Interval r(radius);
  const Interval slack = CGAL::square(q[0]) + CGAL::square(q[1]) + CGAL::square(q[2]) -
                         CGAL::square(r) * CGAL::square(sum);
  return slack.sup() <= 0.0;
}

/// Projection of x onto the affine hull of the subset, with its barycentric weights, or nothing
/// if the subset is affinely dependent or a weight is negative.
std::optional<QVec> projectionWithNonnegativeWeights(const std::vector<QVec>& p,
                                                     const std::vector<std::uint32_t>& subset,
                                                     const QVec& x) {
  const QVec& a0 = p[subset[0]];
  const int k = static_cast<int>(subset.size()) - 1;
  if (k == 0) return a0;
  std::array<QVec, 3> e;
  for (int i = 0; i < k; ++i) e[i] = p[subset[i + 1]] - a0;
  const QVec y = x - a0;
  // Gram system G mu = b, solved by Gaussian elimination (exact).
  std::array<std::array<Q, 4>, 3> m;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) m[i][j] = dot(e[i], e[j]);
    m[i][k] = dot(e[i], y);
  }
  for (int col = 0; col < k; ++col) {
    int pivot = col;
    while (pivot < k && CGAL::is_zero(m[pivot][col])) ++pivot;
    if (pivot == k) return std::nullopt;  // affinely dependent
    std::swap(m[col], m[pivot]);
    for (int row = 0; row < k; ++row) {
      if (row == col || CGAL::is_zero(m[row][col])) continue;
      const Q f = m[row][col] / m[col][col];
      for (int j = col; j <= k; ++j) m[row][j] -= f * m[col][j];
    }
  }
  Q rest(1);
  QVec c = a0;
  for (int i = 0; i < k; ++i) {
    const Q mu = m[i][k] / m[i][i];
    if (CGAL::is_negative(mu)) return std::nullopt;
    rest -= mu;
    c = c + mu * e[i];
  }
  if (CGAL::is_negative(rest)) return std::nullopt;
  return c;
}

/// c is the closest point of conv P to x iff (x - c) . (p - c) <= 0 for every p.
bool isClosest(const std::vector<QVec>& p, const QVec& x, const QVec& c) {
  const QVec out = x - c;
  return std::all_of(p.begin(), p.end(),
                     [&](const QVec& q) { return !CGAL::is_positive(dot(out, q - c)); });
}

/// Step 2: d(x, conv P)^2 exactly.
Q exactSquaredDistance(const std::vector<QVec>& p, const QVec& x, const Simplex& simplex) {
  std::vector<std::uint32_t> subset(simplex.index.begin(), simplex.index.begin() + simplex.count);
  if (!subset.empty()) {
    if (const auto c = projectionWithNonnegativeWeights(p, subset, x); c && isClosest(p, x, *c)) {
      const QVec d = x - *c;
      return dot(d, d);
    }
  }
  // Every subset of at most four points (indices increasing).
  std::optional<Q> best;
  const auto n = static_cast<std::uint32_t>(p.size());
  std::vector<std::uint32_t> s;
  auto visit = [&](auto&& self, std::uint32_t from) -> void {
    if (!s.empty()) {
      if (const auto c = projectionWithNonnegativeWeights(p, s, x)) {
        const QVec d = x - *c;
        const Q d2 = dot(d, d);
        if (!best || d2 < *best) best = d2;
      }
    }
    if (s.size() == 4) return;
    for (std::uint32_t i = from; i < n; ++i) {
      s.push_back(i);
      self(self, i + 1);
      s.pop_back();
    }
  };
  visit(visit, 0);
  if (!best) throw std::logic_error("validateExact: no face projection found");
  return *best;
}

Simplex gjkSimplex(std::span<const Vec3> points, const Vec3& x) {
  const PointDistance pd = pointDistance({points, 0.0}, x);
  Simplex s;
  s.count = pd.count;
  s.index = pd.index;
  s.weight = pd.weight;
  return s;
}

/// The smallest double rho >= 0 with rho^2 >= d2 (d2 >= 0).
double smallestRadiusFor(const Q& d2) {
  auto enough = [&](double value) { return !(Q(value) * Q(value) < d2); };
  const double guess = std::sqrt(CGAL::to_double(d2));
  if (enough(guess) && (guess == 0.0 || !enough(std::nextafter(guess, 0.0)))) return guess;
  // The guess is off by more than an ulp only when d2 is outside the double range: 1e-300 m
  // coordinates give d2 ~ 1e-600, which rounds to 0, and stepping up an ulp at a time from 0
  // would take ~1e23 steps. So search the bit patterns, which non-negative doubles order like
  // their values: an upper bound by doubling, then bisection, about 64 exact tests.
  double upper = std::max(guess, std::numeric_limits<double>::denorm_min());
  while (!enough(upper)) upper *= 2.0;  // d2 is bounded by the 1e9 m coordinates: no overflow
  auto lower_bits = std::uint64_t{0};   // rho = 0, not enough: d2 > 0 here
  auto upper_bits = std::bit_cast<std::uint64_t>(upper);
  while (upper_bits - lower_bits > 1) {
    const std::uint64_t middle = lower_bits + (upper_bits - lower_bits) / 2;
    (enough(std::bit_cast<double>(middle)) ? upper_bits : lower_bits) = middle;
  }
  return std::bit_cast<double>(upper_bits);
}

}  // namespace

ValidationResult validateExact(std::span<const Vec3> points, double radius,
                               std::span<const Vec3> vertices) {
  if (points.empty() || !(radius >= 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument("validateExact: need points and a finite radius >= 0");
  }
  ValidationResult result;
  result.vertices = vertices.size();
  result.radius = radius;

  // GJK in the default rounding mode first, then the interval certificates with the mode
  // protected, then the exact decisions for what is left.
  std::vector<Simplex> simplex(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) simplex[v] = gjkSimplex(points, vertices[v]);
  std::vector<std::size_t> undecided;
  {
    CGAL::Protect_FPU_rounding<true> protect;
    for (std::size_t v = 0; v < vertices.size(); ++v) {
      if (!certifiedInside(points, radius, vertices[v], simplex[v])) undecided.push_back(v);
    }
  }
  result.exact_decisions = undecided.size();
  if (undecided.empty()) return result;

  std::vector<QVec> p;
  p.reserve(points.size());
  for (const Vec3& q : points) p.push_back(exact(q));
  const Q r2 = Q(radius) * Q(radius);
  std::optional<Q> worst;
  for (const std::size_t v : undecided) {
    const Q d2 = exactSquaredDistance(p, exact(vertices[v]), simplex[v]);
    if (d2 > r2) {
      ++result.violations;
      if (!worst || d2 > *worst) worst = d2;
    }
  }
  if (worst) {
    result.radius = std::max(radius, smallestRadiusFor(*worst));
    result.max_excess = result.radius - radius;
  }
  return result;
}

bool containsExactly(std::span<const Vec3> points, double radius, const Vec3& x) {
  std::vector<QVec> p;
  for (const Vec3& q : points) p.push_back(exact(q));
  return !(exactSquaredDistance(p, exact(x), gjkSimplex(points, x)) > Q(radius) * Q(radius));
}

}  // namespace ssch::fit
