// Exact distances for points that are not doubles (e.g. images under exact rational rotations),
// for tests; the exact GJK of exact_distance.cpp on CGAL::Gmpzf coordinates. Nothing here uses
// ssch's own geometry code.
#pragma once

#include <CGAL/Gmpzf.h>

#include <array>
#include <vector>

namespace ssch::oracle {

/// A point with exact coordinates (a Gmpzf is an integer times a power of two).
using ExactPoint = std::array<CGAL::Gmpzf, 3>;

/// The exact d^2 = num / den of a hull distance (den > 0).
struct ExactSquaredDistance {
  CGAL::Gmpzf num;
  CGAL::Gmpzf den;
};

/// Exact d(conv a, conv b)^2 for non-empty exact point sets: exact GJK started from the simplex
/// of a double GJK on the rounded points, certified as in exactHullDistance. Throws
/// std::logic_error if exact GJK does not certify within its step limit (not seen in use).
ExactSquaredDistance exactSquaredHullDistance(const std::vector<ExactPoint>& a,
                                              const std::vector<ExactPoint>& b);

}  // namespace ssch::oracle
