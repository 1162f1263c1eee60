// Exact hull distances (see exact_distance.hpp). Nothing here uses ssch's own code.
//
// Arithmetic. All exact work is in CGAL::Gmpzf: an arbitrary-precision integer times a power of
// two. Every double converts exactly, and sums, differences and products are exact, so no
// division is ever needed below (weights are kept as numerator / common denominator).
//
// Method: solve in doubles, finish and certify in exact arithmetic.
//  1. A plain GJK in doubles on the Minkowski difference A - B (written here, independently of
//     ssch) gives an approximate closest simplex: up to four index pairs (i, j), vertex
//     a_i - b_j.
//  2. Exact GJK, started from that simplex. Each step computes, exactly, the point v of the
//     simplex's hull closest to the origin: the orthogonal projection of the origin onto the
//     affine hull of a vertex subset, by Cramer's rule on the Gram system (weights = D_k / D,
//     D > 0); if the projection onto the whole simplex has nonnegative weights it is the answer,
//     else every affinely independent subset is tried and the closest projection with
//     nonnegative weights is taken (the closest point lies in the relative interior of some face,
//     where it equals that face's projection; every other candidate lies in the hull, so it is no
//     closer). Then the exact support point w = argmin over a - b of v.(a - b) is found. If
//     v.w >= v.v, v is certified optimal and the step ends; else w joins the face of v and the
//     step repeats. In exact arithmetic |v| strictly decreases, so this terminates; started from
//     the double solution it usually certifies at once.
//  3. The certificate makes the result exact whatever the double phase did: v = sum w_k (a_ik -
//     b_jk) with w_k >= 0, sum w_k = 1, so v is in conv(A - B) = conv A - conv B and
//     d <= |v|; and every x in A - B has v.x >= v.v, so every x in conv(A - B) does, so
//     |x| |v| >= v.v and d >= |v|. (v = 0 needs only the first half.) So d^2 = v.v exactly.
//  4. Fallback, should exact GJK not finish in kMaxExactSteps (not seen in validation): CGAL's
//     exact QP solver (CGAL::solve_quadratic_program over Gmpzf, Bland pricing so it cannot
//     cycle) on the distance QP, certified the same way. (CGAL::Polytope_distance_d is not used:
//     with its fixed Dantzig pricing it looped forever on some inputs, e.g. with repeated points
//     or on overlapping boxes of 19 + 6 points, and its "fast exact" variant with double pricing
//     returned non-optimal results on nearly collinear input, caught by its own is_valid().)
//
// Rounding. From the exact d^2 = num / den a double guess c = sqrt(num / den) is formed from the
// mantissa/exponent split of num and den (no overflow for any exponent), then corrected exactly:
// with m- and m+ the midpoints between c and its neighbouring doubles (dyadic rationals one bit
// longer than a double, formed in Gmpzf), c is the correctly rounded sqrt iff
// m-^2 den <= num <= m+^2 den, decided exactly; c is stepped to its neighbour until that holds.
// So `nearest` is d rounded to nearest, |nearest - d| <= 0.5 ulp(d) (correct rounding; tighter
// than the 1 ulp the header promises), and `down` / `up` are the adjacent doubles with
// down <= d <= up, found from the exact sign of c^2 - d^2.
//
// Cost (Release, one core): about 20 us per call for 16 + 16 random points, 45 us for 32 + 32,
// 5 us for 1 + 1 (CGAL::Polytope_distance_d with exact pricing: 0.9 ms for 16 + 16; the QP
// fallback: about 2 ms). Checked in development against the QP fallback on 22,000 random pairs of
// all the families of gjk_exact_test (equal exact squared distances, no fallback needed) and
// against Polytope_distance_d on those of its cases that terminate.
#include "oracle/exact_distance.hpp"
#include "oracle/exact_points.hpp"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

namespace ssch::oracle {

using ET = CGAL::Gmpzf;

namespace {

using Points = std::vector<Eigen::Vector3d>;
using ExactVec = std::array<ET, 3>;

constexpr int kMaxDoubleSteps = 128;
constexpr int kMaxExactSteps = 256;

void checkInput(const Points& points, const char* name) {
  if (points.empty()) {
    throw std::invalid_argument(std::string("ssch::oracle: empty point set ") + name);
  }
  for (const Eigen::Vector3d& p : points) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
      throw std::invalid_argument(std::string("ssch::oracle: non-finite point in ") + name);
    }
  }
}

