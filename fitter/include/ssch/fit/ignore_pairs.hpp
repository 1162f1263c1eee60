// The pairs ssch-fit marks as ignored in a robot model, each with its reason:
//   "adjacent"                       bodies on the same frame, or on frames that are parent and
//                                    child (after fixed joints are merged): neighbours touch at
//                                    their joint by construction;
//   "overlap at zero configuration"  any other pair whose fitted SSCHs are not proven apart at
//                                    q = 0 clamped into each joint's limits (core's GJK lower
//                                    bound <= 0); such a pair would brake the robot everywhere.
// Pairs are listed in body order, the adjacent ones first.
#pragma once

#include <vector>

#include "ssch/model.hpp"

namespace ssch::fit {

inline constexpr const char* kAdjacentReason = "adjacent";
inline constexpr const char* kOverlapReason = "overlap at zero configuration";

/// The zero configuration: one value per independent joint, 0 clamped into [lower, upper]
/// (continuous joints: 0).
std::vector<double> zeroConfiguration(const Model& model);

/// `model` must pass validateModel (its ignore pairs are not read).
std::vector<IgnorePair> defaultIgnorePairs(const Model& model);

}  // namespace ssch::fit
