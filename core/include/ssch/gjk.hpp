// GJK distance between two SSCHs (paper eq. 14-16), one iteration at a time.
//
// GJK works on the Minkowski difference A - B of the two point sets; its simplex vertices are
// identified by index pairs (i into A, j into B), never by coordinates. So a state computed on one
// cycle's geometry can be re-evaluated on the next cycle's geometry (same point counts): that is
// the warm start the real-time checker (paper Sec. IV) relies on.
//
// Every iteration yields a lower bound from the support plane: with v the current closest point of
// the simplex and w the support point of A - B in direction -v, every x in conv(A - B) satisfies
// x . v >= w . v, so d(conv A, conv B) >= w . v / |v|. Subtracting both radii gives eq. 15-16.
// Bounds carry a rounding allowance (`gjkAllowance` in rounding.hpp) so they hold for the
// exact geometry of the double inputs, not only for the floating-point evaluation.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "ssch/rounding.hpp"
#include "ssch/ssch.hpp"

namespace ssch {

struct GjkSettings {
  /// Hard cap on iterations of one query; the bounds are valid whenever it stops.
  int max_iterations = 100;
  /// Stop when upper - lower <= relative_tolerance * upper (plus the rounding allowance).
  double relative_tolerance = 1e-13;
};

/// Persistent per-pair GJK state. Plain data; copying is cheap; nothing is allocated.
struct GjkState {
  static constexpr int kMaxSimplex = 4;
  /// Number of simplex vertices (0 before the first `gjkBegin`).
  int simplex_size = 0;
  std::array<std::uint32_t, kMaxSimplex> index_a{};  ///< vertex k is a[index_a[k]] - b[index_b[k]]
  std::array<std::uint32_t, kMaxSimplex> index_b{};
  std::array<double, kMaxSimplex> weight{};  ///< barycentric weights of the closest point
  Vec3 closest = Vec3::Zero();               ///< v: closest point of conv(simplex) to the origin
  /// Bounds on d(conv A, conv B), radii not subtracted. `hull_lower` is the best bound of all
  /// iterations since `gjkBegin` (paper footnote 4), so it never decreases within one geometry.
  double hull_lower = 0.0;
  double hull_upper = std::numeric_limits<double>::infinity();
  double allowance = 0.0;   ///< rounding allowance of this geometry (rounding.hpp)
  int iterations = 0;       ///< iterations since `gjkBegin`
  bool converged = false;   ///< no further iteration can improve the bounds
  std::uint64_t flops = 0;  ///< FLOPs counted since `gjkBegin` (costs documented in gjk.cpp)
};

/// Bounds on the distance of the two SSCHs (radii subtracted, clamped at 0).
struct GjkResult {
  double lower = 0.0;  ///< true lower bound on d(V(ra; A), V(rb; B))
  double upper = 0.0;  ///< true upper bound on d(V(ra; A), V(rb; B))
  Vec3 closest_a =
      Vec3::Zero();  ///< witness points on the two SSCH surfaces (equal if overlapping)
  Vec3 closest_b = Vec3::Zero();
  int iterations = 0;
  std::uint64_t flops = 0;
  bool converged = false;
};

/// Starts a query on new or moved geometry. A state that already holds a simplex whose indices fit
/// the point counts is warm-started from it; otherwise the simplex starts at (0, 0). Resets the
/// lower bound, the iteration and FLOP counters. `norm_bound_a` and `norm_bound_b`, when >= 0,
/// are upper bounds on the largest point norm of each set (for the rounding allowance); a caller
/// that knows them (the checker computes them while sweeping) saves a pass over both sets.
void gjkBegin(GjkState& state, const SschView& a, const SschView& b, double norm_bound_a = -1.0,
              double norm_bound_b = -1.0);

/// One GJK iteration on the geometry given to the last `gjkBegin`. Returns `state.converged`.
/// Never allocates or throws; does nothing once converged.
bool gjkIterate(GjkState& state, const SschView& a, const SschView& b,
                const GjkSettings& settings = {});

/// The bounds and witness points the state holds for the SSCHs (radii subtracted).
GjkResult gjkResult(const GjkState& state, const SschView& a, const SschView& b);

/// The state's lower bound on d(V(ra; A), V(rb; B)) for radii ra + rb (what gjkResult returns as
/// `lower`, without the witness points). Inline: the real-time checker calls it after every step.
inline double gjkLowerBound(const GjkState& state, double radii) {
  return rounding::lowerBoundMinusRadii(state.hull_lower, radii);  // eq. 15-16, rounding.hpp
}

/// Worst-case FLOPs of one `gjkBegin` and of one `gjkIterate` for point counts na and nb (the
/// real-time checker reserves these before each step, so it never overspends its budget).
std::uint64_t gjkWorstCaseBeginFlops(std::size_t na, std::size_t nb);
std::uint64_t gjkWorstCaseIterationFlops(std::size_t na, std::size_t nb);

/// Runs GJK to convergence or to the iteration cap. If `state` is given it is warm-started and
/// left holding the final simplex.
GjkResult gjkDistance(const SschView& a, const SschView& b, const GjkSettings& settings = {},
                      GjkState* state = nullptr);

}  // namespace ssch