int sign(const ET& x) {
  if (x < ET(0)) {
    return -1;
  }
  return x > ET(0) ? 1 : 0;
}

ET dot(const ExactVec& u, const ExactVec& v) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

ExactVec exact(const Eigen::Vector3d& p) {
  return {ET(p.x()), ET(p.y()), ET(p.z())};
}

/// num / den as a double (den != 0), without overflow in the intermediate steps.
double approximateQuotient(const ET& num, const ET& den) {
  const std::pair<double, long> n = num.to_double_exp();
  const std::pair<double, long> d = den.to_double_exp();
  return std::ldexp(n.first / d.first, static_cast<int>(n.second - d.second));
}

// ------------------------------------------------------------------------------------------------
// Closest point of the hull of up to four vertices to the origin, generic over the number type:
// T = double for the approximate phase, T = ET for the exact one. Weights are w_k = num_k / den.

template <class T>
struct Projection {
  bool valid = false;             // affinely independent and all weights >= 0
  int count = 0;                  // vertices used
  std::array<int, 4> vertex{};    // indices into the simplex
  std::array<T, 4> weight_num{};  // weight k = weight_num[k] / den
  T den = T(1);                   // > 0
  std::array<T, 3> point_num{};   // v = point_num / den
};

template <class T>
T dot3(const std::array<T, 3>& u, const std::array<T, 3>& v) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

template <class T>
std::array<T, 3> sub3(const std::array<T, 3>& u, const std::array<T, 3>& v) {
  return {u[0] - v[0], u[1] - v[1], u[2] - v[2]};
}

template <class T>
T det2(const T& a, const T& b, const T& c, const T& d) {
  return a * d - b * c;
}

template <class T>
T det3(const std::array<std::array<T, 3>, 3>& m) {
  return m[0][0] * det2(m[1][1], m[1][2], m[2][1], m[2][2]) -
         m[0][1] * det2(m[1][0], m[1][2], m[2][0], m[2][2]) +
         m[0][2] * det2(m[1][0], m[1][1], m[2][0], m[2][1]);
}

/// Projection of the origin onto the affine hull of the vertices `subset` (count 1-4) of `w`.
/// For doubles, `tiny_det` rejects nearly dependent subsets; for ET it is exact zero.
template <class T>
Projection<T> project(const std::array<std::array<T, 3>, 4>& w, const int* subset, int count,
                      const T& tiny_det) {
  Projection<T> p;
  p.count = count;
  for (int k = 0; k < count; ++k) p.vertex[static_cast<std::size_t>(k)] = subset[k];
  const std::array<T, 3>& d0 = w[static_cast<std::size_t>(subset[0])];
  const int m = count - 1;
  std::array<std::array<T, 3>, 3> e{};
  for (int k = 0; k < m; ++k) {
    e[static_cast<std::size_t>(k)] = sub3(w[static_cast<std::size_t>(subset[k + 1])], d0);
  }
  // Gram system G mu = -r, G_kl = e_k . e_l, r_k = e_k . d0; weights w_0 = 1 - sum mu, w_k = mu_k.
  std::array<std::array<T, 3>, 3> g{};
  std::array<T, 3> r{};
  for (int k = 0; k < m; ++k) {
    for (int l = 0; l < m; ++l) {
      g[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)] =
          dot3(e[static_cast<std::size_t>(k)], e[static_cast<std::size_t>(l)]);
    }
    r[static_cast<std::size_t>(k)] = -dot3(e[static_cast<std::size_t>(k)], d0);
  }
  std::array<T, 4> num{};
  T den = T(1);
  if (m == 0) {
    num[0] = T(1);
  } else if (m == 1) {
    den = g[0][0];
    num[1] = r[0];
  } else if (m == 2) {
    den = det2(g[0][0], g[0][1], g[1][0], g[1][1]);
    num[1] = det2(r[0], g[0][1], r[1], g[1][1]);
    num[2] = det2(g[0][0], r[0], g[1][0], r[1]);
  } else {
    den = det3(g);
    for (int k = 0; k < 3; ++k) {
      std::array<std::array<T, 3>, 3> gk = g;
      for (int row = 0; row < 3; ++row) {
        gk[static_cast<std::size_t>(row)][static_cast<std::size_t>(k)] =
            r[static_cast<std::size_t>(row)];
      }
      num[static_cast<std::size_t>(k + 1)] = det3(gk);
    }
  }
  if (!(den > tiny_det)) {
    return p;  // affinely dependent (or nearly so, for doubles)
  }
  T rest = den;
  for (int k = 1; k <= m; ++k) rest = rest - num[static_cast<std::size_t>(k)];
  num[0] = rest;
  for (int k = 0; k <= m; ++k) {
    if (num[static_cast<std::size_t>(k)] < T(0)) return p;
  }
  p.valid = true;
  p.den = den;
  p.weight_num = num;
  p.point_num = {T(0), T(0), T(0)};
  for (int k = 0; k <= m; ++k) {
    const std::array<T, 3>& v = w[static_cast<std::size_t>(subset[k])];
    for (int c = 0; c < 3; ++c) {
      p.point_num[static_cast<std::size_t>(c)] =
          p.point_num[static_cast<std::size_t>(c)] +
          num[static_cast<std::size_t>(k)] * v[static_cast<std::size_t>(c)];
    }
  }
  return p;
}

