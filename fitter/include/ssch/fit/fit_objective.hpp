// The fitting problem of one body (paper Sec. V-B): over n generating points P and a radius r,
//
//   minimise vol V(r; P)   subject to   r >= d(p*_j, V(0; P)) for every hull vertex p*_j (eq. 33).
//
// The volume is exact by default (Steiner's formula, core's ssch::measure):
//   vol V(r; P) = V + S r + M r^2 + 4/3 pi r^3,
// with V, S, M the volume, area and mean curvature integral of conv P. VolumeMode::kSupportGrid
// uses the paper's estimate instead: the volume enclosed by the support-point mesh of eq. 32
// (core's supportMesh, a latitude/longitude grid of 24 x 48 directions), which is what the paper
// minimises; it lies below the exact volume, so it only serves to reproduce the paper (the fitter
// reports the exact volume in either mode). With r at its smallest feasible value (eq. 34) the
// problem is the unconstrained  min_P vol V(r(P); P); the optimizers still see every constraint
// of eq. 33 separately (slp_optimizer.hpp, nlopt_optimizer.hpp).
#pragma once

#include <span>
#include <vector>

#include "ssch/ssch.hpp"
#include "ssch/volume.hpp"

namespace ssch::fit {

enum class VolumeMode {
  kExact,        ///< Steiner's formula
  kSupportGrid,  ///< the paper's eq. 32 estimate
};

struct VolumeGradient {
  std::vector<Vec3> points;  ///< d vol / d p_i at fixed r
  double radius = 0.0;       ///< d vol / d r at fixed P
};

/// The outcome of a local optimizer run (SLP or NLopt) from one start.
struct LocalResult {
  std::vector<Vec3> points;
  double radius = 0.0;  ///< r(P) of eq. 34 (GJK precision; validation.hpp makes it exact)
  double volume = 0.0;  ///< the objective's volume at (points, radius)
  int iterations = 0;   ///< SLP iterations, or NLopt objective evaluations
  int lp_failures = 0;  ///< SLP iterations whose LP lp_solve could not solve (treated as no step)
  bool converged = false;  ///< stopped by a tolerance, not by the iteration cap
};

class FitObjective {
 public:
  /// `targets` are the hull vertices p*_j; at least one.
  explicit FitObjective(std::vector<Vec3> targets, VolumeMode mode = VolumeMode::kExact);

  std::span<const Vec3> targets() const { return targets_; }
  VolumeMode mode() const { return mode_; }
  /// Diagonal of the targets' bounding box: the length scale for steps and tolerances.
  double scale() const { return scale_; }

  /// r(P) of eq. 34.
  double radius(std::span<const Vec3> points) const;
  /// vol V(r; P) in the objective's mode. Nondecreasing in r in both modes.
  double volume(std::span<const Vec3> points, double r) const;
  /// vol V(r(P); P): the objective with the constraints eliminated by eq. 34.
  double objective(std::span<const Vec3> points) const;

  /// Gradient of vol V(r; P) by central differences with step `h`:
  /// (vol(p + h e) - vol(p - h e)) / 2h for every coordinate of every point (the volume is smooth
  /// in P wherever the hull's combinatorics do not change; central differences are second-order
  /// accurate there and average the one-sided slopes across a change). With respect to r
  /// analytically in the exact mode (the surface area S + 2 M r + 4 pi r^2), by central
  /// differences in the support-grid mode.
  VolumeGradient volumeGradient(std::span<const Vec3> points, double r, double h) const;
  /// With h = kGradientStep x scale: close to the derivative itself.
  VolumeGradient volumeGradient(std::span<const Vec3> points, double r) const;

  static constexpr double kGradientStep = 1e-6;

 private:
  std::vector<Vec3> targets_;
  VolumeMode mode_;
  double scale_ = 0.0;
};

}  // namespace ssch::fit
