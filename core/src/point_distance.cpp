#include "ssch/point_distance.hpp"

#include <algorithm>

#include "ssch/gjk.hpp"

namespace ssch {

PointDistance pointDistance(const SschView& ssch, const Vec3& x) {
  const SschView point{std::span<const Vec3>(&x, 1), 0.0};
  const SschView hull{ssch.points, 0.0};
  GjkState state;
  gjkDistance(hull, point, {}, &state);

  PointDistance pd;
  pd.count = state.simplex_size;
  pd.closest = Vec3::Zero();
  for (int k = 0; k < state.simplex_size; ++k) {
    pd.index[k] = state.index_a[k];
    pd.weight[k] = state.weight[k];
    pd.closest += state.weight[k] * ssch.points[state.index_a[k]];
  }
  const Vec3 offset = x - pd.closest;
  pd.hull_distance = offset.norm();
  if (state.simplex_size == GjkState::kMaxSimplex || pd.hull_distance == 0.0) {
    pd.hull_distance = 0.0;  // x lies in conv P
  } else {
    pd.direction = offset / pd.hull_distance;
  }
  pd.distance = pd.hull_distance - ssch.radius;
  return pd;
}

double pointDistanceGradient(const PointDistance& pd, std::span<Vec3> grad_points) {
  std::fill(grad_points.begin(), grad_points.end(), Vec3::Zero());
  for (int k = 0; k < pd.count; ++k) grad_points[pd.index[k]] -= pd.weight[k] * pd.direction;
  return -1.0;
}

}  // namespace ssch