/// |v|^2 of a projection as a comparable pair (numerator, denominator^2).
template <class T>
bool closer(const Projection<T>& a, const Projection<T>& b) {
  // |a.point_num|^2 / a.den^2 < |b.point_num|^2 / b.den^2
  return dot3(a.point_num, a.point_num) * (b.den * b.den) <
         dot3(b.point_num, b.point_num) * (a.den * a.den);
}

/// Closest point of conv(w[0..size)) to the origin: the whole simplex's projection if its weights
/// are nonnegative, else the closest valid projection over all subsets.
template <class T>
Projection<T> closestPoint(const std::array<std::array<T, 3>, 4>& w, int size, const T& tiny_det) {
  const std::array<int, 4> all = {0, 1, 2, 3};
  Projection<T> best = project(w, all.data(), size, tiny_det);
  if (best.valid) {
    return best;
  }
  for (int mask = (1 << size) - 2; mask >= 1; --mask) {
    std::array<int, 4> subset{};
    int count = 0;
    for (int k = 0; k < size; ++k) {
      if (mask & (1 << k)) subset[static_cast<std::size_t>(count++)] = k;
    }
    const Projection<T> p = project(w, subset.data(), count, tiny_det);
    if (p.valid && (!best.valid || closer(p, best))) best = p;
  }
  return best;  // a single vertex is always valid, so best is valid
}

// ------------------------------------------------------------------------------------------------
// The two phases.

struct Simplex {
  int size = 0;
  std::array<int, 4> ia{};
  std::array<int, 4> ib{};
};

void reduce(Simplex& s, const std::array<int, 4>& vertex, int count) {
  Simplex r;
  for (int k = 0; k < count; ++k) {
    r.ia[static_cast<std::size_t>(k)] =
        s.ia[static_cast<std::size_t>(vertex[static_cast<std::size_t>(k)])];
    r.ib[static_cast<std::size_t>(k)] =
        s.ib[static_cast<std::size_t>(vertex[static_cast<std::size_t>(k)])];
  }
  r.size = count;
  s = r;
}

bool contains(const Simplex& s, int i, int j) {
  for (int k = 0; k < s.size; ++k) {
    if (s.ia[static_cast<std::size_t>(k)] == i && s.ib[static_cast<std::size_t>(k)] == j) {
      return true;
    }
  }
  return false;
}

/// Approximate GJK in doubles; returns its final simplex (a starting guess only).
Simplex approximateSimplex(const Points& a, const Points& b) {
  Simplex s;
  s.size = 1;
  double scale2 = 0.0;
  for (const auto& p : a) scale2 = std::max(scale2, p.squaredNorm());
  for (const auto& p : b) scale2 = std::max(scale2, p.squaredNorm());
  const double tiny_det = 0.0;
  for (int step = 0; step < kMaxDoubleSteps; ++step) {
    std::array<std::array<double, 3>, 4> w{};
    for (int k = 0; k < s.size; ++k) {
      const Eigen::Vector3d d = a[static_cast<std::size_t>(s.ia[static_cast<std::size_t>(k)])] -
                                b[static_cast<std::size_t>(s.ib[static_cast<std::size_t>(k)])];
      w[static_cast<std::size_t>(k)] = {d.x(), d.y(), d.z()};
    }
    const Projection<double> p = closestPoint(w, s.size, tiny_det);
    reduce(s, p.vertex, p.count);
    const Eigen::Vector3d v =
        Eigen::Vector3d(p.point_num[0], p.point_num[1], p.point_num[2]) / p.den;
    const double vv = v.squaredNorm();
    if (s.size == 4 || vv <= 1e-30 * scale2) {
      return s;  // origin (numerically) inside
    }
    int ia = 0;
    int ib = 0;
    for (std::size_t i = 1; i < a.size(); ++i) {
      if (a[i].dot(v) < a[static_cast<std::size_t>(ia)].dot(v)) ia = static_cast<int>(i);
    }
    for (std::size_t j = 1; j < b.size(); ++j) {
      if (b[j].dot(v) > b[static_cast<std::size_t>(ib)].dot(v)) ib = static_cast<int>(j);
    }
    const double vw = v.dot(a[static_cast<std::size_t>(ia)] - b[static_cast<std::size_t>(ib)]);
    if (vv - vw <= 1e-14 * vv || contains(s, ia, ib)) {
      return s;
    }
    s.ia[static_cast<std::size_t>(s.size)] = ia;
    s.ib[static_cast<std::size_t>(s.size)] = ib;
    ++s.size;
  }
  return s;
}

