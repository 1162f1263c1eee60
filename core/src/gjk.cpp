// GJK_r (paper eq. 14-16) with a signed-volume style closest-point sub-algorithm.
//
// FLOP accounting (deterministic, so the real-time budget of Sec. IV does not depend on timing).
// A FLOP is one double add, subtract, multiply, divide, compare or square root:
//   support over n points ........ 6 n   (dot product 5, compare 1)
//   gjkBegin rounding allowance .. 6 (na + nb)
//   new simplex vertex w ......... 3
//   support-plane bound .......... 12
//   closest point on a segment ... 30, triangle 128, tetrahedron 196 (plus the faces it visits;
//                                  both include choosing the best-conditioned base vertex)
// A degenerate tetrahedron that visits all faces and all their edges costs 196 + 4 x (128 + 3 x
// 30) = 1068. The worst case of one iteration (gjkWorstCaseIterationFlops) is a stall: two support
// scans, 12 (na + nb) + 24 + 9, and nine tried vertices of 12 + 1068 each, 12 (na + nb) + 9753.
// The common path of gjkBegin and gjkIterate is inline in gjk_step.hpp (with the costs it
// counts), so the real-time checker compiles it into its step loop.
#include "ssch/gjk.hpp"

#include "gjk_step.hpp"

#include <algorithm>
#include <cmath>

#include "ssch/rounding.hpp"

namespace ssch {
namespace detail {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// A stall (see gjkIterate) is retried with second-best support points only while the bounds are
// further apart than this many rounding allowances (about 3.5e-10 of the coordinates' size):
// closer bounds are ordinary convergence, and the retry would cost a third support scan.
constexpr double kStallRetryGap = 1e3;
constexpr std::uint64_t kFlopsPerAllowancePoint = 6;
constexpr std::uint64_t kFlopsTriangle = 128;
constexpr std::uint64_t kFlopsTetrahedron = 196;
// A degenerate tetrahedron visits all four faces, each of which visits all three edges.
constexpr std::uint64_t kFlopsWorstClosest =
    kFlopsTetrahedron + 4 * (kFlopsTriangle + 3 * kGjkFlopsSegment);

// A simplex is called degenerate when its volume (area) is below this fraction of the product of
// its edge lengths: the sine of its smallest angle is then at rounding level and barycentric
// coordinates computed from it are meaningless, so its faces (edges) are searched instead.
constexpr double kDegenerateRatio = 64.0 * kEpsilon;

void keepCloser(GjkClosest& best, const GjkClosest& candidate) {
  if (candidate.distance2 < best.distance2) best = candidate;
}

}  // namespace

GjkClosest closestTriangle(const Vec3* w, int i0, int i1, int i2, std::uint64_t& flops) {
  flops += kFlopsTriangle;
  // Edges are taken from the vertex opposite the longest edge (the largest angle): the rounding
  // of the normal is eps |e1| |e2|, smallest for that vertex, so thin triangles stay accurate.
  const int corner[3] = {i0, i1, i2};
  int base = 0;
  double longest = -1.0;
  for (int k = 0; k < 3; ++k) {
    const double opposite = (w[corner[(k + 1) % 3]] - w[corner[(k + 2) % 3]]).squaredNorm();
    if (opposite > longest) {
      longest = opposite;
      base = k;
    }
  }
  const int v[3] = {corner[base], corner[(base + 1) % 3], corner[(base + 2) % 3]};
  const Vec3 e1 = w[v[1]] - w[v[0]];
  const Vec3 e2 = w[v[2]] - w[v[0]];
  const Vec3 n = e1.cross(e2);
  const double nn = n.squaredNorm();
  double lambda[3] = {-1.0, -1.0, -1.0};  // degenerate: every edge is searched
  if (nn > kDegenerateRatio * kDegenerateRatio * e1.squaredNorm() * e2.squaredNorm()) {
    // Project the origin onto the plane, then take barycentric coordinates from the signed areas
    // of the sub-triangles it spans with each edge.
    const Vec3 projection = n * (n.dot(w[v[0]]) / nn);
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = w[v[(k + 1) % 3]] - projection;
      const Vec3 b = w[v[(k + 2) % 3]] - projection;
      lambda[k] = n.dot(a.cross(b)) / nn;
    }
    if (lambda[0] > 0.0 && lambda[1] > 0.0 && lambda[2] > 0.0) {
      const double sum = lambda[0] + lambda[1] + lambda[2];
      GjkClosest c;
      c.count = 3;
      c.vertex = {v[0], v[1], v[2], 0};
      c.weight = {lambda[0] / sum, lambda[1] / sum, lambda[2] / sum, 0.0};
      // The projection itself, not sum lambda_k w_k: inside a long, thin triangle the weights
      // carry rounding of eps |w|^2 / |n|, which the combination would turn into an error of v's
      // direction, while the projection is exact along the normal up to eps of its own length.
      c.point = projection;
      c.distance2 = c.point.squaredNorm();
      return c;
    }
  }
  // Outside (or degenerate): the closest point lies on an edge whose opposite weight is <= 0.
  GjkClosest best;
  for (int k = 0; k < 3; ++k) {
    if (lambda[k] <= 0.0)
      keepCloser(best, closestSegment(w, v[(k + 1) % 3], v[(k + 2) % 3], flops));
  }
  return best;
}

