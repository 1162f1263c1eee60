// Sweep operators, eq. 18 and 24-28, each written as affine maps of the input points.
//
// With A = a a^T the projection on the axis, R(x) the rotation about a by x and (O, t) the fixed
// origin, an input point p has axial part A p and radial part (I - A) p, and:
//   circ1  (eq. 24)  O (R(lo) + R(hi)) / 2 p + t                       r' = r + sin(phi) rho_max
//   circ2  (eq. 25)  O (R(lo) + f R(mid) (I - A)) p + t, same with hi   r' = r + f rho_max
//   circS  (eq. 26)  O R(lo) p + t, O R(hi) p + t,
//                    O (A + (1 / cos da) R(lo + (2s+1) da) (I - A)) p + t, s < N
//   trans1 (eq. 27)  O p + O (lo + hi) / 2 a + t                        r' = r + (hi - lo) / 2
//   trans2 (eq. 28)  O p + O lo a + t, O p + O hi a + t
// with phi = (hi - lo) / 2, f = (1 - cos phi) / 2, mid = lo + phi, da = (hi - lo) / (2N).
// Full-circle bounds (interval too wide): circ1 and circ2 map every point to its circle's centre
// O A p + t with r' = r + rho_max; circS uses the regular (N+2)-gon around the circle,
// O (A + (1 / cos(pi / (N+2))) R(2 pi k / (N+2)) (I - A)) p + t.
//
// FLOPs: 70 per rotation matrix and 45 per 3x3 product while preparing a joint (once per cycle);
// per input point 14 (rho) and per output point 18 (one affine map).
#include "ssch/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace ssch {
namespace {

using Matrix3 = Eigen::Matrix3d;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr std::uint64_t kFlopsRotationMatrix = 70;
constexpr std::uint64_t kFlopsMatrixProduct = 45;
constexpr std::uint64_t kFlopsRho = 14;
constexpr std::uint64_t kFlopsAffinePoint = 18;

Matrix3 rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

void setMap(JointSweep& s, int k, const Pose& origin, const Matrix3& linear, const Vec3& shift) {
  s.linear[k] = origin.linear() * linear;
  s.translation[k] = origin.linear() * shift + origin.translation();
  s.translation_norm = std::max(s.translation_norm, s.translation[k].norm());
  s.linear_norm = std::max(s.linear_norm, s.linear[k].norm());
}

}  // namespace

int sweepMultiplier(const SweepOperator& op) {
  switch (op.kind) {
    case SweepOperator::Kind::kCirc1:
    case SweepOperator::Kind::kTrans1:
      return 1;
    case SweepOperator::Kind::kCirc2:
    case SweepOperator::Kind::kTrans2:
      return 2;
    case SweepOperator::Kind::kCircS:
      return op.segments + 2;
  }
  return 1;
}

JointSweep prepareFixed(const Pose& origin) {
  JointSweep s;
  setMap(s, 0, origin, Matrix3::Identity(), Vec3::Zero());
  return s;
}