struct ExactResult {
  ET num, den;  // d^2 = num / den
  ExactVec p_num, q_num;
  ET pq_den;  // realizing points p = p_num / pq_den, q = q_num / pq_den
};

ExactResult resultFrom(const Projection<ET>& proj, const Simplex& s,
                       const std::vector<ExactVec>& ea, const std::vector<ExactVec>& eb) {
  ExactResult r;
  r.num = dot(proj.point_num, proj.point_num);
  r.den = proj.den * proj.den;
  r.p_num = {ET(0), ET(0), ET(0)};
  r.q_num = {ET(0), ET(0), ET(0)};
  for (int k = 0; k < proj.count; ++k) {
    const int v = proj.vertex[static_cast<std::size_t>(k)];
    const ET& wk = proj.weight_num[static_cast<std::size_t>(k)];
    const ExactVec& pa = ea[static_cast<std::size_t>(s.ia[static_cast<std::size_t>(v)])];
    const ExactVec& pb = eb[static_cast<std::size_t>(s.ib[static_cast<std::size_t>(v)])];
    for (int c = 0; c < 3; ++c) {
      r.p_num[static_cast<std::size_t>(c)] =
          r.p_num[static_cast<std::size_t>(c)] + wk * pa[static_cast<std::size_t>(c)];
      r.q_num[static_cast<std::size_t>(c)] =
          r.q_num[static_cast<std::size_t>(c)] + wk * pb[static_cast<std::size_t>(c)];
    }
  }
  r.pq_den = proj.den;
  return r;
}

/// Exact GJK from `s`; false if it did not certify within kMaxExactSteps.
bool exactGjk(Simplex s, const std::vector<ExactVec>& ea, const std::vector<ExactVec>& eb,
              ExactResult& out) {
  for (int step = 0; step < kMaxExactSteps; ++step) {
    std::array<ExactVec, 4> w{};
    for (int k = 0; k < s.size; ++k) {
      const ExactVec& pa = ea[static_cast<std::size_t>(s.ia[static_cast<std::size_t>(k)])];
      const ExactVec& pb = eb[static_cast<std::size_t>(s.ib[static_cast<std::size_t>(k)])];
      w[static_cast<std::size_t>(k)] = sub3(pa, pb);
    }
    const Projection<ET> proj = closestPoint(w, s.size, ET(0));
    if (!proj.valid) {
      throw std::logic_error("ssch::oracle: no valid projection");
    }
    const ExactVec& v = proj.point_num;  // v = point_num / den, den > 0
    const ET vv = dot(v, v);
    // Support of A - B in direction -v: argmin v.a, argmax v.b.
    std::size_t ia = 0;
    ET min_a = dot(v, ea[0]);
    for (std::size_t i = 1; i < ea.size(); ++i) {
      ET t = dot(v, ea[i]);
      if (t < min_a) {
        min_a = t;
        ia = i;
      }
    }
    std::size_t ib = 0;
    ET max_b = dot(v, eb[0]);
    for (std::size_t j = 1; j < eb.size(); ++j) {
      ET t = dot(v, eb[j]);
      if (t > max_b) {
        max_b = t;
        ib = j;
      }
    }
    // Certificate: v.(a - b) / den >= v.v / den^2 for all a, b, i.e. (min_a - max_b) den >= vv.
    if (sign(vv) == 0 || !((min_a - max_b) * proj.den < vv)) {
      out = resultFrom(proj, s, ea, eb);
      return true;
    }
    reduce(s, proj.vertex, proj.count);
    if (s.size >= 4 || contains(s, static_cast<int>(ia), static_cast<int>(ib))) {
      throw std::logic_error("ssch::oracle: exact GJK made no progress");
    }
    s.ia[static_cast<std::size_t>(s.size)] = static_cast<int>(ia);
    s.ib[static_cast<std::size_t>(s.size)] = static_cast<int>(ib);
    ++s.size;
  }
  return false;
}

