#include "ssch/fit/initial_guess.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>
#include <utility>

#include "ssch/fit/radius.hpp"

namespace ssch::fit {
namespace {

constexpr int kChunk = 8;  ///< restarts per work item; fixed, so chunks do not depend on threads
constexpr double kInf = std::numeric_limits<double>::infinity();

/// About the radius at which steinerVolume(hull, r) reaches `bound` (Newton from above on the
/// convex, increasing cubic). Only a hint for abandoning restarts early; the decision itself is
/// made on the volume.
double radiusAtVolume(const SschMeasures& hull, double bound) {
  if (!std::isfinite(bound)) return kInf;
  const double c = 4.0 / 3.0 * std::numbers::pi;
  double r = std::cbrt(std::max(bound, 0.0) / c);
  for (int k = 0; k < 30; ++k) {
    const double f = steinerVolume(hull, r) - bound;
    const double df = hull.hull_area + r * (2.0 * hull.mean_curvature + r * 3.0 * c);
    if (!(f > 0.0) || !(df > 0.0)) break;
    const double next = r - f / df;
    if (!(next < r)) break;
    r = std::max(next, 0.0);
  }
  return r;
}

struct Candidate {
  double volume = kInf;
  double radius = 0.0;
  int restart = -1;
};

bool better(const Candidate& a, const Candidate& b) {
  return a.volume != b.volume ? a.volume < b.volume : a.restart < b.restart;
}

/// The best `keep` candidates with distinct picks, best first. Inserting in any order gives the
/// same content: the per-pick minima are kept, and a pick dropped from the list can only come
/// back with a better candidate.
class Leaders {
 public:
  Leaders(int keep, int n, const std::vector<std::uint32_t>& picks)
      : keep_(keep), n_(n), picks_(picks) {}

  void insert(const Candidate& c) {
    for (auto it = list_.begin(); it != list_.end(); ++it) {
      if (samePick(it->restart, c.restart)) {
        if (!better(c, *it)) return;
        list_.erase(it);
        break;
      }
    }
    list_.insert(std::upper_bound(list_.begin(), list_.end(), c, better), c);
    if (static_cast<int>(list_.size()) > keep_) list_.pop_back();
  }

  /// Restarts with a larger volume cannot enter the list.
  double bound() const {
    return static_cast<int>(list_.size()) < keep_ ? kInf : list_.back().volume;
  }
  const std::vector<Candidate>& list() const { return list_; }

 private:
  bool samePick(int a, int b) const {
    return std::equal(picks_.begin() + static_cast<std::size_t>(a) * n_,
                      picks_.begin() + static_cast<std::size_t>(a + 1) * n_,
                      picks_.begin() + static_cast<std::size_t>(b) * n_);
  }

  int keep_;
  int n_;
  const std::vector<std::uint32_t>& picks_;
  std::vector<Candidate> list_;
};

/// Rows: the axes of CGAL's optimal oriented bounding box of `targets` (its rotation into the
/// box's frame). The seed is fixed, so the box is deterministic.
Eigen::Matrix3d obbAxes(std::span<const Vec3> targets) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Kernel::Point_3> points;
  points.reserve(targets.size());
  for (const Vec3& p : targets) points.emplace_back(p.x(), p.y(), p.z());
  CGAL::Aff_transformation_3<Kernel> rotation;
  // The targets are hull vertices already: no second hull (which flat bodies would not have).
  CGAL::oriented_bounding_box(points, rotation,
                              CGAL::parameters::use_convex_hull(false).random_seed(1));
  Eigen::Matrix3d axes;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) axes(i, j) = CGAL::to_double(rotation.m(i, j));
  }
  return axes;
}

/// `points` followed by exact copies of its first ones up to n, so conv P stays what the starts
/// span (points spaced along it would be coplanar or collinear only up to rounding).
std::vector<Vec3> padded(std::vector<Vec3> points, int n) {
  for (std::size_t k = 0; points.size() < static_cast<std::size_t>(n); ++k) {
    points.push_back(points[k]);
  }
  return points;
}

