// GJK (ssch/gjk.hpp) against the exact oracle (oracle/exact_distance.hpp) on 240,000 seeded
// random pairs of point sets (plus 120,000 warm-started re-queries).
//
// Every pair is drawn deterministically (ssch::test::Random: doubles from raw mt19937_64 bits; no
// <random> distributions, no transcendental functions) from: 1-32 points per set; scales 1e-4,
// 1e-2, 1, 1e3 m with the sets centred anywhere within 10x the scale of the origin; six point-set
// families (uniform in a box, on a sphere, flat (exactly coplanar on an axis plane, or on a random
// plane), collinear (exactly, along an axis, or along a random line), exact duplicates, tiny
// clusters); radii 0 (half of the sets) or random up to 0.5 scale; three pair configurations:
//   * separated: a plane separates the SSCHs by 1e-3..10 scale;
//   * touching: SSCH distance +-(1e-12..1e-6) scale (a quarter negative: slight penetration),
//     made vertex to vertex, or by sliding B along the exact closest direction (any features), or
//     by a vertex shared exactly (hull distance exactly 0, optionally pushed in);
//   * overlapping: B centred within 0.3 scale of A's centre (degenerate families may still miss).
// A quarter of the pairs use a coordinate axis as the separating direction, so exactly flat sets
// meet face to face. For every pair:
//   * gjkDistance from a cold start, and the same query driven by hand with gjkBegin/gjkIterate,
//     with gjkResult checked after every iteration: the lower bound <= the exact SSCH distance and
//     the upper bound >= it, decided in exact arithmetic by the oracle (no tolerance); likewise the
//     state's hull_lower / hull_upper against the exact hull distance; no NaN; lower <= upper;
//   * at the end: converged, iterations <= cap, |upper - exact| <= 1e-9 scale, and the witness
//     points |upper| apart (within 1e-9 scale);
//   * warm start (every kWarmEvery-th pair): both sets moved by small random rigid motions
//     (rotation 2e-6..2e-2 rad, shift 1e-6..1e-2 scale), gjkBegin on the converged old state,
//     iterated by hand with the same checks against the oracle on the moved geometry; a cold query
//     on the moved geometry gives the iteration count to compare with.
// The pairs are split over six TESTs (seeds) so ctest can run them in parallel. Each prints its
// statistics; failures print a reproducer shrunk to a minimal point subset (coordinates %.17g).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "oracle/exact_distance.hpp"
#include "ssch/gjk.hpp"
#include "test_random.hpp"

namespace ssch {
namespace {

using Points = std::vector<Vec3>;

constexpr double kAccuracy = 1e-9;  // |upper - exact| <= kAccuracy * scale at convergence
constexpr int kWarmEvery = 2;       // warm-start check on every kWarmEvery-th pair
constexpr int kMaxReproducers = 3;  // shrunk reproducers printed per TEST
constexpr std::array<double, 4> kScales = {1e-4, 1e-2, 1.0, 1e3};

enum Family { kBox, kSphere, kFlat, kCollinear, kDuplicates, kClusters, kFamilyCount };
constexpr std::array<const char*, kFamilyCount> kFamilyNames = {
    "box", "sphere", "flat", "collinear", "duplicates", "clusters"};

enum Contact { kSeparated, kTouching, kOverlapping, kContactCount };
constexpr std::array<const char*, kContactCount> kContactNames = {"separated", "touching",
                                                                  "overlapping"};

// ------------------------------------------------------------------------------------------------
// Sampling. For determinism across compilers every expression draws at most one random number,
// unless the draws are the elements of a braced list (evaluated left to right); the order of
// function arguments and of the operands of + or * is unspecified.

class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : random_(seed) {}

  double unit() { return random_.unit(); }
  double uniform(double lo, double hi) { return random_.uniform(lo, hi); }
  int integer(int lo, int hi) { return random_.integer(lo, hi); }
  bool coin() { return random_.integer(0, 1) == 1; }
  Vec3 inBox(double half) { return random_.inBox(half); }
  Vec3 onSphere() { return random_.onSphere(); }

  /// Log-uniform-ish in [10^lo, 10^hi): a uniform mantissa in [1, 10) times a power of ten from a
  /// table of literals (no pow, so the values do not depend on the math library).
  double logUniform(int lo, int hi) {
    static constexpr std::array<double, 19> kPow10 = {
        1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6,
        1e-5,  1e-4,  1e-3,  1e-2,  1e-1,  1e0,   1e1,  1e2,  1e3};
    const int k = integer(lo, hi - 1);
    return uniform(1.0, 10.0) * kPow10[static_cast<std::size_t>(k + 15)];
  }