/// Fallback: CGAL's exact QP solver (Bland pricing) on
///   min |y|^2  s.t.  y - sum lambda_i a_i + sum mu_j b_j = 0, sum lambda = 1, sum mu = 1,
///   lambda, mu >= 0, y free; then the same certificate as exact GJK.
ExactResult quadraticProgram(const Points& a, const Points& b, const std::vector<ExactVec>& ea,
                             const std::vector<ExactVec>& eb) {
  const int na = static_cast<int>(a.size());
  const int nb = static_cast<int>(b.size());
  CGAL::Quadratic_program<double> qp(CGAL::EQUAL, true, 0.0, false, 0.0);
  for (int k = 0; k < 3; ++k) {
    qp.set_l(k, false);
    qp.set_a(k, k, 1.0);
    qp.set_b(k, 0.0);
    qp.set_d(k, k, 2.0);
  }
  for (int i = 0; i < na; ++i) {
    for (int k = 0; k < 3; ++k) qp.set_a(3 + i, k, -a[static_cast<std::size_t>(i)][k]);
    qp.set_a(3 + i, 3, 1.0);
  }
  for (int j = 0; j < nb; ++j) {
    for (int k = 0; k < 3; ++k) qp.set_a(3 + na + j, k, b[static_cast<std::size_t>(j)][k]);
    qp.set_a(3 + na + j, 4, 1.0);
  }
  qp.set_b(3, 1.0);
  qp.set_b(4, 1.0);
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(CGAL::QP_BLAND);
  const CGAL::Quadratic_program_solution<ET> solution =
      CGAL::solve_quadratic_program(qp, ET(), options);
  if (!solution.is_optimal()) {
    throw std::logic_error("ssch::oracle: CGAL QP not optimal");
  }
  const ET den = solution.variables_common_denominator();
  const std::vector<ET> x(solution.variable_numerators_begin(), solution.variable_numerators_end());
  ExactResult r;
  r.p_num = {ET(0), ET(0), ET(0)};
  r.q_num = {ET(0), ET(0), ET(0)};
  ET sum_a(0), sum_b(0);
  for (int i = 0; i < na; ++i) {
    const ET& l = x[static_cast<std::size_t>(3 + i)];
    if (l < ET(0)) throw std::logic_error("ssch::oracle: negative QP weight");
    sum_a = sum_a + l;
    for (int c = 0; c < 3; ++c)
      r.p_num[static_cast<std::size_t>(c)] =
          r.p_num[static_cast<std::size_t>(c)] +
          l * ea[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
  }
  for (int j = 0; j < nb; ++j) {
    const ET& m = x[static_cast<std::size_t>(3 + na + j)];
    if (m < ET(0)) throw std::logic_error("ssch::oracle: negative QP weight");
    sum_b = sum_b + m;
    for (int c = 0; c < 3; ++c)
      r.q_num[static_cast<std::size_t>(c)] =
          r.q_num[static_cast<std::size_t>(c)] +
          m * eb[static_cast<std::size_t>(j)][static_cast<std::size_t>(c)];
  }
  if (!(den > ET(0)) || !(sum_a == den) || !(sum_b == den)) {
    throw std::logic_error("ssch::oracle: QP weights do not sum to 1");
  }
  r.pq_den = den;
  const ExactVec v = sub3(r.p_num, r.q_num);  // (p - q) den, a point of conv(A - B) times den
  const ET vv = dot(v, v);
  ET min_a = dot(v, ea[0]);
  for (const ExactVec& p : ea) min_a = std::min(min_a, dot(v, p));
  ET max_b = dot(v, eb[0]);
  for (const ExactVec& p : eb) max_b = std::max(max_b, dot(v, p));
  if (sign(vv) != 0 && (min_a - max_b) * den < vv) {
    throw std::logic_error("ssch::oracle: CGAL QP solution failed the certificate");
  }
  r.num = vv;
  r.den = den * den;
  return r;
}

/// Midpoint comparison: sign of ((x + y) / 2)^2 den - num, exact (as (x + y)^2 den - 4 num).
int compareMidpointSquare(double x, double y, const ET& num, const ET& den) {
  const ET sum = ET(x) + ET(y);
  return sign(sum * sum * den - ET(4) * num);
}

/// sqrt(num / den) rounded to the nearest double, with the bracketing doubles.
HullDistance roundedSqrt(const ET& num, const ET& den) {
  if (!(den > ET(0)) || num < ET(0)) {
    throw std::logic_error("ssch::oracle: invalid squared distance");
  }
  HullDistance result;
  if (num == ET(0)) {
    return result;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double c = std::sqrt(approximateQuotient(num, den));
  for (int step = 0; step < 64; ++step) {
    const double below = std::nextafter(c, 0.0);
    const double above = std::nextafter(c, kInf);
    if (c > 0.0 && compareMidpointSquare(below, c, num, den) > 0) {
      c = below;  // d^2 < ((below + c) / 2)^2: the root is below the lower midpoint
    } else if (compareMidpointSquare(c, above, num, den) < 0) {
      c = above;  // d^2 > ((c + above) / 2)^2
    } else {
      result.nearest = c;
      const int side = compareMidpointSquare(c, c, num, den);  // sign of c^2 - d^2
      result.down = side > 0 ? below : c;
      result.up = side < 0 ? above : c;
      return result;
    }
  }
  throw std::logic_error("ssch::oracle: square root rounding did not settle");
}

HullDistance exactDistance(const Points& a, const Points& b) {
  checkInput(a, "a");
  checkInput(b, "b");
  std::vector<ExactVec> ea, eb;
  ea.reserve(a.size());
  eb.reserve(b.size());
  for (const auto& p : a) ea.push_back(exact(p));
  for (const auto& p : b) eb.push_back(exact(p));

  ExactResult r;
  if (!exactGjk(approximateSimplex(a, b), ea, eb, r)) {
    r = quadraticProgram(a, b, ea, eb);
  }
  auto squared = std::make_shared<ExactSquaredDistance>(ExactSquaredDistance{r.num, r.den});
  HullDistance result = roundedSqrt(squared->num, squared->den);
  result.exact = std::move(squared);
  for (int c = 0; c < 3; ++c) {
    result.closest_a[c] = approximateQuotient(r.p_num[static_cast<std::size_t>(c)], r.pq_den);
    result.closest_b[c] = approximateQuotient(r.q_num[static_cast<std::size_t>(c)], r.pq_den);
  }
  return result;
}

}  // namespace

ExactSquaredDistance exactSquaredHullDistance(const std::vector<ExactPoint>& a,
                                              const std::vector<ExactPoint>& b) {
  if (a.empty() || b.empty()) throw std::invalid_argument("ssch::oracle: empty point set");
  // The double phase only proposes the starting simplex; Gmpzf's to_double is enough for that.
  const auto rounded = [](const std::vector<ExactPoint>& points) {
    Points out;
    for (const ExactPoint& p : points) {
      out.emplace_back(CGAL::to_double(p[0]), CGAL::to_double(p[1]), CGAL::to_double(p[2]));
    }
    return out;
  };
  ExactResult r;
  if (!exactGjk(approximateSimplex(rounded(a), rounded(b)), a, b, r)) {
    throw std::logic_error("ssch::oracle: exact GJK did not certify");
  }
  return {r.num, r.den};
}

double exactHullDistance(const Points& a, const Points& b) {
  return exactDistance(a, b).nearest;
}

double exactPointHullDistance(const Points& points, const Eigen::Vector3d& x) {
  return exactDistance(points, Points{x}).nearest;
}

HullDistance exactHullDistanceDetail(const Points& a, const Points& b) {
  return exactDistance(a, b);
}

int HullDistance::compareSum(std::initializer_list<double> terms) const {
  if (!exact) {
    throw std::logic_error("ssch::oracle: HullDistance without its exact value");
  }
  ET sum(0);
  for (const double t : terms) {
    if (!std::isfinite(t)) {
      throw std::invalid_argument("ssch::oracle: non-finite term in compareSum");
    }
    sum = sum + ET(t);
  }
  if (sum < ET(0)) {
    return -1;  // d >= 0
  }
  // sum >= 0 and d >= 0: compare sum^2 with d^2 = num / den.
  return sign(sum * sum * exact->den - exact->num);
}

}  // namespace ssch::oracle
