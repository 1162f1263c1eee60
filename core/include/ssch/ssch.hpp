// Sphere swept convex hull (SSCH): V(r; P) = conv P + {b : |b| <= r} (paper eq. 13).
//
// Two types. `SschView` is a non-owning view (pointer, count, radius): every algorithm in core
// takes one, so the real-time checker can keep all its swept volumes in buffers it allocated once.
// `Ssch` owns its points and is what models, the fitter and tests build; it validates untrusted
// data when constructed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace ssch {

using Vec3 = Eigen::Vector3d;

/// Raised for bad input data (files, untrusted numbers). The message is one line and names the
/// place of the problem; command-line tools print it and exit with code 2.
class InputError : public std::runtime_error {
 public:
  /// A NUL byte in `message` (quoted hostile input) becomes the four characters "\x00": what()
  /// is a C string, so the message would end there.
  explicit InputError(const std::string& message) : std::runtime_error(withoutNul(message)) {}
  explicit InputError(const char* message) : std::runtime_error(message) {}

 private:
  static std::string withoutNul(std::string message) {
    for (std::size_t at = message.find('\0'); at != std::string::npos;
         at = message.find('\0', at + 4)) {
      message.replace(at, 1, "\\x00");
    }
    return message;
  }
};

/// A non-owning view of an SSCH. `points` must stay valid while the view is used.
struct SschView {
  std::span<const Vec3> points;  ///< generating points, at least one
  double radius = 0.0;           ///< buffer radius r >= 0
};

/// An SSCH that owns its generating points.
class Ssch {
 public:
  /// A single point at the origin with radius 0.
  Ssch() : points_{Vec3::Zero()} {}

  /// Builds and validates: at least one point, all coordinates finite, radius finite and >= 0.
  /// Throws InputError naming `context` (e.g. "model.json: /bodies/3") on violation.
  Ssch(std::vector<Vec3> points, double radius, const std::string& context = "SSCH");

  const std::vector<Vec3>& points() const { return points_; }
  double radius() const { return radius_; }
  std::size_t size() const { return points_.size(); }
  SschView view() const { return {points_, radius_}; }

 private:
  std::vector<Vec3> points_;
  double radius_ = 0.0;
};

namespace detail {
/// The two implementations supportIndex chooses from (exposed for the test that compares them):
/// two-lane SSE2 code, the x86-64 baseline, and four-lane AVX2 code, which supportIndex uses when
/// hasAvx2(). Both return exactly what a single scan returns (supportIndex, below);
/// supportIndexAvx2 must only be called when hasAvx2() (elsewhere than on x86-64 it is the
/// baseline).
std::size_t supportIndexBaseline(std::span<const Vec3> points, const Vec3& direction);
std::size_t supportIndexAvx2(std::span<const Vec3> points, const Vec3& direction);

/// The two scans of one GJK iteration (supportIndices, below) in one call: `a` is
/// supportIndex(points_a, -direction), `b` is supportIndex(points_b, direction).
struct SupportPair {
  std::size_t a;
  std::size_t b;
};
SupportPair supportPairBaseline(std::span<const Vec3> points_a, std::span<const Vec3> points_b,
                                const Vec3& direction);
SupportPair supportPairAvx2(std::span<const Vec3> points_a, std::span<const Vec3> points_b,
                            const Vec3& direction);

/// Whether the CPU has AVX2. A load and a test: libgcc's constructor fills in the CPU model
/// before any other static initializer runs, so no initialization or guard is needed here.
inline bool hasAvx2() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}
}  // namespace detail

/// Index of the generating point maximising p . direction (ties: the lowest index).
/// The support point of V(r; P) in a unit direction n is p[supportIndex(P, n)] + r n (eq. 32).
/// Inline: GJK calls it twice per iteration, and the choice is one flag test.
inline std::size_t supportIndex(std::span<const Vec3> points, const Vec3& direction) {
  return detail::hasAvx2() ? detail::supportIndexAvx2(points, direction)
                           : detail::supportIndexBaseline(points, direction);
}

/// supportIndex(points_a, -direction) and supportIndex(points_b, direction), the two scans of a GJK
/// iteration on A - B (eq. 14), in one call: GJK_r runs them hundreds of times per real-time
/// cycle, and two calls, each with its own direction in memory, cost about 16 instructions more
/// per iteration (callgrind; a scan of 16 points is about 125).
inline detail::SupportPair supportIndices(std::span<const Vec3> points_a,
                                          std::span<const Vec3> points_b, const Vec3& direction) {
  return detail::hasAvx2() ? detail::supportPairAvx2(points_a, points_b, direction)
                           : detail::supportPairBaseline(points_a, points_b, direction);
}

/// Support point of the SSCH in `direction` (need not be unit; zero gives the point itself).
Vec3 supportPoint(const SschView& ssch, const Vec3& direction);

}  // namespace ssch