  /// A random orthonormal pair (e1, e2).
  void orthonormalPair(Vec3& e1, Vec3& e2) {
    e1 = onSphere();
    for (;;) {
      const Vec3 t = onSphere();
      const Vec3 c = e1.cross(t);
      if (c.norm() > 0.1) {
        e2 = c.normalized();
        return;
      }
    }
  }

  /// A rotation by a small angle (about 2 * `size` radians) about a random axis, from a
  /// normalised quaternion (no sin/cos).
  Eigen::Matrix3d smallRotation(double size) {
    const Vec3 v = size * onSphere();
    const double n = std::sqrt(1.0 + v.squaredNorm());
    const double w = 1.0 / n;
    const double x = v.x() / n;
    const double y = v.y() / n;
    const double z = v.z() / n;
    Eigen::Matrix3d r;
    r << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),   //
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
    return r;
  }

  /// n points of a family, around the origin, extent about `size`.
  Points family(Family f, int n, double size) {
    Points p;
    p.reserve(static_cast<std::size_t>(n));
    switch (f) {
      case kBox: {
        const Vec3 half = size * Vec3{uniform(0.05, 1.0), uniform(0.05, 1.0), uniform(0.05, 1.0)};
        for (int i = 0; i < n; ++i) p.push_back(inBox(1.0).cwiseProduct(half));
        break;
      }
      case kSphere:
        for (int i = 0; i < n; ++i) p.push_back(size * onSphere());
        break;
      case kFlat:
        if (coin()) {  // exactly coplanar: one coordinate is 0 (stays exact when translated)
          const int axis = integer(0, 2);
          for (int i = 0; i < n; ++i) {
            Vec3 q = inBox(size);
            q[axis] = 0.0;
            p.push_back(q);
          }
        } else {  // a random plane (coplanar up to rounding)
          Vec3 e1, e2;
          orthonormalPair(e1, e2);
          for (int i = 0; i < n; ++i) {
            const double x = uniform(-size, size);
            const double y = uniform(-size, size);
            p.push_back(x * e1 + y * e2);
          }
        }
        break;
      case kCollinear: {
        const Vec3 d = coin() ? Vec3::Unit(integer(0, 2)) : onSphere();
        for (int i = 0; i < n; ++i) p.push_back(uniform(-size, size) * d);
        break;
      }
      case kDuplicates: {  // 1-4 distinct points, each repeated (exact copies)
        const int distinct = integer(1, std::min(4, n));
        Points base;
        for (int i = 0; i < distinct; ++i) base.push_back(inBox(size));
        for (int i = 0; i < n; ++i) {
          p.push_back(i < distinct ? base[static_cast<std::size_t>(i)]
                                   : base[static_cast<std::size_t>(integer(0, distinct - 1))]);
        }
        for (int i = n - 1; i > 0; --i)
          std::swap(p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(integer(0, i))]);
        break;
      }
      case kClusters: {  // 1-3 clusters of radius 1e-12..1e-6 x size
        const int clusters = integer(1, 3);
        Points centre;
        for (int i = 0; i < clusters; ++i) centre.push_back(inBox(size));
        const double spread = size * logUniform(-12, -6);
        for (int i = 0; i < n; ++i) {
          const Vec3& at = centre[static_cast<std::size_t>(integer(0, clusters - 1))];
          p.push_back(at + inBox(spread));
        }
        break;
      }
      default:
        break;
    }
    return p;
  }

 private:
  test::Random random_;
};

Points translated(const Points& p, const Vec3& t) {
  Points r;
  r.reserve(p.size());
  for (const Vec3& x : p) r.push_back(x + t);
  return r;
}

Points rigidlyMoved(const Points& p, const Eigen::Matrix3d& rotation, const Vec3& translation) {
  Vec3 centre = Vec3::Zero();
  for (const Vec3& x : p) centre += x;
  centre /= static_cast<double>(p.size());
  Points r;
  r.reserve(p.size());
  for (const Vec3& x : p) r.push_back(centre + rotation * (x - centre) + translation);
  return r;
}

