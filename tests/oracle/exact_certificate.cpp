// Certified containment and distance checks (see exact_certificate.hpp). Nothing here uses ssch's
// own code.
//
// Interval arithmetic: CGAL::Interval_nt<false> needs the FPU rounding mode set towards +infinity
// while it computes, which CGAL::Protect_FPU_rounding<true> does for a scope (and restores on
// exit). Plain double code (the approximations, the witness search) runs outside such scopes, in
// the default round-to-nearest mode. Every interval encloses the exact value of the expression it
// stands for, so a comparison decided on interval bounds is decided for the exact numbers.
#include "oracle/exact_certificate.hpp"

#include <CGAL/FPU.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>

#include <Eigen/QR>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "oracle/exact_distance.hpp"

namespace ssch::oracle {
namespace {

using I = CGAL::Interval_nt<false>;
using Q = CGAL::Gmpq;
using Guard = CGAL::Protect_FPU_rounding<true>;

std::array<I, 3> enclosure(const PointEnclosure& p) {
  return {I(p.lower.x(), p.upper.x()), I(p.lower.y(), p.upper.y()), I(p.lower.z(), p.upper.z())};
}

/// Interval test of |X - c| <= r_out - r_in for c = sum w_k H_k / sum w_k. Caller holds a Guard.
bool filterCheck(const PointEnclosure& x, std::span<const Eigen::Vector3d> hull,
                 std::span<const std::uint32_t> index, std::span<const double> weight, double r_out,
                 double r_in) {
  I sum(0.0);
  std::array<I, 3> c = {I(0.0), I(0.0), I(0.0)};
  for (std::size_t k = 0; k < index.size(); ++k) {
    const double w = std::max(weight[k], 0.0);
    if (w == 0.0) continue;
    sum += I(w);
    for (int j = 0; j < 3; ++j) c[j] += I(w) * I(hull[index[k]][j]);
  }
  if (!(sum.inf() > 0.0)) return false;
  const std::array<I, 3> xi = enclosure(x);
  I d2(0.0);
  for (int j = 0; j < 3; ++j) d2 += CGAL::square(xi[j] - c[j] / sum);
  const I budget = I(r_out) - I(r_in);
  if (budget.inf() < 0.0) return false;
  return d2.sup() <= CGAL::square(budget).inf();
}

std::array<Q, 3> exactImage(const MappedPoints& points, std::size_t i) {
  const Eigen::Vector3d& p = points.sources()[i];
  std::array<Q, 3> x = {Q(p.x()), Q(p.y()), Q(p.z())};
  for (const AffineMap& m : points.maps()) {
    std::array<Q, 3> y;
    for (int r = 0; r < 3; ++r) {
      y[r] = Q(m.translation[r]);
      for (int c = 0; c < 3; ++c) y[r] += Q(m.linear(r, c)) * x[c];
    }
    x = y;
  }
  return x;
}

/// Exact test of |X - c| <= r_out - r_in: sum_j (S X_j - C_j)^2 <= (b S)^2 with S = sum w_k,
/// C = sum w_k H_k, b = r_out - r_in >= 0.
bool exactCheck(const MappedPoints& points, std::size_t i, std::span<const Eigen::Vector3d> hull,
                std::span<const std::uint32_t> index, std::span<const double> weight, double r_out,
                double r_in) {
  const std::array<Q, 3> x = exactImage(points, i);
  Q sum(0);
  std::array<Q, 3> c = {Q(0), Q(0), Q(0)};
  for (std::size_t k = 0; k < index.size(); ++k) {
    const double w = std::max(weight[k], 0.0);
    if (w == 0.0) continue;
    const Q wq(w);
    sum += wq;
    for (int j = 0; j < 3; ++j) c[j] += wq * Q(hull[index[k]][j]);
  }
  if (!(sum > Q(0))) return false;
  const Q budget = Q(r_out) - Q(r_in);
  if (budget < Q(0)) return false;
  Q d2(0);
  for (int j = 0; j < 3; ++j) {
    const Q e = sum * x[j] - c[j];
    d2 += e * e;
  }
  return d2 <= budget * budget * sum * sum;
}

double approxDistance(const PointEnclosure& x, std::span<const Eigen::Vector3d> hull,
                      std::span<const std::uint32_t> index, std::span<const double> weight) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double sum = 0.0;
  for (std::size_t k = 0; k < index.size(); ++k) {
    const double w = std::max(weight[k], 0.0);
    c += w * hull[index[k]];
    sum += w;
  }
  if (!(sum > 0.0)) return std::numeric_limits<double>::infinity();
  return (x.approx - c / sum).norm();
}

}  // namespace

MappedPoints::MappedPoints(std::vector<Eigen::Vector3d> sources) : sources_(std::move(sources)) {
  points_.reserve(sources_.size());
  for (const Eigen::Vector3d& p : sources_) {
    if (!p.allFinite()) throw std::invalid_argument("ssch::oracle: non-finite source point");
    points_.push_back({p, p, p, 0.0});
  }
}