JointSweep prepareJointSweep(const Joint& joint, const Interval& interval, const Pose& origin,
                             std::uint64_t& flops) {
  using Kind = SweepOperator::Kind;
  JointSweep s;
  s.count = sweepMultiplier(joint.sweep);
  s.axis = joint.axis.normalized();
  const double lo = interval.lo;
  const double hi = interval.hi;
  const Vec3 zero = Vec3::Zero();
  const Matrix3 identity = Matrix3::Identity();
  flops += s.count * kFlopsMatrixProduct;
  if (joint.type == JointType::kPrismatic) {
    if (joint.sweep.kind == Kind::kTrans1) {
      setMap(s, 0, origin, identity, 0.5 * (lo + hi) * s.axis);
      s.radius_offset = 0.5 * (hi - lo);
    } else {
      setMap(s, 0, origin, identity, lo * s.axis);
      setMap(s, 1, origin, identity, hi * s.axis);
    }
    return s;
  }
  const Matrix3 axial = s.axis * s.axis.transpose();
  const Matrix3 radial = identity - axial;
  const double width = hi - lo;
  const double phi = 0.5 * width;
  switch (joint.sweep.kind) {
    case Kind::kCirc1:
    case Kind::kCirc2: {
      s.full_circle = !(width < std::numbers::pi);
      if (s.full_circle) {
        for (int k = 0; k < s.count; ++k) setMap(s, k, origin, axial, zero);
        s.radius_per_rho = 1.0;
        break;
      }
      const Matrix3 r_lo = rotation(s.axis, lo);
      const Matrix3 r_hi = rotation(s.axis, hi);
      flops += 2 * kFlopsRotationMatrix;
      if (joint.sweep.kind == Kind::kCirc1) {
        setMap(s, 0, origin, 0.5 * (r_lo + r_hi), zero);  // eq. 24
        s.radius_per_rho = std::sin(phi);
      } else {
        const double f = 0.5 * (1.0 - std::cos(phi));  // eq. 25
        const Matrix3 shift = f * rotation(s.axis, lo + phi) * radial;
        flops += kFlopsRotationMatrix + kFlopsMatrixProduct;
        setMap(s, 0, origin, r_lo + shift, zero);
        setMap(s, 1, origin, r_hi + shift, zero);
        s.radius_per_rho = f;
      }
      break;
    }
    case Kind::kCircS: {
      const int segments = joint.sweep.segments;
      const double step = width / (2.0 * segments);  // eq. 26: Delta alpha
      s.full_circle = !(step <= std::numbers::pi / 3.0);
      if (s.full_circle) {
        const int corners = segments + 2;
        const double scale = 1.0 / std::cos(std::numbers::pi / corners);
        for (int k = 0; k < corners; ++k) {
          setMap(s, k, origin,
                 axial + scale * rotation(s.axis, 2.0 * std::numbers::pi * k / corners) * radial,
                 zero);
        }
      } else {
        setMap(s, 0, origin, rotation(s.axis, lo), zero);
        setMap(s, 1, origin, rotation(s.axis, hi), zero);
        const double scale = 1.0 / std::cos(step);
        for (int k = 0; k < segments; ++k) {
          setMap(s, 2 + k, origin,
                 axial + scale * rotation(s.axis, lo + (2 * k + 1) * step) * radial, zero);
        }
      }
      flops += (segments + 2) * (kFlopsRotationMatrix + kFlopsMatrixProduct);
      break;
    }
    default:
      break;
  }
  return s;
}

SweepOutput applySweep(const JointSweep& s, std::span<const Vec3> points, double radius,
                       double norm_bound, std::span<Vec3> out, std::uint64_t& flops) {
  const std::size_t n = points.size();
  const int m = s.count;
  double max_rho2 = 0.0;
  for (std::size_t l = 0; l < n; ++l) {
    const Vec3& p = points[l];
    // rho from the radial part itself: |p|^2 - (p . a)^2 would cancel for points near the axis.
    max_rho2 = std::max(max_rho2, (p - p.dot(s.axis) * s.axis).squaredNorm());
    for (int k = 0; k < m; ++k) out[l * m + k] = s.linear[k] * p + s.translation[k];
  }
  flops += n * (kFlopsRho + m * kFlopsAffinePoint);
  const double rho = std::sqrt(max_rho2);
  const double radius_out = radius + s.radius_per_rho * rho + s.radius_offset;
  SweepOutput result;
  // Rounding allowance: the maps' entries carry a few eps from the rotations and products, the
  // transforms and rho a few eps |p| more; 32 eps per magnitude covers them, so the output
  // contains the exact swept volume of the double inputs (see sweep.hpp).
  result.radius =
      radius_out + 32.0 * kEpsilon * (norm_bound + s.translation_norm + radius + radius_out);
  // |M p + t| <= |M|_F |p| + |t|; the factor covers the rounding of the bound itself.
  result.norm_bound = (1.0 + 8.0 * kEpsilon) * (s.linear_norm * norm_bound + s.translation_norm);
  return result;
}

}  // namespace ssch