// ------------------------------------------------------------------------------------------------
// Cases

struct Case {
  Points a, b;
  double ra = 0.0, rb = 0.0;
  double scale = 1.0;
  Family fa = kBox, fb = kBox;
  Contact contact = kSeparated;
  bool warm = false;
  Points a_moved, b_moved;  // the warm-start geometry (same counts as a, b)
  // The motions, so a shrunk case can be moved the same way.
  Eigen::Matrix3d rot_a = Eigen::Matrix3d::Identity(), rot_b = Eigen::Matrix3d::Identity();
  Vec3 shift_a = Vec3::Zero(), shift_b = Vec3::Zero();
};

std::size_t argmaxDot(const Points& p, const Vec3& u) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i].dot(u) > p[best].dot(u)) best = i;
  }
  return best;
}

Case makeCase(Sampler& s, Contact contact, bool warm) {
  Case c;
  c.contact = contact;
  c.scale = kScales[static_cast<std::size_t>(s.integer(0, 3))];
  c.fa = static_cast<Family>(s.integer(0, kFamilyCount - 1));
  c.fb = static_cast<Family>(s.integer(0, kFamilyCount - 1));
  const int na = s.integer(1, 32);
  const int nb = s.integer(1, 32);
  const double scale = c.scale;
  c.ra = s.coin() ? 0.0 : scale * s.uniform(0.0, 0.5);
  c.rb = s.coin() ? 0.0 : scale * s.uniform(0.0, 0.5);
  const Vec3 centre_a = s.inBox(10.0 * scale);
  c.a = translated(s.family(c.fa, na, scale * s.uniform(0.2, 1.0)), centre_a);
  const Points b_local = s.family(c.fb, nb, scale * s.uniform(0.2, 1.0));

  // The separating direction: random, or (a quarter of the pairs) a coordinate axis, so that
  // exactly flat sets can meet face to face.
  Vec3 u;
  if (s.integer(0, 3) == 0) {
    const double side = s.coin() ? 1.0 : -1.0;
    u = side * Vec3::Unit(s.integer(0, 2));
  } else {
    u = s.onSphere();
  }
  Vec3 e1, e2;
  s.orthonormalPair(e1, e2);
  Vec3 lateral_dir = e1 - e1.dot(u) * u;
  lateral_dir.normalize();
  const std::size_t tip_a = argmaxDot(c.a, u);
  const std::size_t tip_b = argmaxDot(b_local, -u);
  const double top_a = c.a[tip_a].dot(u);
  const double bottom_b = b_local[tip_b].dot(u);
  switch (contact) {
    case kSeparated: {  // a plane with normal u separates the SSCHs by gap >= 1e-3 scale
      const double gap = scale * s.logUniform(-3, 1);
      const Vec3 lateral = scale * s.uniform(-1.0, 1.0) * lateral_dir;
      c.b = translated(b_local, (top_a - bottom_b + c.ra + c.rb + gap) * u + lateral);
      break;
    }
    case kTouching: {  // SSCH distance +-(1e-12..1e-6) scale (negative: a slight overlap)
      const double side = s.integer(0, 3) == 0 ? -1.0 : 1.0;
      const double delta = side * scale * s.logUniform(-12, -6);
      const double target = c.ra + c.rb + delta;  // wanted hull distance
      const int draw = s.integer(0, 5);
      const int mode = draw < 4 ? draw / 2 : draw - 2;  // 0, 1: 1/3 each; 2, 3: 1/6 each
      if (mode == 0 || (mode == 1 && target <= 0.0)) {
        // Vertex-vertex: the extreme points in +-u are put at distance `target` along u.
        c.b = translated(b_local, c.a[tip_a] - b_local[tip_b] + target * u);
      } else if (mode == 1) {
        // Any features: place B apart with a lateral offset, then slide it along the exact
        // closest direction until the hull distance is `target`.
        const Vec3 lateral = scale * s.uniform(-1.0, 1.0) * lateral_dir;
        const Points b0 =
            translated(b_local, (top_a - bottom_b + scale * s.uniform(0.1, 1.0)) * u + lateral);
        const oracle::HullDistance d0 = oracle::exactHullDistanceDetail(c.a, b0);
        const Vec3 diff = d0.closest_b - d0.closest_a;
        const Vec3 n = diff.norm() > 0.0 ? Vec3(diff.normalized()) : u;
        c.b = translated(b0, -(d0.nearest - target) * n);
      } else {
        // A shared vertex: the hulls touch exactly (hull distance exactly 0) at A's extreme
        // point in u, or (mode 3) B is also pushed into A by |delta|.
        c.b = translated(b_local, c.a[tip_a] - b_local[tip_b]);
        c.b[tip_b] = c.a[tip_a];
        if (mode == 3) {
          for (std::size_t i = 0; i < c.b.size(); ++i) {
            if (i != tip_b) c.b[i] -= std::abs(delta) * u;
          }
        }
      }
      break;
    }
    case kOverlapping:
    default:  // B centred near A's centre
      c.b = translated(b_local, centre_a + scale * s.inBox(0.3));
      break;
  }

  c.warm = warm;
  if (warm) {
    c.rot_a = s.smallRotation(s.logUniform(-6, -2));
    c.rot_b = s.smallRotation(s.logUniform(-6, -2));
    const double shift_a = scale * s.logUniform(-6, -2);
    c.shift_a = shift_a * s.onSphere();
    const double shift_b = scale * s.logUniform(-6, -2);
    c.shift_b = shift_b * s.onSphere();
  }
  return c;
}