GjkClosest closestTetrahedron(const Vec3* w, std::uint64_t& flops) {
  flops += kFlopsTetrahedron;
  // Edges are taken from the vertex whose three edges have the smallest product of lengths: the
  // determinant's rounding is eps times that product, so a thin spike (three long, nearly
  // parallel edges from its apex) is still resolved from one of its short-edged corners.
  int base = 0;
  double best_product = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    double product = 1.0;
    for (int j = 0; j < 4; ++j) {
      if (j != k) product *= (w[j] - w[k]).squaredNorm();
    }
    if (product < best_product) {
      best_product = product;
      base = k;
    }
  }
  int other[3];
  for (int j = 0, m = 0; j < 4; ++j) {
    if (j != base) other[m++] = j;
  }
  const Vec3 e1 = w[other[0]] - w[base];
  const Vec3 e2 = w[other[1]] - w[base];
  const Vec3 e3 = w[other[2]] - w[base];
  const double det = e1.dot(e2.cross(e3));
  double lambda[4] = {-1.0, -1.0, -1.0, -1.0};  // degenerate: every face is searched
  if (det * det > kDegenerateRatio * kDegenerateRatio * best_product) {
    // Cramer's rule for origin = w_base + mu1 e1 + mu2 e2 + mu3 e3.
    const Vec3 o = -w[base];
    lambda[other[0]] = o.dot(e2.cross(e3)) / det;
    lambda[other[1]] = e1.dot(o.cross(e3)) / det;
    lambda[other[2]] = e1.dot(e2.cross(o)) / det;
    lambda[base] = 1.0 - lambda[other[0]] - lambda[other[1]] - lambda[other[2]];
    if (lambda[0] >= 0.0 && lambda[1] >= 0.0 && lambda[2] >= 0.0 && lambda[3] >= 0.0) {
      GjkClosest c;  // the origin is inside: the hulls overlap
      c.count = 4;
      c.vertex = {0, 1, 2, 3};
      c.weight = {lambda[0], lambda[1], lambda[2], lambda[3]};
      c.point = Vec3::Zero();
      c.distance2 = 0.0;
      return c;
    }
  }
  // Faces opposite the vertices with negative weight: face k omits vertex k.
  constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  GjkClosest best;
  for (int k = 0; k < 4; ++k) {
    if (lambda[k] < 0.0) {
      keepCloser(best, closestTriangle(w, kFace[k][0], kFace[k][1], kFace[k][2], flops));
    }
  }
  return best;
}

