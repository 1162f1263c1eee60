// The fitting problem of one body (paper Sec. V-B): over n generating points P and a radius r,
//
//   minimise vol V(r; P)   subject to   r >= d(p*_j, V(0; P)) for every hull vertex p*_j (eq. 33).
//
// The volume is exact (Steiner's formula, core's ssch::measure):
//   vol V(r; P) = V + S r + M r^2 + 4/3 pi r^3,
// with V, S, M the volume, area and mean curvature integral of conv P. With r at its smallest
// feasible value (eq. 34) the problem is the unconstrained  min_P vol V(r(P); P); the SLP
// optimizer still linearizes every constraint of eq. 33 separately (slp_optimizer.hpp).
#pragma once

#include <span>
#include <vector>

#include "ssch/ssch.hpp"
#include "ssch/volume.hpp"

namespace ssch::fit {

/// Steiner's formula for the measures of conv P at radius r, evaluated exactly as ssch::measure
/// does it (same operations, so the same double). Nondecreasing in r.
double steinerVolume(const SschMeasures& hull, double r);

struct VolumeGradient {
  std::vector<Vec3> points;  ///< d vol / d p_i at fixed r
  double radius = 0.0;       ///< d vol / d r at fixed P: the surface area S + 2 M r + 4 pi r^2
};

class FitObjective {
 public:
  /// `targets` are the hull vertices p*_j; at least one.
  explicit FitObjective(std::vector<Vec3> targets);

  std::span<const Vec3> targets() const { return targets_; }
  /// Diagonal of the targets' bounding box: the length scale for steps and tolerances.
  double scale() const { return scale_; }

  /// r(P) of eq. 34.
  double radius(std::span<const Vec3> points) const;
  /// vol V(r; P), exact (Steiner).
  double volume(std::span<const Vec3> points, double r) const;
  /// vol V(r(P); P): the objective with the constraints eliminated by eq. 34.
  double objective(std::span<const Vec3> points) const;

  /// Gradient of vol V(r; P): with respect to the points by central differences of the exact
  /// volume, (vol(p + h e) - vol(p - h e)) / 2h with h = kGradientStep x scale (the volume is
  /// smooth in P wherever the hull's combinatorics do not change; central differences are
  /// second-order accurate there and average the one-sided slopes across a change); with respect
  /// to r analytically.
  VolumeGradient volumeGradient(std::span<const Vec3> points, double r) const;

  static constexpr double kGradientStep = 1e-6;

 private:
  std::vector<Vec3> targets_;
  double scale_ = 0.0;
};

}  // namespace ssch::fit