void applyMotion(Case& c) {
  if (c.warm) {
    c.a_moved = rigidlyMoved(c.a, c.rot_a, c.shift_a);
    c.b_moved = rigidlyMoved(c.b, c.rot_b, c.shift_b);
  }
}

// ------------------------------------------------------------------------------------------------
// Checks

struct Stats {
  long pairs = 0;
  std::array<long, kFamilyCount> family{};
  long hull_queries = 0;        // radii both 0
  double max_error_hull = 0.0;  // max |upper - exact| / scale, radii 0
  double max_error_ssch = 0.0;  // same, radii subtracted (any radii)
  double max_gap = 0.0;         // max (upper - lower) / scale at the end
  std::string worst_error;      // the pair of max_error_ssch
  std::string worst_gap;        // the pair of max_gap
  int max_iterations = 0;
  long sum_iterations_cold = 0;
  long cold_queries = 0;
  long warm_queries = 0;
  long sum_iterations_warm = 0;
  long sum_iterations_cold_moved = 0;  // cold queries on the same moved geometry
  long not_converged = 0;
  long failures = 0;
  std::array<long, kFamilyCount> family_failures{};
  // Exact SSCH distance / scale of the cold queries: 0, (0, 1e-9], (1e-9, 1e-6], above 1e-6.
  std::array<long, 4> distance_class{};
  long bound_checks = 0;  // exact per-iteration bound checks made
  double oracle_seconds = 0.0;
  double gjk_seconds = 0.0;
};

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/// One line about a pair, for the statistics.
std::string summary(const Case& c, const oracle::HullDistance& exact, const char* label) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s, %s vs %s, %zu + %zu points, scale %g, hull distance %.3g scale, radii %.3g "
                "%.3g scale, %s",
                kContactNames[c.contact], kFamilyNames[c.fa], kFamilyNames[c.fb], c.a.size(),
                c.b.size(), c.scale, exact.nearest / c.scale, c.ra / c.scale, c.rb / c.scale,
                label);
  return buf;
}

struct Checker {
  const oracle::HullDistance& exact;
  double ra, rb, scale;
  const Case& kase;
  const char* label;
  Stats* stats;        // receives the statistics of `finished`; may be null
  long* bound_checks;  // counts `bounds` calls; may be null
  std::string failure;

