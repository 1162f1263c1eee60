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
#include "ssch/gjk.hpp"

#include <algorithm>
#include <cmath>

#include "ssch/rounding.hpp"

namespace ssch {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr std::uint64_t kFlopsPerSupportPoint = 6;
// A stall (see gjkIterate) is retried with second-best support points only while the bounds are
// further apart than this many rounding allowances (about 3.5e-10 of the coordinates' size):
// closer bounds are ordinary convergence, and the retry would cost a third support scan.
constexpr double kStallRetryGap = 1e3;
constexpr std::uint64_t kFlopsPerAllowancePoint = 6;
constexpr std::uint64_t kFlopsVertex = 3;
constexpr std::uint64_t kFlopsBound = 12;
constexpr std::uint64_t kFlopsSegment = 30;
constexpr std::uint64_t kFlopsTriangle = 128;
constexpr std::uint64_t kFlopsTetrahedron = 196;
// A degenerate tetrahedron visits all four faces, each of which visits all three edges.
constexpr std::uint64_t kFlopsWorstClosest =
    kFlopsTetrahedron + 4 * (kFlopsTriangle + 3 * kFlopsSegment);

// A simplex is called degenerate when its volume (area) is below this fraction of the product of
// its edge lengths: the sine of its smallest angle is then at rounding level and barycentric
// coordinates computed from it are meaningless, so its faces (edges) are searched instead.
constexpr double kDegenerateRatio = 64.0 * kEpsilon;

// Closest point of a sub-simplex to the origin: the vertices (indices into the simplex) whose
// convex hull holds it in its relative interior, and their barycentric weights.
struct Closest {
  int count = 0;
  std::array<int, 4> vertex{};
  std::array<double, 4> weight{};
  Vec3 point = Vec3::Zero();
  double distance2 = std::numeric_limits<double>::infinity();
};

Closest closestVertex(const Vec3* w, int i) {
  Closest c;
  c.count = 1;
  c.vertex[0] = i;
  c.weight[0] = 1.0;
  c.point = w[i];
  c.distance2 = w[i].squaredNorm();
  return c;
}

void keepCloser(Closest& best, const Closest& candidate) {
  if (candidate.distance2 < best.distance2) best = candidate;
}

// Closest points are formed from the vertex nearest to the origin (segments) or as the projection
// itself (triangles): rounding then scales with the small distances near the origin, not with the
// size of the simplex, which keeps the direction of v accurate when a long, thin simplex passes
// close to the origin (the next support point, and so GJK's progress, depend on that direction).
[[gnu::always_inline]] inline Closest closestSegment(const Vec3* w, int i0, int i1,
                                                     std::uint64_t& flops) {
  flops += kFlopsSegment;
  // Parametrise from the endpoint nearer to the origin (see above).
  const bool swap = w[i1].squaredNorm() < w[i0].squaredNorm();
  const int near = swap ? i1 : i0;
  const int far = swap ? i0 : i1;
  const Vec3 d = w[far] - w[near];
  const double dd = d.squaredNorm();
  if (dd == 0.0) return closestVertex(w, near);
  const double t = -w[near].dot(d) / dd;
  if (t <= 0.0) return closestVertex(w, near);
  if (t >= 1.0) return closestVertex(w, far);
  Closest c;
  c.count = 2;
  c.vertex = {near, far, 0, 0};
  c.weight = {1.0 - t, t, 0.0, 0.0};
  c.point = w[near] + t * d;
  c.distance2 = c.point.squaredNorm();
  return c;
}

Closest closestTriangle(const Vec3* w, int i0, int i1, int i2, std::uint64_t& flops) {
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
      Closest c;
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
  Closest best;
  for (int k = 0; k < 3; ++k) {
    if (lambda[k] <= 0.0)
      keepCloser(best, closestSegment(w, v[(k + 1) % 3], v[(k + 2) % 3], flops));
  }
  return best;
}

Closest closestTetrahedron(const Vec3* w, std::uint64_t& flops) {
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
      Closest c;  // the origin is inside: the hulls overlap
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
  Closest best;
  for (int k = 0; k < 4; ++k) {
    if (lambda[k] < 0.0) {
      keepCloser(best, closestTriangle(w, kFace[k][0], kFace[k][1], kFace[k][2], flops));
    }
  }
  return best;
}

// Inlined into gjkBegin and tryVertex, with the segment case (most simplices gjkBegin starts from
// have one or two vertices): a call and a Closest returned through memory per step cost more than
// the segment's own arithmetic (callgrind).
[[gnu::always_inline]] inline Closest closestOfSimplex(const Vec3* w, int size,
                                                       std::uint64_t& flops) {
  switch (size) {
    case 1:
      return closestVertex(w, 0);
    case 2:
      return closestSegment(w, 0, 1, flops);
    case 3:
      return closestTriangle(w, 0, 1, 2, flops);
    default:
      return closestTetrahedron(w, flops);
  }
}

double maxNorm(std::span<const Vec3> points) {
  double max2 = 0.0;
  for (const Vec3& p : points) max2 = std::max(max2, p.squaredNorm());
  return std::sqrt(max2);
}

// Replaces the state's simplex by the closest sub-simplex of `w` and updates v and the upper bound.
void adoptClosest(GjkState& s, const std::uint32_t* ia, const std::uint32_t* ib, const Closest& c) {
  for (int k = 0; k < c.count; ++k) {
    s.index_a[k] = ia[c.vertex[k]];
    s.index_b[k] = ib[c.vertex[k]];
    s.weight[k] = c.weight[k];
  }
  s.simplex_size = c.count;
  s.closest = c.point;
  s.hull_upper = std::sqrt(c.distance2) + s.allowance;
}

bool warmStartFits(const GjkState& s, const SschView& a, const SschView& b) {
  if (s.simplex_size < 1 || s.simplex_size > GjkState::kMaxSimplex) return false;
  for (int k = 0; k < s.simplex_size; ++k) {
    if (s.index_a[k] >= a.points.size() || s.index_b[k] >= b.points.size()) return false;
  }
  return true;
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
  s.flops += kFlopsVertex * size;
  const Closest c = closestOfSimplex(w, size, s.flops);
  if (!(c.distance2 < s.closest.squaredNorm())) return false;
  adoptClosest(s, ia.data(), ib.data(), c);
  if (c.distance2 == 0.0) {
    s.hull_lower = 0.0;
    s.converged = true;  // the origin is in the simplex: the hulls overlap
  }
  return true;
}

}  // namespace