/// The start of boxStarts in the frame whose rows are `axes` (orthonormal).
std::vector<Vec3> boxPoints(std::span<const Vec3> targets, const Eigen::Matrix3d& axes, int n) {
  Vec3 lo = Vec3::Constant(kInf);
  Vec3 hi = Vec3::Constant(-kInf);
  for (const Vec3& p : targets) {
    const Vec3 q = axes * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec3 centre = axes.transpose() * (0.5 * (lo + hi));
  std::array<int, 3> order{0, 1, 2};  // axes by decreasing extent; ties by index
  std::stable_sort(order.begin(), order.end(),
                   [&](int i, int j) { return hi[i] - lo[i] > hi[j] - lo[j]; });
  std::array<Vec3, 3> half;  // the half-extents as vectors, longest first
  for (int k = 0; k < 3; ++k) {
    half[k] = 0.5 * (hi[order[k]] - lo[order[k]]) * axes.row(order[k]).transpose();
  }
  const int axes_used = n >= 8 ? 3 : n >= 4 ? 2 : n >= 2 ? 1 : 0;
  std::vector<Vec3> points;
  for (int corner = 0; corner < (1 << axes_used); ++corner) {
    Vec3 p = centre;
    for (int k = 0; k < axes_used; ++k) p += (corner >> k & 1) ? half[k] : Vec3(-half[k]);
    points.push_back(p);
  }
  return padded(std::move(points), n);
}

/// The frustum start of boxStarts in the frame whose rows are `axes`, with axis `height` as its
/// axis: the bounding rectangle (in the other two axes) of the targets on the top face, at the
/// top, and that of the targets on the bottom face, at the bottom; with `segments`, each
/// rectangle's mid-segment along its longer side instead (a wedge or a tetrahedron, for n = 4).
/// Empty if both rectangles are the targets' whole bounding rectangle: a box-like body, which the
/// box starts cover (at n >= 8 the frustum would be the box itself).
std::vector<Vec3> frustumPoints(std::span<const Vec3> targets, const Eigen::Matrix3d& axes,
                                int height, bool segments) {
  std::vector<Vec3> local;  // the targets in the frame
  local.reserve(targets.size());
  Vec3 lo = Vec3::Constant(kInf);
  Vec3 hi = Vec3::Constant(-kInf);
  for (const Vec3& p : targets) {
    local.push_back(axes * p);
    lo = lo.cwiseMin(local.back());
    hi = hi.cwiseMax(local.back());
  }
  // A face is the targets within 1e-3 of the extent of its plane: CAD faces are flat to rounding.
  const Vec3 tolerance = 1e-3 * (hi - lo);
  const int u = (height + 1) % 3;
  const int v = (height + 2) % 3;
  std::vector<Vec3> points;
  bool box = true;
  for (const double level : {hi[height], lo[height]}) {
    Vec3 face_lo = Vec3::Constant(kInf);
    Vec3 face_hi = Vec3::Constant(-kInf);
    for (const Vec3& q : local) {
      if (std::abs(q[height] - level) > tolerance[height]) continue;
      face_lo = face_lo.cwiseMin(q);
      face_hi = face_hi.cwiseMax(q);
    }
    for (const int k : {u, v}) {
      box = box && face_lo[k] - lo[k] <= tolerance[k] && hi[k] - face_hi[k] <= tolerance[k];
    }
    if (segments) {
      const bool along_u = face_hi[u] - face_lo[u] >= face_hi[v] - face_lo[v];
      for (int end = 0; end < 2; ++end) {
        Vec3 q;
        q[height] = level;
        q[u] = along_u ? (end ? face_hi[u] : face_lo[u]) : 0.5 * (face_lo[u] + face_hi[u]);
        q[v] = !along_u ? (end ? face_hi[v] : face_lo[v]) : 0.5 * (face_lo[v] + face_hi[v]);
        points.push_back(axes.transpose() * q);
      }
      continue;
    }
    for (int corner = 0; corner < 4; ++corner) {
      Vec3 q;
      q[height] = level;
      q[u] = (corner & 1) ? face_hi[u] : face_lo[u];
      q[v] = (corner & 2) ? face_hi[v] : face_lo[v];
      points.push_back(axes.transpose() * q);
    }
  }
  if (box) points.clear();
  return points;
}

Vec3 centroidOf(std::span<const Vec3> targets) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& q : targets) sum += q;
  return sum / static_cast<double>(targets.size());
}

}  // namespace

std::vector<Eigen::Matrix3d> boxFrames(std::span<const Vec3> targets) {
  std::vector<Eigen::Matrix3d> frames;
  // CGAL's OBB needs at least 4 points; with fewer the other frame does.
  if (targets.size() >= 4) frames.push_back(obbAxes(targets));
  frames.push_back(Eigen::Matrix3d::Identity());
  return frames;
}