  void fail(const std::string& what, int iteration, double value) {
    if (!failure.empty()) return;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: %s (iteration %d, value %.17g, exact hull %.17g)", label,
                  what.c_str(), iteration, value, exact.nearest);
    failure = buf;
  }

  /// The SSCH distance exactly: max(0, d - ra - rb), rounded (for the accuracy check only).
  double sschDistance() const { return std::max(0.0, exact.nearest - ra - rb); }

  /// Exact bound checks; any state and result of the pair.
  void bounds(const GjkState& st, const GjkResult& r, int iteration) {
    if (bound_checks) ++*bound_checks;
    if (std::isnan(r.lower) || std::isnan(r.upper) || std::isnan(st.hull_lower) ||
        std::isnan(st.hull_upper)) {
      fail("NaN bound", iteration, r.lower);
      return;
    }
    if (r.lower < 0.0) fail("lower < 0", iteration, r.lower);
    if (r.lower > r.upper) fail("lower > upper", iteration, r.lower);
    // lower <= max(0, d - ra - rb): trivially when lower <= 0, else lower + ra + rb <= d.
    if (r.lower > 0.0 && exact.compareSum({r.lower, ra, rb}) > 0) {
      fail("SSCH lower bound above the exact distance", iteration, r.lower);
    }
    // upper >= max(0, d - ra - rb): upper >= 0 and upper + ra + rb >= d.
    if (std::isfinite(r.upper) && exact.compareSum({r.upper, ra, rb}) < 0) {
      fail("SSCH upper bound below the exact distance", iteration, r.upper);
    }
    if (st.hull_lower > 0.0 && exact.compareSum({st.hull_lower}) > 0) {
      fail("hull_lower above the exact hull distance", iteration, st.hull_lower);
    }
    if (std::isfinite(st.hull_upper) && exact.compareSum({st.hull_upper}) < 0) {
      fail("hull_upper below the exact hull distance", iteration, st.hull_upper);
    }
  }

  /// Checks of a finished query; records statistics when `stats` is set.
  void finished(const GjkResult& r, const GjkSettings& settings) {
    if (!finite(r.closest_a) || !finite(r.closest_b) || !std::isfinite(r.upper)) {
      fail("non-finite result", r.iterations, r.upper);
    }
    if (r.iterations > settings.max_iterations) fail("iterations above the cap", r.iterations, 0);
    if (!r.converged) fail("not converged", r.iterations, r.upper - r.lower);
    const double error = std::abs(r.upper - sschDistance()) / scale;
    if (!(error <= kAccuracy)) fail("upper bound not within 1e-9 scale", r.iterations, r.upper);
    const double witness = (r.closest_b - r.closest_a).norm();
    if (!(std::abs(witness - r.upper) <= kAccuracy * scale)) {
      fail("witness points not |upper| apart", r.iterations, witness);
    }
    if (stats) {
      if (ra == 0.0 && rb == 0.0) {
        stats->max_error_hull = std::max(stats->max_error_hull, error);
      }
      if (error > stats->max_error_ssch) {
        stats->max_error_ssch = error;
        stats->worst_error = summary(kase, exact, label);
      }
      const double gap = (r.upper - r.lower) / scale;
      if (gap > stats->max_gap) {
        stats->max_gap = gap;
        stats->worst_gap = summary(kase, exact, label);
      }
      stats->max_iterations = std::max(stats->max_iterations, r.iterations);
      if (!r.converged) ++stats->not_converged;
    }
  }
};

