// Certified containment and distance checks for tests, independent of ssch's geometry code.
//
// What is certified. A test point is given as a double source point p and a sequence of affine
// maps x -> L x + t whose entries are doubles (rotation matrices the TEST builds with its own
// code, e.g. Eigen::AngleAxisd, translations, products of a double angle and a double axis). The
// point meant is the EXACT image X = M_k(... M_1(p)) of p under these double maps, evaluated
// without rounding. (The double rotation matrices differ from true rotations by a few ulp; the
// code under test claims to contain the exact swept volume of its double inputs up to its own
// rounding allowance, which is much larger than that difference, so the test maps stand in for
// the true motion.)
//
//   certifyContainment proves  d(X, conv H) <= r_out - r_in  (exactly, for the double hull points
//     H and the double radii), i.e. that X + ball(r_in) lies in V(r_out; H). The proof is a convex
//     combination c = sum w_k H_k (w_k >= 0, normalised exactly) with |X - c| <= r_out - r_in.
//     The weights may come from anywhere (the caller passes a candidate, e.g. from
//     ssch::pointDistance); only the verification matters. Verification is a filtered exact
//     decision: first interval arithmetic (CGAL::Interval_nt with directed rounding, a rigorous
//     enclosure of every exact quantity), and only if that cannot decide, exact rational
//     arithmetic (CGAL::Gmpq) on p, the maps, the weights and the hull. If the candidate fails
//     (e.g. GJK's barycentric weights on a nearly flat simplex are off by far more than the
//     budget), a second, independent witness search in long double supplies new weights,
//     verified the same way: the projection of X onto every face of the candidate simplex and onto
//     every simplex of up to 4 of the 8 hull points nearest to X. As the last resort CGAL's exact
//     Polytope_distance_d (exact_distance.hpp) gives d(x, conv H) exactly for the double
//     approximation x of X, and d(X, conv H) <= d(x, conv H) + |x - X| with the rigorous bound on
//     |x - X| decides. Only if all of these fail is the check failed.
//
//   certifyDistanceBound proves  bound <= max(0, d(conv A, conv B) - ra - rb)  for the exact
//     images of two point sets. First a separating direction v (any hint) gives the rigorous
//     lower bound d >= (min_b v.b - max_a v.a) / |v| in interval arithmetic; if that does not
//     suffice, CGAL's exact Polytope_distance_d (exact_distance.hpp) decides on the double
//     approximations of the points, with each point's rigorous rounding error added to the bound.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ssch::oracle {

/// x -> linear * x + translation, with double entries taken as exact numbers.
struct AffineMap {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

/// A rigorous enclosure of one exact image point: lower <= X <= upper componentwise; `approx` is
/// the plain double evaluation and `error` an upper bound on |approx - X|.
struct PointEnclosure {
  Eigen::Vector3d approx = Eigen::Vector3d::Zero();
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();
  double error = 0.0;
};

/// Source points and the maps applied to them so far (shared by all points), with an interval
/// enclosure of every exact image kept up to date map by map.
class MappedPoints {
 public:
  explicit MappedPoints(std::vector<Eigen::Vector3d> sources);
  void apply(const AffineMap& map);
  std::size_t size() const { return points_.size(); }
  const PointEnclosure& point(std::size_t i) const { return points_[i]; }
  const std::vector<Eigen::Vector3d>& sources() const { return sources_; }
  const std::vector<AffineMap>& maps() const { return maps_; }

 private:
  std::vector<Eigen::Vector3d> sources_;
  std::vector<AffineMap> maps_;
  std::vector<PointEnclosure> points_;
};

enum class CertificateStage {
  kFailed,         ///< no certificate found
  kFilter,         ///< candidate weights, decided by interval arithmetic
  kExact,          ///< candidate weights, decided by exact rationals
  kWitnessFilter,  ///< weights of the long double simplex search, interval arithmetic
  kWitnessExact,   ///< weights of the long double simplex search, exact rationals
  kExactDistance,  ///< CGAL's exact distance of the double approximation plus its error bound
};

struct ContainmentCertificate {
  CertificateStage stage = CertificateStage::kFailed;
  /// |approx - c| in double for the certificate used (or the best one tried): an estimate of an
  /// upper bound on d(X, conv H); `distance / budget` is the slack ratio.
  double distance = 0.0;
  double budget = 0.0;  ///< r_out - r_in in double
  bool ok() const { return stage != CertificateStage::kFailed; }
};

/// Proves d(X_i, conv hull) <= r_out - r_in for point i of `points` (see the file comment).
/// `index` / `weight` are the candidate convex combination (negative weights count as 0).
ContainmentCertificate certifyContainment(const MappedPoints& points, std::size_t i,
                                          std::span<const Eigen::Vector3d> hull, double r_out,
                                          double r_in, std::span<const std::uint32_t> index,
                                          std::span<const double> weight);

struct DistanceCertificate {
  bool proven = false;
  bool used_exact = false;  ///< the separating-direction filter did not suffice
};

/// Proves bound <= max(0, d(conv A, conv B) - ra - rb) for the exact points enclosed by `a` and
/// `b` (see the file comment). `direction` is a hint from A towards B (any vector; zero is fine).
DistanceCertificate certifyDistanceBound(std::span<const PointEnclosure> a,
                                         std::span<const PointEnclosure> b, double bound, double ra,
                                         double rb, const Eigen::Vector3d& direction);

/// The witness search: among the projections (in long double) of x onto the affine hulls of the
/// given subsets' simplices (every non-empty subset of `seed` and of the `nearest` hull points
/// closest to x, up to 4 points each) whose barycentric weights are >= 0, the closest one's
/// weights (one per hull point).
std::vector<double> simplexSearchWeights(std::span<const Eigen::Vector3d> hull,
                                         const Eigen::Vector3d& x,
                                         std::span<const std::uint32_t> seed, int nearest);

/// The case as text, every number with %.17g: the source point, the maps, the hull, the radii.
std::string describeContainmentCase(const MappedPoints& points, std::size_t i,
                                    std::span<const Eigen::Vector3d> hull, double r_out,
                                    double r_in);

}  // namespace ssch::oracle