std::vector<InitialGuess> boxStarts(const FitObjective& objective, int points,
                                    std::span<const Eigen::Matrix3d> frames) {
  const std::span<const Vec3> targets = objective.targets();
  if (points < 1) throw std::invalid_argument("boxStarts: need n >= 1");
  const int skipped = kBoxFrames - static_cast<int>(frames.size());  // no OBB: 1
  std::vector<InitialGuess> guesses;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    InitialGuess guess;
    guess.restart = kBoxStart - static_cast<int>(f) - skipped;
    guess.points = boxPoints(targets, frames[f], points);
    const bool repeated = std::any_of(guesses.begin(), guesses.end(), [&](const InitialGuess& g) {
      return std::is_permutation(g.points.begin(), g.points.end(), guess.points.begin());
    });
    if (repeated) continue;
    guess.radius = objective.radius(guess.points);
    guess.volume = objective.volume(guess.points, guess.radius);
    guesses.push_back(std::move(guess));
  }
  if ((points == 4 || points >= 8) && !frames.empty()) {
    for (int height = 0; height < 3; ++height) {
      InitialGuess guess;
      guess.restart = kFrustumStart - 3 * skipped - height;
      guess.points = frustumPoints(targets, frames.front(), height, points == 4);
      if (guess.points.empty()) continue;
      guess.points = padded(std::move(guess.points), points);
      guess.radius = objective.radius(guess.points);
      guess.volume = objective.volume(guess.points, guess.radius);
      guesses.push_back(std::move(guess));
    }
  }
  return guesses;
}

std::uint64_t uniformBelow(std::mt19937_64& engine, std::uint64_t k) {
  // 2^64 mod k values at the bottom are rejected, so every residue is equally likely.
  const std::uint64_t reject = (0 - k) % k;
  for (;;) {
    const std::uint64_t x = engine();
    if (x >= reject) return x % k;
  }
}

std::vector<std::uint32_t> randomPicks(std::size_t m, int n, int restarts, std::uint64_t seed) {
  if (n < 1 || static_cast<std::size_t>(n) > m) {
    throw std::invalid_argument("randomPicks: need 1 <= n <= m");
  }
  std::mt19937_64 engine(seed);
  std::vector<std::uint32_t> picks;
  picks.reserve(static_cast<std::size_t>(restarts) * n);
  for (int k = 0; k < restarts; ++k) {
    const std::size_t first = picks.size();
    while (picks.size() < first + n) {
      const auto index = static_cast<std::uint32_t>(uniformBelow(engine, m));
      if (std::find(picks.begin() + first, picks.end(), index) == picks.end()) {
        picks.push_back(index);
      }
    }
    std::sort(picks.begin() + first, picks.end());
  }
  return picks;
}

InitialGuess greedyInitialGuess(const FitObjective& objective, int points) {
  const std::span<const Vec3> targets = objective.targets();
  if (points < 1 || static_cast<std::size_t>(points) > targets.size()) {
    throw std::invalid_argument("greedyInitialGuess: need 1 <= n <= targets");
  }
  const Vec3 centroid = centroidOf(targets);
  std::size_t first = 0;
  for (std::size_t j = 1; j < targets.size(); ++j) {
    if ((targets[j] - centroid).squaredNorm() > (targets[first] - centroid).squaredNorm())
      first = j;
  }
  InitialGuess guess;
  guess.restart = kGreedyStart;
  guess.points.push_back(targets[first]);
  std::vector<double> d(targets.size());
  while (guess.points.size() < static_cast<std::size_t>(points)) {
    double largest = 0.0;
    for (std::size_t j = 0; j < targets.size(); ++j) {
      d[j] = hullDistance(guess.points, targets[j]);
      largest = std::max(largest, d[j]);
    }
    if (!(largest > 0.0)) break;  // every target is covered: fewer points suffice
    // Distances are often tied along a face or an edge of the body (the distance to a plane is
    // affine); among the (nearly) farthest, take the one farthest from the centroid, a corner.
    std::size_t farthest = targets.size();
    for (std::size_t j = 0; j < targets.size(); ++j) {
      if (d[j] < largest * (1.0 - 1e-9)) continue;
      if (farthest == targets.size() ||
          (targets[j] - centroid).squaredNorm() > (targets[farthest] - centroid).squaredNorm()) {
        farthest = j;
      }
    }
    guess.points.push_back(targets[farthest]);
  }
  // Pad with further distinct targets if the hull was covered early (the caller asked for n).
  for (std::size_t j = 0; guess.points.size() < static_cast<std::size_t>(points); ++j) {
    if (std::find(guess.points.begin(), guess.points.end(), targets[j]) == guess.points.end()) {
      guess.points.push_back(targets[j]);
    }
  }
  guess.radius = objective.radius(guess.points);
  guess.volume = objective.volume(guess.points, guess.radius);
  return guess;
}