void gjkBegin(GjkState& s, const SschView& a, const SschView& b, double norm_bound_a,
              double norm_bound_b) {
  s.flops = 0;
  if (norm_bound_a < 0.0) {
    norm_bound_a = maxNorm(a.points);
    s.flops += kFlopsPerAllowancePoint * a.points.size();
  }
  if (norm_bound_b < 0.0) {
    norm_bound_b = maxNorm(b.points);
    s.flops += kFlopsPerAllowancePoint * b.points.size();
  }
  // Rounding allowance (rounding.hpp, derived there): subtracted from the support-plane bound (and
  // added to the upper bound), it makes both hold for the exact geometry of the double inputs.
  s.allowance = rounding::gjkAllowance(norm_bound_a, norm_bound_b);
  s.iterations = 0;
  s.converged = false;
  s.hull_lower = 0.0;
  if (!warmStartFits(s, a, b)) {
    s.simplex_size = 1;
    s.index_a[0] = 0;
    s.index_b[0] = 0;
  }
  Vec3 w[GjkState::kMaxSimplex];
  const std::array<std::uint32_t, GjkState::kMaxSimplex> ia = s.index_a;  // as in tryVertex
  const std::array<std::uint32_t, GjkState::kMaxSimplex> ib = s.index_b;
  const int size = s.simplex_size;
  for (int k = 0; k < size; ++k) w[k] = a.points[ia[k]] - b.points[ib[k]];
  s.flops += kFlopsVertex * size;
  adoptClosest(s, ia.data(), ib.data(), closestOfSimplex(w, size, s.flops));
  if (s.closest.squaredNorm() == 0.0) s.converged = true;  // the hulls overlap
}

bool gjkIterate(GjkState& s, const SschView& a, const SschView& b, const GjkSettings& settings) {
  if (s.converged) return true;
  if (s.iterations >= settings.max_iterations) {
    s.converged = true;  // the cap: the bounds held so far stay valid
    return true;
  }
  ++s.iterations;
  const Vec3 v = s.closest;
  const std::uint32_t new_a = static_cast<std::uint32_t>(supportIndex(a.points, -v));
  const std::uint32_t new_b = static_cast<std::uint32_t>(supportIndex(b.points, v));
  s.flops +=
      kFlopsPerSupportPoint * (a.points.size() + b.points.size()) + kFlopsVertex + kFlopsBound;
  const Vec3 w_new = a.points[new_a] - b.points[new_b];
  const double v_norm = v.norm();

  // Support-plane bound: every x in conv(A - B) has x . v >= w . v (eq. 14).
  const double bound = w_new.dot(v) / v_norm - s.allowance;
  s.hull_lower = std::max({s.hull_lower, bound, 0.0});
  if (s.hull_upper - s.hull_lower <=
      settings.relative_tolerance * s.hull_upper + 4.0 * s.allowance) {
    s.converged = true;
    return true;
  }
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
  s.flops +=
      kFlopsPerSupportPoint * (a.points.size() + b.points.size()) + 2 * kFlopsVertex + kFlopsBound;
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

std::uint64_t gjkWorstCaseBeginFlops(std::size_t na, std::size_t nb) {
  return kFlopsPerAllowancePoint * (na + nb) + GjkState::kMaxSimplex * kFlopsVertex +
         kFlopsWorstClosest;
}

std::uint64_t gjkWorstCaseIterationFlops(std::size_t na, std::size_t nb) {
  // Two support scans (the second-best one on a stall) and nine tried vertices: the support
  // point, two second-best pairings, and both cross pairings with each of three simplex vertices.
  return 2 * (kFlopsPerSupportPoint * (na + nb) + kFlopsBound) + 3 * kFlopsVertex +
         9 * (kFlopsVertex * GjkState::kMaxSimplex + kFlopsWorstClosest);
}

GjkResult gjkResult(const GjkState& s, const SschView& a, const SschView& b) {
  GjkResult r;
  const double radii = a.radius + b.radius;
  const double upper = s.hull_upper - radii + 2.0 * kEpsilon * (radii + s.hull_upper);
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