void MappedPoints::apply(const AffineMap& map) {
  if (!map.linear.allFinite() || !map.translation.allFinite()) {
    throw std::invalid_argument("ssch::oracle: non-finite map");
  }
  maps_.push_back(map);
  for (PointEnclosure& p : points_) p.approx = map.linear * p.approx + map.translation;
  const Guard guard;
  for (PointEnclosure& p : points_) {
    const std::array<I, 3> x = enclosure(p);
    I error2(0.0);
    for (int r = 0; r < 3; ++r) {
      I y(map.translation[r]);
      for (int c = 0; c < 3; ++c) y += I(map.linear(r, c)) * x[c];
      p.lower[r] = y.inf();
      p.upper[r] = y.sup();
      // |approx - X| <= max(approx - lower, upper - approx) per coordinate.
      const double e =
          std::max((I(p.approx[r]) - I(y.inf())).sup(), (I(y.sup()) - I(p.approx[r])).sup());
      error2 += CGAL::square(I(std::max(e, 0.0)));
    }
    p.error = CGAL::sqrt(error2).sup();
  }
}

std::vector<double> simplexSearchWeights(std::span<const Eigen::Vector3d> hull,
                                         const Eigen::Vector3d& x,
                                         std::span<const std::uint32_t> seed, int nearest) {
  using L = long double;
  using V = Eigen::Matrix<L, 3, 1>;
  using Edges = Eigen::Matrix<L, 3, Eigen::Dynamic, 0, 3, 3>;
  const std::size_t n = hull.size();
  const V target = x.cast<L>();
  std::vector<std::vector<std::uint32_t>> groups;
  std::vector<std::uint32_t> own;
  for (const std::uint32_t k : seed) {
    if (k < n && std::find(own.begin(), own.end(), k) == own.end() && own.size() < 4) {
      own.push_back(k);
    }
  }
  groups.push_back(own);
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(k);
  const std::size_t keep = std::min(n, static_cast<std::size_t>(std::max(nearest, 0)));
  std::partial_sort(order.begin(), order.begin() + keep, order.end(),
                    [&](std::uint32_t i, std::uint32_t j) {
                      return (hull[i].cast<L>() - target).squaredNorm() <
                             (hull[j].cast<L>() - target).squaredNorm();
                    });
  order.resize(keep);
  groups.push_back(order);

  L best = std::numeric_limits<L>::infinity();
  std::vector<double> result(n, 0.0);
  for (const std::vector<std::uint32_t>& group : groups) {
    const unsigned count = static_cast<unsigned>(group.size());
    for (unsigned mask = 1; mask < (1u << count); ++mask) {
      std::vector<std::uint32_t> subset;
      for (unsigned b = 0; b < count; ++b) {
        if (mask & (1u << b)) subset.push_back(group[b]);
      }
      if (subset.size() > 4) continue;
      const V q0 = hull[subset[0]].cast<L>();
      const int m = static_cast<int>(subset.size()) - 1;
      std::vector<L> w(subset.size(), 0.0L);
      w[0] = 1.0L;
      if (m > 0) {
        Edges e(3, m);
        for (int c = 0; c < m; ++c) e.col(c) = hull[subset[c + 1]].cast<L>() - q0;
        const Eigen::Matrix<L, Eigen::Dynamic, 1, 0, 3, 1> lambda =
            e.colPivHouseholderQr().solve(V(target - q0));
        bool valid = lambda.allFinite();
        for (int c = 0; c < m && valid; ++c) {
          if (lambda[c] < -1e-9L) valid = false;
          w[c + 1] = std::max(lambda[c], 0.0L);
          w[0] -= w[c + 1];
        }
        if (!valid || w[0] < -1e-9L) continue;
        w[0] = std::max(w[0], 0.0L);
      }
      L sum = 0.0L;
      V c = V::Zero();
      for (std::size_t k = 0; k < subset.size(); ++k) {
        sum += w[k];
        c += w[k] * hull[subset[k]].cast<L>();
      }
      if (!(sum > 0.0L)) continue;
      const L d2 = (c / sum - target).squaredNorm();
      if (d2 < best) {
        best = d2;
        std::fill(result.begin(), result.end(), 0.0);
        for (std::size_t k = 0; k < subset.size(); ++k) {
          result[subset[k]] = static_cast<double>(w[k] / sum);
        }
      }
    }
  }
  return result;
}

