// The common path of one GJK_r step (gjk.hpp; paper eq. 14-16), inline, for gjk.cpp's gjkBegin and
// gjkIterate and for the real-time checker's step loop (checker.cpp), which runs a few hundred of
// them per cycle: as calls into gjk.cpp they cost about a third of their own instructions in
// argument views, prologues and the caller's reloads of its members (callgrind). The rare parts
// (a triangle or tetrahedron's closest point, a new simplex vertex, the stall handling) stay out of
// line in gjk.cpp. FLOP costs are documented there.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "ssch/gjk.hpp"
#include "ssch/rounding.hpp"

namespace ssch::detail {

inline constexpr std::uint64_t kGjkFlopsPerSupportPoint = 6;
inline constexpr std::uint64_t kGjkFlopsVertex = 3;
inline constexpr std::uint64_t kGjkFlopsBound = 12;
inline constexpr std::uint64_t kGjkFlopsSegment = 30;

// Closest point of a sub-simplex to the origin: the vertices (indices into the simplex) whose
// convex hull holds it in its relative interior, and their barycentric weights.
struct GjkClosest {
  int count = 0;
  std::array<int, 4> vertex{};
  std::array<double, 4> weight{};
  Vec3 point = Vec3::Zero();
  double distance2 = std::numeric_limits<double>::infinity();
};

inline GjkClosest closestVertex(const Vec3* w, int i) {
  GjkClosest c;
  c.count = 1;
  c.vertex[0] = i;
  c.weight[0] = 1.0;
  c.point = w[i];
  c.distance2 = w[i].squaredNorm();
  return c;
}

// Closest points are formed from the vertex nearest to the origin (segments) or as the projection
// itself (triangles): rounding then scales with the small distances near the origin, not with the
// size of the simplex, which keeps the direction of v accurate when a long, thin simplex passes
// close to the origin (the next support point, and so GJK's progress, depend on that direction).
[[gnu::always_inline]] inline GjkClosest closestSegment(const Vec3* w, int i0, int i1,
                                                        std::uint64_t& flops) {
  flops += kGjkFlopsSegment;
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
  GjkClosest c;
  c.count = 2;
  c.vertex = {near, far, 0, 0};
  c.weight = {1.0 - t, t, 0.0, 0.0};
  c.point = w[near] + t * d;
  c.distance2 = c.point.squaredNorm();
  return c;
}

// Out of line (gjk.cpp): the triangle and tetrahedron cases, and gjkIterate beyond the
// support-plane bound (a new simplex vertex, or a stall), which few steps reach.
GjkClosest closestTriangle(const Vec3* w, int i0, int i1, int i2, std::uint64_t& flops);
GjkClosest closestTetrahedron(const Vec3* w, std::uint64_t& flops);
bool gjkDescend(GjkState& s, const SschView& a, const SschView& b, std::uint32_t new_a,
                std::uint32_t new_b);

// The segment case inline too (most simplices gjkBegin starts from have one or two vertices).
[[gnu::always_inline]] inline GjkClosest closestOfSimplex(const Vec3* w, int size,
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

// Replaces the state's simplex by the closest sub-simplex of `w` and updates v and the upper bound.
[[gnu::always_inline]] inline void adoptClosest(GjkState& s, const std::uint32_t* ia,
                                                const std::uint32_t* ib, const GjkClosest& c) {
  for (int k = 0; k < c.count; ++k) {
    s.index_a[k] = ia[c.vertex[k]];
    s.index_b[k] = ib[c.vertex[k]];
    s.weight[k] = c.weight[k];
  }
  s.simplex_size = c.count;
  s.closest = c.point;
  s.hull_upper = std::sqrt(c.distance2) + s.allowance;
}

inline bool warmStartFits(const GjkState& s, const SschView& a, const SschView& b) {
  if (s.simplex_size < 1 || s.simplex_size > GjkState::kMaxSimplex) return false;
  for (int k = 0; k < s.simplex_size; ++k) {
    if (s.index_a[k] >= a.points.size() || s.index_b[k] >= b.points.size()) return false;
  }
  return true;
}

/// gjkBegin with known norm bounds (both >= 0); the FLOPs it counts start from 0.
[[gnu::always_inline]] inline void gjkBeginStep(GjkState& s, const SschView& a, const SschView& b,
                                                double norm_bound_a, double norm_bound_b) {
  s.flops = 0;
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
  // Whole-array copies (one move each) rather than simplex_size entries (a variable-length copy).
  const std::array<std::uint32_t, GjkState::kMaxSimplex> ia = s.index_a;
  const std::array<std::uint32_t, GjkState::kMaxSimplex> ib = s.index_b;
  const int size = s.simplex_size;
  for (int k = 0; k < size; ++k) w[k] = a.points[ia[k]] - b.points[ib[k]];
  s.flops += kGjkFlopsVertex * size;
  // One adoption per size: a vertex's or a segment's closest point then stays in registers, where
  // one shared adoption would take every case's through memory. Their distance2 is v's squared
  // norm, the same expression on the same point, so it tells the overlap.
  bool overlap = false;  // the hulls overlap: v = 0
  switch (size) {
    case 1: {
      const GjkClosest c = closestVertex(w, 0);
      adoptClosest(s, ia.data(), ib.data(), c);
      overlap = c.distance2 == 0.0;
      break;
    }
    case 2: {
      const GjkClosest c = closestSegment(w, 0, 1, s.flops);
      adoptClosest(s, ia.data(), ib.data(), c);
      overlap = c.distance2 == 0.0;
      break;
    }
    default:
      adoptClosest(s, ia.data(), ib.data(), closestOfSimplex(w, size, s.flops));
      overlap = s.closest.squaredNorm() == 0.0;
  }
  if (overlap) s.converged = true;
}

/// gjkIterate (gjk.hpp).
[[gnu::always_inline]] inline bool gjkIterateStep(GjkState& s, const SschView& a, const SschView& b,
                                                  const GjkSettings& settings) {
  if (s.converged) return true;
  if (s.iterations >= settings.max_iterations) {
    s.converged = true;  // the cap: the bounds held so far stay valid
    return true;
  }
  ++s.iterations;
  const Vec3 v = s.closest;
  const SupportPair support = supportIndices(a.points, b.points, v);  // of -v in A, v in B
  const std::uint32_t new_a = static_cast<std::uint32_t>(support.a);
  const std::uint32_t new_b = static_cast<std::uint32_t>(support.b);
  s.flops += kGjkFlopsPerSupportPoint * (a.points.size() + b.points.size()) + kGjkFlopsVertex +
             kGjkFlopsBound;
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
  return gjkDescend(s, a, b, new_a, new_b);
}

}  // namespace ssch::detail
