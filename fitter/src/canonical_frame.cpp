#include "ssch/fit/canonical_frame.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ssch::fit {
namespace {

/// Near ties of the farthest-point rules: distances within this (relative) are equal, since
/// rounding of the input rotation alone moves them by about 1e-16.
constexpr double kTie = 1e-9;

/// `axis` with its sign chosen so that sum_j ((p_j - origin) . axis)^3 >= 0. Points of a
/// reflection-symmetric body give a sum of rounding size; then either sign is a symmetry.
Vec3 signedByThirdMoment(const Vec3& axis, const Vec3& origin, std::span<const Vec3> points) {
  double moment = 0.0;
  for (const Vec3& p : points) moment += std::pow((p - origin).dot(axis), 3);
  return moment < 0.0 ? Vec3(-axis) : axis;
}

/// The frame [a, u, a x u] of the degenerate cases (see the header): u towards the point
/// farthest from the line origin + t a.
Eigen::Matrix3d completeAround(const Vec3& a, const Vec3& origin, std::span<const Vec3> points,
                               double scale) {
  Vec3 u = Vec3::Zero();
  double farthest = -1.0;
  double along = 0.0;
  for (const Vec3& p : points) {
    const Vec3 d = p - origin;
    const Vec3 w = d - d.dot(a) * a;
    const double distance = w.norm();
    const bool tie = std::abs(distance - farthest) <= kTie * std::max(distance, farthest);
    if ((!tie && distance > farthest) || (tie && d.dot(a) > along)) {
      farthest = distance;
      along = d.dot(a);
      u = w;
    }
  }
  Eigen::Matrix3d axes;
  axes.row(0) = a.transpose();
  if (!(farthest > kTie * scale)) {  // all on the line: any perpendicular pair
    const Vec3 helper = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    u = a.cross(helper);
  }
  u.normalize();
  axes.row(1) = u.transpose();
  axes.row(2) = signedByThirdMoment(a.cross(u).normalized(), origin, points).transpose();
  return axes;
}

}  // namespace

CanonicalFrame canonicalFrame(std::span<const Vec3> points) {
  if (points.empty()) throw std::invalid_argument("canonicalFrame: no points");
  CanonicalFrame frame;
  for (const Vec3& p : points) frame.origin += p;
  frame.origin /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double scale = 0.0;
  for (const Vec3& p : points) {
    covariance += (p - frame.origin) * (p - frame.origin).transpose();
    scale = std::max(scale, (p - frame.origin).norm());
  }
  if (!(scale > 0.0)) return frame;  // a single point: any frame
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Vec3 lambda = solver.eigenvalues();  // increasing
  const Eigen::Matrix3d vectors = solver.eigenvectors();
  const double gap = kDegenerateGap * std::max(lambda[2], 0.0);
  const bool low_pair = lambda[1] - lambda[0] <= gap;
  const bool high_pair = lambda[2] - lambda[1] <= gap;
  if (!low_pair && !high_pair) {
    for (int k = 0; k < 3; ++k) {  // the longest axis first
      frame.axes.row(k) = signedByThirdMoment(vectors.col(2 - k), frame.origin, points).transpose();
    }
    return frame;
  }
  Vec3 a;
  if (low_pair && high_pair) {  // isotropic: towards the farthest point (the first of near ties)
    const Vec3* far = &points.front();
    for (const Vec3& p : points) {
      if ((p - frame.origin).norm() > (1.0 + kTie) * (*far - frame.origin).norm()) far = &p;
    }
    a = (*far - frame.origin).normalized();
  } else {
    a = signedByThirdMoment(vectors.col(low_pair ? 2 : 0), frame.origin, points);
  }
  frame.axes = completeAround(a, frame.origin, points, scale);
  return frame;
}

std::vector<Vec3> canonicalPoints(const CanonicalFrame& frame, std::span<const Vec3> points) {
  std::vector<Vec3> result;
  result.reserve(points.size());
  double largest = 0.0;
  for (const Vec3& p : points) {
    result.push_back(frame.toFrame(p));
    largest = std::max(largest, result.back().cwiseAbs().maxCoeff());
  }
  if (!(largest > 0.0)) return {Vec3::Zero()};
  // A power of two, so that snapping is exact arithmetic: q = round(x / quantum) * quantum.
  const double quantum = std::ldexp(1.0, std::ilogb(largest) + 1 - kSnapBits);
  for (Vec3& q : result) {
    for (int i = 0; i < 3; ++i) q[i] = std::nearbyint(q[i] / quantum) * quantum;
  }
  std::sort(result.begin(), result.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  result.erase(std::unique(result.begin(), result.end()), result.end());
  return result;
}

}  // namespace ssch::fit
