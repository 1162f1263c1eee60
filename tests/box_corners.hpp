// The 8 corners of an axis-aligned box centred at the origin, a test body whose optimal fits are
// known in closed form.
#pragma once

#include <vector>

#include "ssch/ssch.hpp"

namespace ssch::test {

/// Corner k has coordinate i at +half[i] if bit i of k is set, else at -half[i].
inline std::vector<Vec3> boxCorners(const Vec3& half) {
  std::vector<Vec3> corners;
  for (int k = 0; k < 8; ++k) {
    corners.emplace_back(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(),
                         k & 4 ? half.z() : -half.z());
  }
  return corners;
}

}  // namespace ssch::test