/// Drives gjkBegin/gjkIterate by hand on `st`, checking the bounds after every step.
GjkResult drive(GjkState& st, const SschView& a, const SschView& b, const GjkSettings& settings,
                Checker& check) {
  gjkBegin(st, a, b);
  GjkResult r = gjkResult(st, a, b);
  check.bounds(st, r, 0);
  // Guard against a loop that never converges nor counts: the cap plus a margin.
  for (int step = 0; step < settings.max_iterations + 5 && !st.converged; ++step) {
    const int before = st.iterations;
    gjkIterate(st, a, b, settings);
    r = gjkResult(st, a, b);
    check.bounds(st, r, st.iterations);
    if (st.iterations == before && !st.converged) {
      check.fail("gjkIterate made no progress", st.iterations, 0);
      break;
    }
  }
  return r;
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

/// All checks of one case; returns the first failure ("" if none).
std::string checkCase(const Case& c, Stats* stats) {
  const GjkSettings settings;
  long* bound_checks = stats ? &stats->bound_checks : nullptr;
  const SschView va{c.a, c.ra};
  const SschView vb{c.b, c.rb};
  auto t0 = std::chrono::steady_clock::now();
  const oracle::HullDistance exact = oracle::exactHullDistanceDetail(c.a, c.b);
  if (stats) stats->oracle_seconds += seconds(t0);

  // gjkDistance from a cold start (the statistics are taken from it).
  Checker check{exact, c.ra, c.rb, c.scale, c, "cold gjkDistance", stats, bound_checks, {}};
  t0 = std::chrono::steady_clock::now();
  const GjkResult direct = gjkDistance(va, vb, settings);
  if (stats) stats->gjk_seconds += seconds(t0);
  check.finished(direct, settings);
  if (!check.failure.empty()) return check.failure;

  // The same query by hand, every iteration checked.
  check.label = "cold gjkBegin/gjkIterate";
  check.stats = nullptr;
  GjkState st;
  const GjkResult cold = drive(st, va, vb, settings, check);
  check.finished(cold, settings);
  if (!check.failure.empty()) return check.failure;
  if (stats) {
    stats->sum_iterations_cold += direct.iterations;
    ++stats->cold_queries;
    // The class of the exact SSCH distance, decided exactly: is d - ra - rb > t scale?
    int cls = 0;
    for (const double t : {0.0, 1e-9, 1e-6}) {
      if (exact.compareSum({t * c.scale, c.ra, c.rb}) < 0) ++cls;
    }
    ++stats->distance_class[static_cast<std::size_t>(cls)];
  }
  if (!c.warm) return {};

  // Warm start on the moved geometry from the converged state, every iteration checked.
  const SschView wa{c.a_moved, c.ra};
  const SschView wb{c.b_moved, c.rb};
  t0 = std::chrono::steady_clock::now();
  const oracle::HullDistance moved = oracle::exactHullDistanceDetail(c.a_moved, c.b_moved);
  if (stats) stats->oracle_seconds += seconds(t0);
  Checker warm_check{moved, c.ra, c.rb, c.scale, c, "warm start", stats, bound_checks, {}};
  const GjkResult warm = drive(st, wa, wb, settings, warm_check);
  warm_check.finished(warm, settings);
  if (!warm_check.failure.empty()) return warm_check.failure;
  // Cold on the moved geometry, for the iteration comparison.
  warm_check.label = "cold on the moved geometry";
  warm_check.stats = nullptr;
  const GjkResult cold_moved = gjkDistance(wa, wb, settings);
  warm_check.finished(cold_moved, settings);
  if (!warm_check.failure.empty()) return warm_check.failure;
  if (stats) {
    ++stats->warm_queries;
    stats->sum_iterations_warm += warm.iterations;
    stats->sum_iterations_cold_moved += cold_moved.iterations;
  }
  return {};
}

/// Greedily removes points while the case still fails.
Case shrink(Case c) {
  bool progress = true;
  while (progress) {
    progress = false;
    for (int set = 0; set < 2; ++set) {
      Points& p = set == 0 ? c.a : c.b;
      for (std::size_t i = 0; p.size() > 1 && i < p.size();) {
        Case trial = c;
        Points& q = set == 0 ? trial.a : trial.b;
        q.erase(q.begin() + static_cast<std::ptrdiff_t>(i));
        applyMotion(trial);
        if (!checkCase(trial, nullptr).empty()) {
          c = trial;
          progress = true;
        } else {
          ++i;
        }
      }
    }
  }
  return c;
}

std::string describe(const char* name, const Points& p, double r) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "  radius %.17g\n", r);
  std::string s = std::string(name) + ":\n" + buf;
  for (const Vec3& x : p) {
    std::snprintf(buf, sizeof buf, "  {%.17g, %.17g, %.17g},\n", x.x(), x.y(), x.z());
    s += buf;
  }
  return s;
}

void reportFailure(const Case& original) {
  const Case c = shrink(original);
  std::string text = "GJK failure (" + std::string(kContactNames[c.contact]) + ", " +
                     kFamilyNames[c.fa] + " vs " + kFamilyNames[c.fb] + ", scale " +
                     std::to_string(c.scale) + "): " + checkCase(c, nullptr) + "\n";
  text += describe("A", c.a, c.ra) + describe("B", c.b, c.rb);
  if (c.warm) {
    text += describe("A moved (warm start)", c.a_moved, c.ra);
    text += describe("B moved (warm start)", c.b_moved, c.rb);
  }
  ADD_FAILURE() << text;
}

