// Distance from a point to an SSCH, with its gradient with respect to the SSCH's generating points
// and radius. The fitter's constraints (paper eq. 33) are exactly these distances.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "ssch/ssch.hpp"

namespace ssch {

struct PointDistance {
  /// d(x, conv P) - r: positive outside the SSCH, <= 0 inside it. Inside conv P it is -r.
  double distance = 0.0;
  double hull_distance = 0.0;     ///< d(x, conv P) >= 0
  Vec3 closest = Vec3::Zero();    ///< closest point of conv P to x
  Vec3 direction = Vec3::Zero();  ///< unit (x - closest), zero when x lies in conv P
  /// The closest point is sum_k weight[k] * P[index[k]] over k < count (barycentric weights).
  int count = 0;
  std::array<std::uint32_t, 4> index{};
  std::array<double, 4> weight{};
};

/// Distance of `x` to `ssch`, to GJK precision.
PointDistance pointDistance(const SschView& ssch, const Vec3& x);

/// Writes the gradient of `pd.distance` into `grad_points` (one entry per generating point; all
/// others zero) and returns the derivative with respect to the radius (always -1).
/// d distance / d p_i = -weight_i * direction, because moving P[i] by dp moves the closest point by
/// weight_i * dp and the distance changes by -direction . (weight_i dp) (envelope theorem).
/// At points inside conv P the gradient with respect to the points is zero.
double pointDistanceGradient(const PointDistance& pd, std::span<Vec3> grad_points);

}  // namespace ssch