namespace {

double maxNorm(std::span<const Vec3> points) {
  double max2 = 0.0;
  for (const Vec3& p : points) max2 = std::max(max2, p.squaredNorm());
  return std::sqrt(max2);
}

// Index of the largest p . direction among all points but `exclude` (`exclude` itself when it is
// the only point).
std::size_t secondSupportIndex(std::span<const Vec3> points, const Vec3& direction,
                               std::size_t exclude) {
  std::size_t best = exclude;
  double best_dot = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double dot = points[i].dot(direction);
    if (i != exclude && dot > best_dot) {
      best_dot = dot;
      best = i;
    }
  }
  return best;
}

// Adds vertex (va, vb) to the simplex if it is not one already and the closest point of the
// enlarged simplex is closer to the origin; returns whether it was adopted.
bool tryVertex(GjkState& s, const SschView& a, const SschView& b, std::uint32_t va,
               std::uint32_t vb) {
  for (int k = 0; k < s.simplex_size; ++k) {
    if (s.index_a[k] == va && s.index_b[k] == vb) return false;
  }
  Vec3 w[GjkState::kMaxSimplex];
  // Whole-array copies (one move each) rather than simplex_size entries (a variable-length copy).
  std::array<std::uint32_t, GjkState::kMaxSimplex> ia = s.index_a;
  std::array<std::uint32_t, GjkState::kMaxSimplex> ib = s.index_b;
  const int size = s.simplex_size + 1;
  for (int k = 0; k < s.simplex_size; ++k) w[k] = a.points[ia[k]] - b.points[ib[k]];
  ia[size - 1] = va;
  ib[size - 1] = vb;
  w[size - 1] = a.points[va] - b.points[vb];
  s.flops += kGjkFlopsVertex * size;
  const GjkClosest c = closestOfSimplex(w, size, s.flops);
  if (!(c.distance2 < s.closest.squaredNorm())) return false;
  adoptClosest(s, ia.data(), ib.data(), c);
  if (c.distance2 == 0.0) {
    s.hull_lower = 0.0;
    s.converged = true;  // the origin is in the simplex: the hulls overlap
  }
  return true;
}

}  // namespace

// gjkIterate after a support-plane bound that did not converge (gjkIterateStep): v = s.closest.
bool gjkDescend(GjkState& s, const SschView& a, const SschView& b, std::uint32_t new_a,
                std::uint32_t new_b) {
  const Vec3 v = s.closest;
  if (tryVertex(s, a, b, new_a, new_b)) return s.converged;
  // A stall with bounds this close is ordinary convergence at rounding level.
  if (s.hull_upper - s.hull_lower <= kStallRetryGap * s.allowance) {
    s.converged = true;
    return true;
  }

  // Rounding stalls the descent: the support point is already a vertex, or adding it does not
  // bring the simplex closer. v's direction is then only known to rounding (a long simplex passing
  // near the origin), and a point of A - B that is nearly as good in that direction may still make
  // progress: try the second-best support point of each set once, better one first.
  const std::uint32_t alt_a = static_cast<std::uint32_t>(secondSupportIndex(a.points, -v, new_a));
  const std::uint32_t alt_b = static_cast<std::uint32_t>(secondSupportIndex(b.points, v, new_b));
  s.flops += kGjkFlopsPerSupportPoint * (a.points.size() + b.points.size()) + 2 * kGjkFlopsVertex +
             kGjkFlopsBound;
  const double via_a = (a.points[alt_a] - b.points[new_b]).dot(v);
  const double via_b = (a.points[new_a] - b.points[alt_b]).dot(v);
  const bool a_first = via_a <= via_b;
  if (tryVertex(s, a, b, a_first ? alt_a : new_a, a_first ? new_b : alt_b)) return s.converged;
  if (tryVertex(s, a, b, a_first ? new_a : alt_a, a_first ? alt_b : new_b)) return s.converged;
  // Then the support point of one set paired with the simplex's points of the other.
  const int size = s.simplex_size;
  std::uint32_t old_a[GjkState::kMaxSimplex];
  std::uint32_t old_b[GjkState::kMaxSimplex];
  std::copy(s.index_a.begin(), s.index_a.begin() + size, old_a);
  std::copy(s.index_b.begin(), s.index_b.begin() + size, old_b);
  for (int k = 0; k < size; ++k) {
    if (tryVertex(s, a, b, new_a, old_b[k])) return s.converged;
    if (tryVertex(s, a, b, old_a[k], new_b)) return s.converged;
  }
  s.converged = true;  // no point of A - B improves on the simplex within rounding
  return true;
}

}  // namespace detail