void runCampaign(Contact contact, std::uint64_t seed, int pairs) {
  Sampler sampler(seed);
  Stats stats;
  const auto start = std::chrono::steady_clock::now();
  int reproducers = 0;
  for (int k = 0; k < pairs; ++k) {
    Case c = makeCase(sampler, contact, k % kWarmEvery == 0);
    applyMotion(c);
    ++stats.pairs;
    ++stats.family[c.fa];
    ++stats.family[c.fb];
    if (c.ra == 0.0 && c.rb == 0.0) ++stats.hull_queries;
    std::string failure;
    try {
      failure = checkCase(c, &stats);
    } catch (const std::exception& e) {  // an oracle error: report the case as it is
      ++stats.failures;
      ++stats.family_failures[c.fa];
      ++stats.family_failures[c.fb];
      ADD_FAILURE() << "exception " << e.what() << " on\n"
                    << describe("A", c.a, c.ra) << describe("B", c.b, c.rb)
                    << (c.warm ? describe("A moved", c.a_moved, c.ra) +
                                     describe("B moved", c.b_moved, c.rb)
                               : std::string());
      continue;
    }
    if (!failure.empty()) {
      ++stats.failures;
      ++stats.family_failures[c.fa];
      ++stats.family_failures[c.fb];
      if (reproducers < kMaxReproducers) {
        ++reproducers;
        reportFailure(c);
      }
    }
  }
  const double total = seconds(start);

  std::printf(
      "[gjk_exact] %s, seed %llu: %ld pairs (%ld with radii 0), %.1f s "
      "(oracle %.1f s, gjk %.3f s)\n",
      kContactNames[contact], static_cast<unsigned long long>(seed), stats.pairs,
      stats.hull_queries, total, stats.oracle_seconds, stats.gjk_seconds);
  std::printf(
      "[gjk_exact]   exact SSCH distance / scale: 0: %ld, (0, 1e-9]: %ld, (1e-9, 1e-6]: %ld, "
      "> 1e-6: %ld\n",
      stats.distance_class[0], stats.distance_class[1], stats.distance_class[2],
      stats.distance_class[3]);
  std::printf("[gjk_exact]   sets per family:");
  for (int f = 0; f < kFamilyCount; ++f) std::printf(" %s %ld", kFamilyNames[f], stats.family[f]);
  std::printf(
      "\n[gjk_exact]   max |upper - exact| / scale: hull (r = 0) %.3g, SSCH %.3g; "
      "max (upper - lower) / scale %.3g\n",
      stats.max_error_hull, stats.max_error_ssch, stats.max_gap);
  std::printf("[gjk_exact]   max error at: %s\n[gjk_exact]   max gap at: %s\n",
              stats.worst_error.c_str(), stats.worst_gap.c_str());
  std::printf(
      "[gjk_exact]   iterations: max %d, mean cold %.3f; warm start %ld queries: mean "
      "warm %.3f vs cold %.3f on the same geometry\n",
      stats.max_iterations,
      static_cast<double>(stats.sum_iterations_cold) /
          static_cast<double>(std::max(1L, stats.cold_queries)),
      stats.warm_queries,
      static_cast<double>(stats.sum_iterations_warm) /
          static_cast<double>(std::max(1L, stats.warm_queries)),
      static_cast<double>(stats.sum_iterations_cold_moved) /
          static_cast<double>(std::max(1L, stats.warm_queries)));
  std::printf(
      "[gjk_exact]   exact per-iteration bound checks %ld, not converged %ld, failing "
      "pairs %ld\n",
      stats.bound_checks, stats.not_converged, stats.failures);
  if (stats.failures > 0) {
    std::printf("[gjk_exact]   sets of failing pairs per family:");
    for (int f = 0; f < kFamilyCount; ++f) {
      std::printf(" %s %ld", kFamilyNames[f], stats.family_failures[f]);
    }
    std::printf("\n");
  }
  EXPECT_EQ(stats.failures, 0);
  EXPECT_EQ(stats.pairs, pairs);
}

// 6 x 40,000 = 240,000 pairs (each TEST about 3-4 s in Release).
constexpr int kPairsPerTest = 40000;

TEST(GjkExact, Separated1) {
  runCampaign(kSeparated, 0x5eed0001, kPairsPerTest);
}
TEST(GjkExact, Separated2) {
  runCampaign(kSeparated, 0x5eed0002, kPairsPerTest);
}
TEST(GjkExact, Touching1) {
  runCampaign(kTouching, 0x5eed0003, kPairsPerTest);
}
TEST(GjkExact, Touching2) {
  runCampaign(kTouching, 0x5eed0004, kPairsPerTest);
}
TEST(GjkExact, Overlapping1) {
  runCampaign(kOverlapping, 0x5eed0005, kPairsPerTest);
}
TEST(GjkExact, Overlapping2) {
  runCampaign(kOverlapping, 0x5eed0006, kPairsPerTest);
}

}  // namespace
}  // namespace ssch
