// The rounding budget: what keeps every swept volume a true superset and every reported distance a
// true lower bound although all of it is computed in doubles (see README, "Rounding").
//
// The guarantee. The inputs are taken as exact numbers: the model's doubles (points, radii, origin
// xyz and rpy, joint axes) and the joint intervals [lo, hi] (doubles). The truth is the motion
// they describe exactly: origin rotations Rz(yaw) Ry(pitch) Rx(roll) with the true sine and
// cosine, rotations about the true direction a / |a| of the axis, every angle of [lo, hi]. Each
// sweep step (eq. 18, 24-28) then outputs doubles (P', r') with
//   d(X, conv P') <= r' - r   for every exact image X of an input point, exactly,
// so V(r'; P') contains the exact swept volume of the step's double input V(r; P) (eq. 22). The
// steps chain (eq. 12): each one takes its double input as exact, so along a chain the
// guarantee composes by induction with no extra term, provided the norm bound N handed on is a
// true upper bound on the double points' norms (sweepNormBound). GJK's lower bound (eq. 14-16)
// is a true lower bound on the exact distance of the double swept volumes, and eq. 30-31 keep it
// one from cycle to cycle.
//
// Model of arithmetic (standard error analysis, Higham, "Accuracy and Stability of Numerical
// Algorithms", ch. 2-3): IEEE double, round to nearest, u = 2^-53, fl(x op y) = (x op y)(1 + d),
// |d| <= u; gamma_n = n u / (1 - n u) bounds a product of n such factors, and a dot product of
// length n satisfies |fl(x . y) - x . y| <= gamma_n |x| . |y| in any order, with or without FMA.
// libm's sin and cos are assumed accurate to 1 ulp (glibc's documented bound on x86-64), i.e. an
// absolute error <= 2u on values of magnitude <= 1. No underflow (coordinates are metres, far
// above 1e-290). Second-order terms O(u^2) are absorbed by rounding every constant up.
//
// Lemmas used below (each a few lines of the analysis above; constants in units of u):
//  (A) Applying a map, y = fl(M p + t): |y - (M p + t)| <= gamma_4 (|M|_F |p| + |t|): each row is
//      a dot product of length 4 with the term t_i 1, and || |M| |p| ||_2 <= |M|_F |p|.
//  (B) Eigen::AngleAxisd(x, a~).toRotationMatrix() with a~ = fl(a / |a|) (|a~_i - a_i/|a|| <=
//      gamma_5 |a_i|/|a|) differs from the exact rotation by x about a / |a| by at most 48 u in
//      the Frobenius norm: the terms (1-c) a a^T, c I and s [a]x carry gamma_14, 2u (cos), gamma_7
//      and 2u (sin) against unit-norm matrices. kRotation = 64 below.
//  (C) originPose (a product of three angle-axis quaternions, then Eigen's quaternion-to-matrix
//      formula) differs from the exact Rz Ry Rx by at most 330 u (quaternion error <= 24.5 u, the
//      formula is 12-Lipschitz near unit quaternions, 27 u for its own evaluation).
//      kOrigin = 384. Any origin matrix handed to the sweep must meet this bound.
//  (D) The axis projector A~ = fl(a~ a~^T) is within 12 u of a a^T / |a|^2 (Frobenius).
//  (E) rho~ = |fl(p - fl(p . a~) a~)|, the radial distance the code computes, is within 20 u |p|
//      of the exact distance of p from the axis line. kRho = 24.
//  (F) A composite map M~ = fl(O~ L~) (origin times joint map) with |O~|_F <= 1.75 differs from
//      O L by (1.75 gamma_3 + kOrigin) |L~|_F + |L~ - L|_F; with (A) the per-norm coefficient of a
//      map with |L|_F <= lambda is (1.75 gamma_3 + kOrigin + 1.75 gamma_4) lambda = kMap lambda,
//      kMap = 396.25.
//  (G) A computed angle x~ with |x~ - x| <= delta moves a point at radial distance rho by at most
//      delta rho: |R(x~) p - R(x) p| = 2 |sin((x~ - x) / 2)| rho.
//
// Cost: the budget is a few hundred ulps of the coordinates (about 1e-13 m per step at 1 m,
// about 1e-11 m at 100 m); the README states it for the sample humanoid.
//
// SSCH_ROUNDING_BUDGET=0 compiles every allowance of this file to zero (the sweep, eq. 30-31 and
// GJK's lower bound then are the plain double formulas). Only the exact rounding test builds
// that way, to show that without the budget its exact oracles find violations.
#pragma once