void gjkBegin(GjkState& s, const SschView& a, const SschView& b, double norm_bound_a,
              double norm_bound_b) {
  std::uint64_t norm_flops = 0;
  if (norm_bound_a < 0.0) {
    norm_bound_a = detail::maxNorm(a.points);
    norm_flops += detail::kFlopsPerAllowancePoint * a.points.size();
  }
  if (norm_bound_b < 0.0) {
    norm_bound_b = detail::maxNorm(b.points);
    norm_flops += detail::kFlopsPerAllowancePoint * b.points.size();
  }
  detail::gjkBeginStep(s, a, b, norm_bound_a, norm_bound_b);
  s.flops += norm_flops;
}

bool gjkIterate(GjkState& s, const SschView& a, const SschView& b, const GjkSettings& settings) {
  return detail::gjkIterateStep(s, a, b, settings);
}

std::uint64_t gjkWorstCaseBeginFlops(std::size_t na, std::size_t nb) {
  return detail::kFlopsPerAllowancePoint * (na + nb) +
         GjkState::kMaxSimplex * detail::kGjkFlopsVertex + detail::kFlopsWorstClosest;
}

std::uint64_t gjkWorstCaseIterationFlops(std::size_t na, std::size_t nb) {
  // Two support scans (the second-best one on a stall) and nine tried vertices: the support
  // point, two second-best pairings, and both cross pairings with each of three simplex vertices.
  using detail::kGjkFlopsVertex;
  return 2 * (detail::kGjkFlopsPerSupportPoint * (na + nb) + detail::kGjkFlopsBound) +
         3 * kGjkFlopsVertex +
         9 * (kGjkFlopsVertex * GjkState::kMaxSimplex + detail::kFlopsWorstClosest);
}

GjkResult gjkResult(const GjkState& s, const SschView& a, const SschView& b) {
  GjkResult r;
  const double radii = a.radius + b.radius;
  const double upper = s.hull_upper - radii + 2.0 * detail::kEpsilon * (radii + s.hull_upper);
  r.lower = gjkLowerBound(s, radii);
  r.upper = std::max(upper, 0.0);
  r.iterations = s.iterations;
  r.flops = s.flops;
  r.converged = s.converged;
  Vec3 on_a = Vec3::Zero();
  Vec3 on_b = Vec3::Zero();
  for (int k = 0; k < s.simplex_size; ++k) {
    on_a += s.weight[k] * a.points[s.index_a[k]];
    on_b += s.weight[k] * b.points[s.index_b[k]];
  }
  const double v_norm = s.closest.norm();
  if (v_norm > radii && v_norm > 0.0) {
    const Vec3 unit = s.closest / v_norm;  // points from B to A
    r.closest_a = on_a - a.radius * unit;
    r.closest_b = on_b + b.radius * unit;
  } else {
    r.closest_a = r.closest_b = 0.5 * (on_a + on_b);  // overlapping: one common witness
  }
  return r;
}

GjkResult gjkDistance(const SschView& a, const SschView& b, const GjkSettings& settings,
                      GjkState* state) {
  GjkState local;
  GjkState& s = state ? *state : local;
  gjkBegin(s, a, b);
  while (!gjkIterate(s, a, b, settings)) {
  }
  return gjkResult(s, a, b);
}

}  // namespace ssch
