#include "ssch/fit/fit_objective.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "ssch/fit/radius.hpp"
#include "ssch/support_mesh.hpp"

namespace ssch::fit {

FitObjective::FitObjective(std::vector<Vec3> targets, VolumeMode mode)
    : targets_(std::move(targets)), mode_(mode) {
  if (targets_.empty()) throw std::invalid_argument("FitObjective: no target points");
  Vec3 lo = targets_.front();
  Vec3 hi = targets_.front();
  for (const Vec3& p : targets_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  scale_ = (hi - lo).norm();
}

double FitObjective::radius(std::span<const Vec3> points) const {
  return enclosingRadius(points, targets_);
}

double FitObjective::volume(std::span<const Vec3> points, double r) const {
  if (mode_ == VolumeMode::kSupportGrid) return enclosedVolume(supportMesh({points, r}));  // eq. 32
  return measure({points, r}).volume;
}

double FitObjective::objective(std::span<const Vec3> points) const {
  return volume(points, radius(points));
}

VolumeGradient FitObjective::volumeGradient(std::span<const Vec3> points, double r,
                                            double h) const {
  VolumeGradient gradient;
  gradient.points.assign(points.size(), Vec3::Zero());
  if (mode_ == VolumeMode::kExact) {
    gradient.radius = measure({points, r}).area;
  } else {
    const double lo = std::max(r - h, 0.0);
    gradient.radius = (volume(points, r + h) - volume(points, lo)) / (r + h - lo);
  }
  std::vector<Vec3> moved(points.begin(), points.end());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double plus = points[i][k] + h;
      const double minus = points[i][k] - h;
      moved[i][k] = plus;
      const double up = volume(moved, r);
      moved[i][k] = minus;
      const double down = volume(moved, r);
      moved[i][k] = points[i][k];
      gradient.points[i][k] = (up - down) / (plus - minus);
    }
  }
  return gradient;
}

VolumeGradient FitObjective::volumeGradient(std::span<const Vec3> points, double r) const {
  return volumeGradient(points, r, kGradientStep * scale_);
}

}  // namespace ssch::fit