std::vector<InitialGuess> randomInitialGuesses(const FitObjective& objective,
                                               const InitialGuessOptions& options,
                                               const RestartProgress& progress) {
  const std::span<const Vec3> targets = objective.targets();
  const int n = options.points;
  const int restarts = std::max(options.restarts, 1);
  const int first = std::clamp(options.first_restart, 0, restarts - 1);
  const std::vector<std::uint32_t> picks = randomPicks(targets.size(), n, restarts, options.seed);
  const Vec3 centroid = centroidOf(targets);
  // Point i of restart k; at contraction 1 exactly the hull vertex (no rounding).
  auto pickPoint = [&](int k, int i) -> Vec3 {
    const Vec3& q = targets[picks[static_cast<std::size_t>(k) * n + i]];
    return options.contraction == 1.0 ? q : Vec3(centroid + options.contraction * (q - centroid));
  };

  const int chunks = (restarts - first + kChunk - 1) / kChunk;
  Leaders leaders(std::max(options.keep, 1), n, picks);
  std::mutex leaders_mutex;
  std::atomic<double> bound(kInf);  // leaders.bound(), readable without the lock
  std::atomic<int> next_chunk(0);
  int done = 0;
  std::exception_ptr failure;

  auto work = [&] {
    std::vector<Vec3> points(n);
    FarTargets far;  // per thread: only affects how early restarts are dropped
    try {
      for (int chunk; (chunk = next_chunk.fetch_add(1)) < chunks;) {
        const int begin = first + chunk * kChunk;
        const int end = std::min(restarts, begin + kChunk);
        for (int k = begin; k < end; ++k) {
          for (int i = 0; i < n; ++i) points[i] = pickPoint(k, i);
          Candidate candidate{kInf, 0.0, k};
          if (objective.mode() == VolumeMode::kExact) {
            const SschMeasures hull = measure({points, 0.0});
            const double limit = bound.load(std::memory_order_relaxed);
            if (steinerVolume(hull, 0.0) > limit) continue;
            const BoundedRadius bounded =
                enclosingRadiusBounded(points, targets, radiusAtVolume(hull, limit), far);
            if (steinerVolume(hull, bounded.radius) > limit) continue;  // r(P) is not smaller
            // The limit is only a hint at the volume's bound: an early stop may still be below it.
            const double r = bounded.complete ? bounded.radius : enclosingRadius(points, targets);
            candidate.volume = steinerVolume(hull, r);
            candidate.radius = r;
          } else {  // the paper's estimate (eq. 32): no shortcut, every restart is evaluated
            candidate.radius = enclosingRadius(points, targets);
            candidate.volume = objective.volume(points, candidate.radius);
          }
          const std::lock_guard lock(leaders_mutex);
          leaders.insert(candidate);
          bound.store(leaders.bound(), std::memory_order_relaxed);
        }
        const std::lock_guard lock(leaders_mutex);
        done += end - begin;
        if (progress && !failure) progress(done, restarts - first);
      }
    } catch (...) {
      const std::lock_guard lock(leaders_mutex);
      if (!failure) failure = std::current_exception();
      next_chunk.store(chunks);
    }
  };

  const int threads = std::clamp(options.threads, 1, chunks);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);

  std::vector<InitialGuess> guesses;
  for (const Candidate& c : leaders.list()) {
    InitialGuess guess;
    guess.restart = c.restart;
    guess.radius = c.radius;
    guess.volume = c.volume;
    guess.contraction = options.contraction;
    for (int i = 0; i < n; ++i) guess.points.push_back(pickPoint(c.restart, i));
    guesses.push_back(std::move(guess));
  }
  if (guesses.empty()) throw std::logic_error("randomInitialGuesses: no restart finished");
  return guesses;
}

}  // namespace ssch::fit