ContainmentCertificate certifyContainment(const MappedPoints& points, std::size_t i,
                                          std::span<const Eigen::Vector3d> hull, double r_out,
                                          double r_in, std::span<const std::uint32_t> index,
                                          std::span<const double> weight) {
  if (index.size() != weight.size()) throw std::invalid_argument("ssch::oracle: index/weight");
  for (const std::uint32_t k : index) {
    if (k >= hull.size()) throw std::invalid_argument("ssch::oracle: candidate index");
  }
  ContainmentCertificate result;
  result.budget = r_out - r_in;
  const PointEnclosure& x = points.point(i);
  result.distance = approxDistance(x, hull, index, weight);
  // A witness (hull corners and weights) proves containment by the interval filter or, when that
  // is inconclusive, exactly.
  const auto proves = [&](std::span<const std::uint32_t> corners, std::span<const double> weights,
                          CertificateStage by_filter, CertificateStage by_exact) {
    bool filtered = false;
    {
      const Guard guard;
      filtered = filterCheck(x, hull, corners, weights, r_out, r_in);
    }
    if (filtered) {
      result.stage = by_filter;
      return true;
    }
    if (exactCheck(points, i, hull, corners, weights, r_out, r_in)) {
      result.stage = by_exact;
      return true;
    }
    return false;
  };
  if (proves(index, weight, CertificateStage::kFilter, CertificateStage::kExact)) return result;
  // Second, independent witness: the long double simplex search.
  const std::vector<double> witness = simplexSearchWeights(hull, x.approx, index, 8);
  std::vector<std::uint32_t> all(hull.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<std::uint32_t>(k);
  result.distance = std::min(result.distance, approxDistance(x, hull, all, witness));
  if (proves(all, witness, CertificateStage::kWitnessFilter, CertificateStage::kWitnessExact)) {
    return result;
  }
  // Last resort: the exact distance of the double approximation x, plus |x - X| <= error:
  // d(X, conv H) <= d(x, conv H) + error <= r_out - r_in.
  const HullDistance d =
      exactHullDistanceDetail(std::vector<Eigen::Vector3d>(hull.begin(), hull.end()), {x.approx});
  result.distance = std::min(result.distance, d.nearest);
  if (d.compareSum({r_out, -r_in, -x.error}) >= 0) result.stage = CertificateStage::kExactDistance;
  return result;
}

DistanceCertificate certifyDistanceBound(std::span<const PointEnclosure> a,
                                         std::span<const PointEnclosure> b, double bound, double ra,
                                         double rb, const Eigen::Vector3d& direction) {
  if (a.empty() || b.empty()) throw std::invalid_argument("ssch::oracle: empty point set");
  DistanceCertificate result;
  if (!(bound > 0.0)) {  // bound <= 0 <= max(0, ...)
    result.proven = !std::isnan(bound);
    return result;
  }
  if (direction.allFinite() && direction.squaredNorm() > 0.0) {
    const Guard guard;
    const std::array<I, 3> v = {I(direction.x()), I(direction.y()), I(direction.z())};
    const auto dot = [&](const PointEnclosure& p) {
      const std::array<I, 3> x = enclosure(p);
      return v[0] * x[0] + v[1] * x[1] + v[2] * x[2];
    };
    double max_a = -std::numeric_limits<double>::infinity();
    double min_b = std::numeric_limits<double>::infinity();
    for (const PointEnclosure& p : a) max_a = std::max(max_a, dot(p).sup());
    for (const PointEnclosure& p : b) min_b = std::min(min_b, dot(p).inf());
    const I gap = I(min_b) - I(max_a);
    if (gap.inf() > 0.0) {
      // Every point of conv A has v.x <= max_a and of conv B v.y >= min_b, so
      // |y - x| >= v.(y - x) / |v| >= (min_b - max_a) / |v|.
      const I norm = CGAL::sqrt(CGAL::square(v[0]) + CGAL::square(v[1]) + CGAL::square(v[2]));
      const I lower = I(gap.inf()) / norm;
      const I need = I(bound) + I(ra) + I(rb);
      if (need.sup() <= lower.inf()) {
        result.proven = true;
        return result;
      }
    }
  }
  result.used_exact = true;
  std::vector<Eigen::Vector3d> pa;
  std::vector<Eigen::Vector3d> pb;
  double ea = 0.0;
  double eb = 0.0;
  for (const PointEnclosure& p : a) {
    pa.push_back(p.approx);
    ea = std::max(ea, p.error);
  }
  for (const PointEnclosure& p : b) {
    pb.push_back(p.approx);
    eb = std::max(eb, p.error);
  }
  // d(exact) >= d(approx) - ea - eb, so bound + ra + rb + ea + eb <= d(approx) suffices.
  const HullDistance d = exactHullDistanceDetail(pa, pb);
  result.proven = d.compareSum({bound, ra, rb, ea, eb}) <= 0;
  return result;
}

std::string describeContainmentCase(const MappedPoints& points, std::size_t i,
                                    std::span<const Eigen::Vector3d> hull, double r_out,
                                    double r_in) {
  std::string text;
  char buffer[256];
  const auto vec = [&](const char* name, const Eigen::Vector3d& v) {
    std::snprintf(buffer, sizeof buffer, "%s = (%.17g, %.17g, %.17g)\n", name, v.x(), v.y(), v.z());
    text += buffer;
  };
  vec("source", points.sources()[i]);
  for (const AffineMap& m : points.maps()) {
    text += "map linear rows:\n";
    for (int r = 0; r < 3; ++r) vec("  ", m.linear.row(r).transpose());
    vec("  translation", m.translation);
  }
  vec("image (double)", points.point(i).approx);
  std::snprintf(buffer, sizeof buffer, "r_out = %.17g, r_in = %.17g, hull (%zu points):\n", r_out,
                r_in, hull.size());
  text += buffer;
  for (const Eigen::Vector3d& h : hull) vec("  ", h);
  return text;
}

}  // namespace ssch::oracle