#include <algorithm>
#include <cmath>

#ifndef SSCH_ROUNDING_BUDGET
#define SSCH_ROUNDING_BUDGET 1
#endif

namespace ssch::rounding {

/// Unit roundoff of double, u = 2^-53 (half of DBL_EPSILON).
inline constexpr double kUnit = 0x1p-53;
/// 1 when the budget is compiled in (the default), 0 for the test build without it.
inline constexpr double kOn = SSCH_ROUNDING_BUDGET ? 1.0 : 0.0;

/// gamma_n = n u / (1 - n u).
constexpr double gamma(int n) {
  return n * kUnit / (1.0 - n * kUnit);
}

/// The lemmas' constants, in units of u.
inline constexpr double kRotation = 64.0;                          ///< (B), derived 48
inline constexpr double kOrigin = 384.0;                           ///< (C), derived 330
inline constexpr double kProjector = 12.0;                         ///< (D)
inline constexpr double kRho = 24.0;                               ///< (E), derived 20
inline constexpr double kMap = 1.75 * 3.0 + kOrigin + 1.75 * 4.0;  ///< (F), per unit of |L|_F
inline constexpr double kSqrt3 = 1.7320508075688773;

/// The budget of one sweep step, in metres: the output radius gets
///   per_norm * N + per_rho * rho + offset
/// on top of the paper's formula, N the bound on the input points' norms, rho the largest radial
/// distance (as computed), then the whole radius one final relative margin (sweepRadius).
struct SweepBudget {
  double per_norm = 0.0;
  double per_rho = 0.0;
  double offset = 0.0;
};

/// Which formula a sweep step uses (the per-operator terms differ).
enum class SweepFormula {
  kFixed,         ///< eq. 18 alone: L = I
  kPrismatic,     ///< trans1 / trans2 (eq. 27, 28): L = I, shifts along the axis
  kCirc1,         ///< eq. 24: L = (R(lo) + R(hi)) / 2, radius sin(phi) rho
  kCirc2,         ///< eq. 25: L = R(lo / hi) + f R(mid) (I - A), radius f rho
  kCircS,         ///< eq. 26: R(lo), R(hi), A + R(lo + (2s+1) da) (I - A) / cos(da)
  kCircleCentre,  ///< circ1 / circ2 beyond pi: L = A (the circle's centre), radius rho
  kCircSFull,     ///< circS beyond its range: the circumscribed regular (N+2)-gon
};

/// The budget of one step (derivation per formula in the body). `lo`, `hi`: the interval (for a
/// fixed frame 0, 0); `translation_norm`: the largest |t~| of the step's maps as computed.
inline SweepBudget sweepBudget(SweepFormula formula, double lo, double hi,
                               double translation_norm) {
  const double u = kUnit * kOn;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  const double width = std::abs(hi - lo);
  // Every map adds t~ exactly (fl(O~ 0 + t) = t for rotations) or a shift rounded below; (A)
  // adds gamma_4 |t~| when it is applied. 8 u covers it with the norm's own rounding.
  SweepBudget b{0.0, 0.0, 8.0 * u * translation_norm};
  switch (formula) {
    case SweepFormula::kFixed:
      b.per_norm = kMap * kSqrt3 * u;  // (F) with L = I, |L|_F = sqrt 3: 687 u
      break;
    case SweepFormula::kPrismatic:
      // L = I as above; the shift s = x a (x = (lo + hi) / 2, lo or hi) is fl(x~ a~) with
      // |s~ - s| <= gamma_7 |x|, then rotated by O~: (kOrigin + 1.75 gamma_4) |x|; trans1's
      // radius fl(hi - lo) / 2 may round down by u |x|.
      b.per_norm = kMap * kSqrt3 * u;
      b.offset += (7.0 + kOrigin + 7.0 + 1.0) * u * magnitude;
      break;
    case SweepFormula::kCirc1:
      // |L|_F <= sqrt 3; |L~ - L| <= kRotation + sqrt 3 u (the mean); the radius sin(phi) rho~:
      // + kRho. sin(phi~) with phi~ = fl(fl(hi - lo) / 2) is at most gamma_6 below sin(phi)
      // (phi <= pi / 2, so phi <= (pi / 2) sin phi): per rho 6 u. In all 785 u.
      b.per_norm = (kMap * kSqrt3 + kRotation + kSqrt3 + kRho) * u;
      b.per_rho = 6.0 * u;
      break;
    case SweepFormula::kCirc2:
      // |L|_F <= sqrt 3 + f sqrt 2 <= 2.44 (f <= 1/2); |L~ - L| <= kRotation (1 + f) +
      // f (2 kProjector + 12 for the products) + 3 for the sums; the radius f rho~: + kRho / 2.
      // f~ = fl(fl(1 - cos(phi~)) / 2) is within 3 u of f (absolute), in the shift and in the
      // radius: 6 u per rho; mid~ = fl(lo + phi~) is within 1.5 u (|lo| + |hi|) of lo + phi,
      // which moves the shift f R(mid) u by f times that times rho (G): per rho u (|lo| + |hi|).
      // In all 1096 u per norm.
      b.per_norm =
          (kMap * 2.44 + 1.5 * kRotation + 0.5 * (2.0 * kProjector + 12.0) + 3.0 + kRho / 2) * u;
      b.per_rho = (6.0 + std::abs(lo) + std::abs(hi)) * u;
      break;
    case SweepFormula::kCircS:
    case SweepFormula::kCircSFull:
      // |L|_F <= sqrt(1 + 2 / cos^2 da) <= 3 (da <= pi / 3); |L~ - L| <= 2 kRotation (the scale
      // times a rotation) + 3 kProjector + 22 for the products and sums. In all 1375 u per norm.
      // Per rho: 1 / cos(da~) is within 7 u relative (<= 14 u absolute) of 1 / cos(da); the
      // angle fl(lo + fl((2s+1) da~)) is within u |lo| + gamma_3 (hi - lo) + u (hi - lo) of
      // lo + (2s+1) da, and the full circle's corners fl(fl(2 pi~ k) / (N+2)) within
      // gamma_3 2 pi (19 u) of 2 pi k / (N+2), each times the scale <= 2 (G).
      b.per_norm = (kMap * 3.0 + 2.0 * kRotation + 3.0 * kProjector + 22.0) * u;
      b.per_rho = formula == SweepFormula::kCircS ? (16.0 + 2.0 * std::abs(lo) + 9.0 * width) * u
                                                  : (14.0 + 2.0 * 19.0 + 4.0) * u;
      break;
    case SweepFormula::kCircleCentre:
      b.per_norm = (kMap + kProjector + kRho) * u;  // L = A, |A|_F = 1; radius rho~: 433 u
      break;
  }
  return b;
}

/// The output radius of a sweep step: `nominal` = fl(r + c rho~ + offset) of eq. 24-28 (all
/// terms >= 0), plus the budget, times 1 + 8u: the sum of the five nonnegative terms is computed
/// within gamma_4, and fl(s (1 + 8u)) >= s (1 - gamma_4) (1 + 8u) (1 - u) >= the exact sum.
inline double sweepRadius(double nominal, const SweepBudget& budget, double norm_bound,
                          double rho) {
  const double extra = budget.per_norm * norm_bound + budget.per_rho * rho + budget.offset;
  return (nominal + extra) * (1.0 + 8.0 * kUnit * kOn);
}

/// A bound on the operator norm of a step's computed maps M~ = fl(O~ L~) from the exact gain
/// |L|_2 of its formula (1 for rotations, their mean and A; 1 + f for circ2; 1 / cos for circS):
/// |M~ - O L|_2 <= |M~ - O L|_F, which (F) bounds by less than 1400 u for every formula. (The
/// Frobenius norm would overstate a rotation's gain by sqrt 3 per step, so the norm bounds, and
/// with them this budget and GJK's allowance, would grow 3^(n/2) along a chain of n steps.)
inline double mapGainBound(double gain) {
  return gain + 2048.0 * kUnit;
}

/// A true upper bound on the norms of a step's output points, from `gain` = mapGainBound:
/// |fl(M~ p + t~)| <= |M~|_2 N + |t~| + gamma_4 (sqrt 3 |M~|_2 N + |t~|) by (A) (|M|_F <= sqrt 3
/// |M|_2), and the computed |t~| and this formula round by 3 u each, so 1 + 16 u covers it. Kept
/// when the budget is off (it is no allowance, only a bound the budget relies on).
inline double sweepNormBound(double gain, double norm_bound, double translation_norm) {
  return (1.0 + 16.0 * kUnit) * (gain * norm_bound + translation_norm);
}

/// GJK's support-plane bound (eq. 14) for the exact double point sets, |p| <= norm_a on A and
/// <= norm_b on B. The bound is w . v / |v| with w = a_i - b_j for the support points chosen in
/// floating point: each chosen point may miss the true minimiser of x . v by the rounding of two
/// dot products, 2 gamma_3 norm |v| per set; fl(a_i - b_j) (u |w|), fl(w . v) (gamma_3 |w| |v|),
/// fl(|v|) (gamma_3) and the quotient (u) add 8 u |w| <= 8 u (norm_a + norm_b), the subtraction
/// of this allowance u more: 15 u (norm_a + norm_b) in all. 32 u: margin for maxNorm's own
/// rounding when the norms are computed rather than bounded.
inline double gjkAllowance(double norm_a, double norm_b) {
  return 32.0 * kUnit * kOn * (norm_a + norm_b);
}

/// The SSCH bound of eq. 15-16 from a true lower bound `hull` on d(conv A, conv B) and
/// radii = fl(ra + rb): fl(ra + rb), fl(hull - radii) and the final subtraction each round by u
/// (hull + ra + rb) at most; 4 u (hull + radii) covers the three, so the result is <= the exact
/// hull - ra - rb (clamped at 0).
inline double lowerBoundMinusRadii(double hull, double radii) {
  return std::max(hull - radii - 4.0 * kUnit * kOn * (radii + hull), 0.0);
}

/// Delta of eq. 30 from the computed largest point move `max_move` = max fl(|fl(p - p_prev)|)
/// and the radii: the true largest move is at most max_move (1 + 5.1 u) (differences, squared
/// norm, square root; each rounds relative to its own result), r - r_prev and the sum round by u
/// of their operands each; 16 u (max_move + r + r_prev) covers them and this formula's own
/// rounding.
inline double sweepChange(double max_move, double radius, double previous_radius) {
  return std::max(max_move + (radius - previous_radius), 0.0) +
         16.0 * kUnit * kOn * (max_move + radius + previous_radius);
}

/// Eq. 31: max(D - shrink, 0) with shrink the sum of the two Deltas: the sum and the difference
/// round by at most u of their results, which are below D + shrink, so 4 u (D + shrink) keeps the
/// result below the exact eq. 31 value.
inline double shrinkBound(double bound, double shrink) {
  return std::max(bound - shrink - 4.0 * kUnit * kOn * (bound + shrink), 0.0);
}

}  // namespace ssch::rounding
