#include "ssch/fit/fitter.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <span>
#include <stdexcept>
#include <thread>

#include "ssch/fit/canonical_frame.hpp"
#include "ssch/fit/fit_cost.hpp"
#include "ssch/fit/fit_objective.hpp"
#include "ssch/fit/initial_guess.hpp"
#include "ssch/fit/refinement.hpp"
#include "ssch/fit/validation.hpp"
#include "ssch/utf8.hpp"
#include "ssch/volume.hpp"

namespace ssch::fit {

std::string optimizerName(Optimizer optimizer) {
  switch (optimizer) {
    case Optimizer::kSlp:
      return "slp";
    case Optimizer::kNloptSlsqp:
      return nloptName(NloptAlgorithm::kSlsqp);
    case Optimizer::kNloptMma:
      return nloptName(NloptAlgorithm::kMma);
    case Optimizer::kNloptCobyla:
      return nloptName(NloptAlgorithm::kCobyla);
  }
  throw std::invalid_argument("unknown optimizer");
}

Optimizer parseOptimizer(const std::string& name) {
  for (Optimizer o :
       {Optimizer::kSlp, Optimizer::kNloptSlsqp, Optimizer::kNloptMma, Optimizer::kNloptCobyla}) {
    if (optimizerName(o) == name) return o;
  }
  throw std::invalid_argument("unknown optimizer '" + name +
                              "' (slp, nlopt-slsqp, nlopt-mma, nlopt-cobyla)");
}

namespace {

/// One local optimization from `start` with the optimizer the options choose.
LocalResult optimizeLocally(const FitObjective& objective, const std::vector<Vec3>& start,
                            const FitOptions& options, const std::function<void(int)>& progress) {
  NloptOptions nlopt = options.nlopt;
  switch (options.optimizer) {
    case Optimizer::kSlp: {
      SlpOptions slp = options.slp;
      slp.on_iteration = progress;
      return optimizeSlp(objective, start, slp);
    }
    case Optimizer::kNloptSlsqp:
      nlopt.algorithm = NloptAlgorithm::kSlsqp;
      break;
    case Optimizer::kNloptMma:
      nlopt.algorithm = NloptAlgorithm::kMma;
      break;
    case Optimizer::kNloptCobyla:
      nlopt.algorithm = NloptAlgorithm::kCobyla;
      break;
  }
  return optimizeNlopt(objective, start, nlopt);
}

/// A local optimization from every start, on up to `threads` threads. Each run is deterministic
/// and the results are in start order, so what a caller picks from them does not depend on the
/// threads. A result never has a larger volume than its start (the optimizers only descend; this
/// makes sure). `progress(share)` (if set) gets the fraction of the iteration budget used.
std::vector<LocalResult> optimizeStarts(const FitObjective& objective,
                                        const std::vector<InitialGuess>& starts,
                                        const FitOptions& options, int threads,
                                        const std::function<void(double)>& progress) {
  std::vector<LocalResult> results(starts.size());
  std::vector<int> iterations(starts.size(), 0);
  std::mutex mutex;
  std::atomic<std::size_t> next(0);
  std::exception_ptr failure;
  auto work = [&] {
    try {
      for (std::size_t k; (k = next.fetch_add(1)) < starts.size();) {
        std::function<void(int)> on_iteration;
        if (progress) {
          on_iteration = [&, k](int iteration) {
            const std::lock_guard lock(mutex);
            iterations[k] = iteration;
            int sum = 0;
            for (int it : iterations) sum += it;
            progress(static_cast<double>(sum) / (static_cast<double>(starts.size()) *
                                                 std::max(1, options.slp.max_iterations)));
          };
        }
        results[k] = optimizeLocally(objective, starts[k].points, options, on_iteration);
        // A run that converged has used its share, though not its whole iteration budget (and
        // NLopt's runs report no iterations).
        if (on_iteration) on_iteration(std::max(1, options.slp.max_iterations));
        if (!(results[k].volume <= starts[k].volume)) {
          results[k].points = starts[k].points;
          results[k].radius = starts[k].radius;
          results[k].volume = starts[k].volume;
        }
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
      next.store(starts.size());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(threads, static_cast<int>(starts.size())); ++t) {
    pool.emplace_back(work);
  }
  work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

/// The refinement's share of a fit's time, for the progress bar only. Measured on the 19 links of
/// panda and ur5 (1000 restarts, one thread, CPU time with and without the 2 rounds): a median of
/// 25 % at n = 8 (6 to 38 %) and 17 % at n = 4 (9 to 31 %).
constexpr double kRefineShare = 0.25;

/// A local optimization's result and the start it came from.
struct Found {
  LocalResult best;
  InitialGuess start;
};

/// The search at n points: per block of kRestartBlock restarts, the best local optimization from
/// that block's random starts and from the greedy and `extra` starts (which every block shares).
struct Search {
  std::vector<Found> blocks;  ///< in block order
  double initial_volume;      ///< of the best random pick
  int starts = 0;             ///< local optimizations run

  /// The smallest block result; ties: the earlier block.
  const Found& best() const {
    std::size_t best = 0;
    for (std::size_t b = 1; b < blocks.size(); ++b) {
      if (blocks[b].best.volume < blocks[best].best.volume) best = b;
    }
    return blocks[best];
  }
};

/// The refinement of `best` (refinement.hpp) with the options' rounds and seed, its candidates
/// optimized like the search's starts. `report` gets the fraction of the rounds done.
Refined refineSearch(const FitObjective& objective, const FitOptions& options,
                     const LocalResult& best, const std::function<void(double)>& report) {
  RefineOptions refine_options;
  refine_options.rounds = options.refine_rounds;
  refine_options.seed = options.seed;
  int rounds_done = 0;  // refine() optimizes one batch a round
  auto batch = [&](const std::vector<std::vector<Vec3>>& points) {
    std::vector<InitialGuess> starts(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      starts[k].points = points[k];
      starts[k].radius = objective.radius(points[k]);
      starts[k].volume = objective.volume(points[k], starts[k].radius);
    }
    std::vector<LocalResult> results =
        optimizeStarts(objective, starts, options, resolvedThreads(options.threads),
                       [&](double f) { report((rounds_done + f) / options.refine_rounds); });
    ++rounds_done;
    return results;
  };
  return refine(objective, best, refine_options, batch);
}

Search searchPoints(const FitObjective& objective, const FitOptions& options, int n,
                    std::vector<InitialGuess> extra, const std::function<void(double)>& report) {
  // Shares of a block's time, for the progress bar only: the picks (the random ones, then as much
  // work again for the contracted ones), then the local optimizations.
  constexpr double kPicksShare = 0.4;
  const double random_share = options.contracted_starts ? kPicksShare / 2 : kPicksShare;
  const int threads = resolvedThreads(options.threads);
  const int restarts = std::max(options.restarts, 1);
  const int blocks = (restarts + kRestartBlock - 1) / kRestartBlock;
  std::vector<InitialGuess> shared;
  if (options.greedy_start) shared.push_back(greedyInitialGuess(objective, n));
  for (InitialGuess& guess : extra) shared.push_back(std::move(guess));

  InitialGuessOptions guess_options;
  guess_options.points = n;
  guess_options.seed = options.seed;
  guess_options.threads = threads;
  guess_options.keep = std::max(options.slp_starts, 1);
  Search search{{}, 0.0, 0};
  std::vector<LocalResult> shared_results;
  for (int b = 0; b < blocks; ++b) {
    auto report_block = [&](double within) { report((b + within) / blocks); };
    guess_options.first_restart = b * kRestartBlock;
    guess_options.restarts = std::min(restarts, (b + 1) * kRestartBlock);
    std::vector<InitialGuess> guesses = randomInitialGuesses(
        objective, guess_options,
        [&](int done, int total) { report_block(random_share * done / total); });
    search.initial_volume =
        b == 0 ? guesses.front().volume : std::min(search.initial_volume, guesses.front().volume);
    if (options.contracted_starts) {
      InitialGuessOptions contracted = guess_options;
      contracted.contraction = kContraction;
      contracted.keep = kContractedStarts;
      std::vector<InitialGuess> moved =
          randomInitialGuesses(objective, contracted, [&](int done, int total) {
            report_block(random_share + (kPicksShare - random_share) * done / total);
          });
      for (InitialGuess& guess : moved) guesses.push_back(std::move(guess));
    }
    const std::size_t randoms = guesses.size();
    // The shared starts run once, with the first block's (in one batch, for the threads).
    if (b == 0) guesses.insert(guesses.end(), shared.begin(), shared.end());
    std::vector<LocalResult> results =
        optimizeStarts(objective, guesses, options, threads,
                       [&](double f) { report_block(kPicksShare + (1.0 - kPicksShare) * f); });
    search.starts += static_cast<int>(results.size());
    if (b == 0) {
      shared_results.assign(results.begin() + static_cast<std::ptrdiff_t>(randoms), results.end());
    } else {
      guesses.insert(guesses.end(), shared.begin(), shared.end());
      results.insert(results.end(), shared_results.begin(), shared_results.end());
    }
    std::size_t best = 0;  // ties: the earlier start
    for (std::size_t k = 1; k < results.size(); ++k) {
      if (results[k].volume < results[best].volume) best = k;
    }
    search.blocks.push_back({results[best], guesses[best]});
    report_block(1.0);
  }
  return search;
}

Search bestSearch(const FitObjective& objective, const FitOptions& options, int n,
                  const std::function<void(double)>& report, const std::vector<Vec3>* fewer_fit,
                  std::span<const Eigen::Matrix3d> frames);

/// The m of the fewer-points start at n points (below): 1 for n = 2, 2 for n >= 3.
int fewerPoints(int n) {
  return n == 2 ? 1 : 2;
}

/// The starts from fewer points (an extension of the paper): the best fit at m = 1 (the sphere)
/// for n = 2, at m = 2 (the capsule) for n >= 3, found by the same search as fitBody at m, with
/// its points repeated to n (exact copies, so conv P is exactly that point or segment: points
/// spaced along a segment would be collinear only up to rounding). The start has that fit's
/// volume and the local optimizers only descend (searchPoints), so the fit at n is never larger
/// than the fitter's own sphere and capsule: fit(n >= 3) <= fit(2) <= fit(1), by construction.
/// At n = 2 the sphere's centre is also split into a short segment (1e-3 x the scale) along each
/// principal axis: at two coincident points the distance gradients all go to one of them, so the
/// LP sees no way to stretch the sphere symmetrically and the SLP stays there. Measured: random
/// picks of two corners of ur5's ee_link (a cube) end at its circumscribed sphere, 3.08% above the
/// optimal capsule, and so does the doubled sphere; the split one reaches the optimal capsule
/// (fit_capsule_test). Without the capsule start, 3 of 48 robot links came out above the optimal
/// capsule at n = 3. `fewer_fit`, if set, is that fit's points, already found (--points auto fits
/// every n in turn); it is what the search here would find, so passing it changes no bit.
/// `frames` are boxFrames of the targets, for the box starts of that search; `report` gets the
/// fraction of that search done.
std::vector<InitialGuess> fewerPointsStarts(const FitObjective& objective,
                                            const FitOptions& options, int n,
                                            const std::vector<Vec3>* fewer_fit,
                                            std::span<const Eigen::Matrix3d> frames,
                                            const std::function<void(double)>& report) {
  const int m = fewerPoints(n);
  const std::vector<Vec3> fewer =
      fewer_fit ? *fewer_fit
                : bestSearch(objective, options, m, report, nullptr, frames).best().best.points;
  std::vector<std::vector<Vec3>> starts{fewer};
  for (int k = m; k < n; ++k) starts.front().push_back(fewer[k % m]);
  if (n == 2) {
    // The targets are in their canonical frame: its axes are the principal axes, longest first.
    const double half = 1e-3 * objective.scale();
    for (int k = 0; k < 3; ++k) {
      const Vec3 offset = half * Vec3::Unit(k);
      starts.push_back({fewer[0] - offset, fewer[0] + offset});
    }
  }
  std::vector<InitialGuess> guesses;
  for (std::vector<Vec3>& points : starts) {
    InitialGuess guess;
    guess.restart = kCapsuleStart;
    guess.points = std::move(points);
    guess.radius = objective.radius(guess.points);
    guess.volume = objective.volume(guess.points, guess.radius);
    guesses.push_back(std::move(guess));
  }
  return guesses;
}

/// The best of the local optimizations at n points from every start the options choose: the
/// random, greedy, fewer-points and box starts; `frames` are boxFrames of the targets (empty
/// without box starts).
Search bestSearch(const FitObjective& objective, const FitOptions& options, int n,
                  const std::function<void(double)>& report, const std::vector<Vec3>* fewer_fit,
                  std::span<const Eigen::Matrix3d> frames) {
  // The fewer-points search, when it runs, takes the first m / (m + n) of the bar: the work of a
  // search grows with its points (measured on a 400-point cloud at n = 4: 32 % of the fit).
  const bool fewer_search = n >= 2 && options.capsule_start && !fewer_fit;
  const double fewer_share =
      fewer_search ? fewerPoints(n) / static_cast<double>(fewerPoints(n) + n) : 0.0;
  std::vector<InitialGuess> extra;
  if (n >= 2 && options.capsule_start) {
    extra = fewerPointsStarts(objective, options, n, fewer_fit, frames,
                              [&](double f) { report(fewer_share * f); });
  }
  if (options.box_starts) {
    for (InitialGuess& guess : boxStarts(objective, n, frames)) extra.push_back(std::move(guess));
  }
  return searchPoints(objective, options, n, std::move(extra),
                      [&](double f) { report(fewer_share + (1.0 - fewer_share) * f); });
}

std::string startName(const InitialGuess& start, int n) {
  const int restart = start.restart;
  if (restart == kGreedyStart) return "greedy";
  if (restart == kCapsuleStart) return n == 2 ? "sphere" : "capsule";
  static const char* const frames[kBoxFrames] = {"obb", "pca"};
  if (restart <= kFrustumStart) {
    const int index = kFrustumStart - restart;
    return std::string("frustum ") + frames[index / 3] + " " + "xyz"[index % 3];
  }
  if (restart <= kBoxStart) return std::string("box ") + frames[kBoxStart - restart];
  return (start.contraction == 1.0 ? "random " : "contracted ") + std::to_string(restart);
}

/// The hull vertices in their canonical frame (canonical_frame.hpp), in canonical order: the
/// targets the search works on, so that its result does not depend on the body's orientation.
struct CanonicalTargets {
  CanonicalFrame frame;
  std::vector<Vec3> targets;
};

CanonicalTargets canonicalTargets(const BodyPoints& body) {
  CanonicalTargets result;
  result.frame = canonicalFrame(body.hull);
  result.targets = canonicalPoints(result.frame, body.hull);
  return result;
}

/// fitBody at the fixed n = options.points on the targets `canonical` of `body`; `fewer_fit` as in
/// fewerPointsStarts, in the canonical frame. The search runs in the canonical frame; its points
/// are mapped back (rounding moves them by about 1e-16 x the body's size), and the exact
/// validation runs on them and on the original vertices, as the model stores them. If set,
/// `canonical_fit` receives the search's points in the canonical frame (--points auto passes
/// them on as the next n's `fewer_fit`, unchanged by the round trip).
FittedBody fitFixed(const BodyPoints& body, const CanonicalTargets& canonical,
                    const std::string& source, const FitOptions& options,
                    const FitProgress& progress, const std::vector<Vec3>* fewer_fit = nullptr,
                    std::vector<Vec3>* canonical_fit = nullptr) {
  if (options.points < 1 || options.points > kMaxPoints) {
    throw std::invalid_argument("fitBody: points must be in 1.." + std::to_string(kMaxPoints));
  }
  if (body.hull.empty()) throw std::invalid_argument("fitBody: no hull vertices");
  const auto start = std::chrono::steady_clock::now();
  auto report = [&](double fraction) {
    if (progress) progress(std::clamp(fraction, 0.0, 1.0));
  };

  FitStats stats;
  stats.source = source;
  stats.vertices = body.vertices.size();
  stats.hull_vertices = body.hull.size();
  stats.dimension = body.dimension;
  stats.hull_volume = body.hull_volume;
  stats.seed = options.seed;
  stats.optimizer = optimizerName(options.optimizer);
  stats.volume_mode = options.volume == VolumeMode::kExact ? "exact" : "support-grid";

  std::vector<Vec3> points;
  double radius = 0.0;
  const int n = options.points;
  if (canonical.targets.size() <= static_cast<std::size_t>(n)) {  // the hull itself: no search
    // (Hull vertices closer than the snap can merge: then the snapped ones, mapped back.)
    if (body.hull.size() <= static_cast<std::size_t>(n)) {
      points = body.hull;
    } else {
      for (const Vec3& q : canonical.targets) points.push_back(canonical.frame.fromFrame(q));
    }
    const FitObjective objective(body.hull, options.volume);
    radius = objective.radius(points);
    stats.initial_volume = objective.volume(points, radius);
    if (canonical_fit) *canonical_fit = canonical.targets;
  } else {
    const FitObjective objective(canonical.targets, options.volume);
    const std::vector<Eigen::Matrix3d> frames =
        options.box_starts ? boxFrames(objective.targets()) : std::vector<Eigen::Matrix3d>{};
    // The bar: the search, then the refinement of its blocks.
    const double search_share = options.refine_rounds > 0 ? 1.0 - kRefineShare : 1.0;
    const Search search = bestSearch(
        objective, options, n, [&](double f) { report(search_share * f); }, fewer_fit, frames);
    stats.slp_starts = search.starts;
    stats.restarts = std::max(options.restarts, 1);
    stats.initial_volume = search.initial_volume;
    stats.refine_rounds = options.refine_rounds;
    // The search's own result goes on as the next n's fewer-points start (--points auto), as
    // fixed n's fewer-points search finds it: that search is not refined (so the search at n, and
    // with it the result before refinement, is bit for bit what it was without refinement).
    if (canonical_fit) *canonical_fit = search.best().best.points;
    // Every block's best is refined on its own and the smallest result wins (ties: the earlier
    // block), so the fit is a minimum over blocks that do not depend on the total number of
    // restarts: never larger than with fewer restarts, if those were a multiple of
    // kRestartBlock. Blocks that found the same best (a shared start) refine to the same result.
    Refined refined;
    const Found* winner = nullptr;
    for (std::size_t b = 0; b < search.blocks.size(); ++b) {
      const Found& found = search.blocks[b];
      bool repeated = false;
      for (std::size_t a = 0; a < b; ++a)
        repeated |= search.blocks[a].best.points == found.best.points;
      if (repeated) continue;
      const double blocks = static_cast<double>(search.blocks.size());
      Refined candidate = refineSearch(objective, options, found.best, [&](double f) {
        report(search_share + (1.0 - search_share) * (static_cast<double>(b) + f) / blocks);
      });
      stats.slp_starts += candidate.candidates;
      if (!winner || candidate.best.volume < refined.best.volume) {
        refined = std::move(candidate);
        winner = &found;
      }
    }
    stats.best_start = startName(winner->start, n);
    stats.refined = refined.accepted;
    stats.slp_iterations = refined.best.iterations;
    stats.slp_converged = refined.best.converged;
    for (const Vec3& q : refined.best.points) points.push_back(canonical.frame.fromFrame(q));
    radius = refined.best.radius;  // validated (and raised if the mapping moved a point) below
  }
  // The promise: every vertex, exactly; raise r if needed, then check again.
  const ValidationResult check = validateExact(points, radius, body.vertices);
  stats.violations = check.violations;
  stats.max_excess = check.max_excess;
  radius = check.radius;
  if (check.violations > 0 && validateExact(points, radius, body.vertices).violations > 0) {
    throw std::logic_error(source + ": the raised radius still misses a vertex");
  }
  // The vertices are the file's points as read, rounded (BodyPoints::rounding): every point
  // within that distance of them is inside once r grows by it, rounded up.
  stats.input_rounding = body.rounding;
  if (body.rounding > 0.0) {
    radius = std::nextafter(radius + body.rounding, std::numeric_limits<double>::infinity());
  }

  stats.points = static_cast<int>(points.size());
  stats.radius = radius;
  stats.volume = measure({points, radius}).volume;
  if (body.hull_volume > 0.0) stats.volume_ratio = stats.volume / body.hull_volume;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report(1.0);
  return {Ssch(std::move(points), radius, source), stats};
}

}  // namespace

int resolvedThreads(int threads) {
  return threads > 0 ? threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void applyPointsSpec(const std::string& spec, FitOptions& options) {
  auto number = [&](const std::string& text, auto parse) {
    std::size_t used = 0;
    try {
      const auto value = parse(text, &used);
      if (used == text.size()) return value;
    } catch (const std::logic_error&) {
    }
    throw std::invalid_argument("--points '" + spec + "': expected N or auto[:TOL]");
  };
  if (spec.rfind("auto", 0) == 0) {
    double tolerance = 0.05;
    if (spec.size() > 4) {
      if (spec[4] != ':') throw std::invalid_argument("--points '" + spec + "': expected auto:TOL");
      tolerance = number(spec.substr(5),
                         [](const std::string& t, std::size_t* u) { return std::stod(t, u); });
    }
    if (!(tolerance >= 0.0 && tolerance <= 1.0)) {
      throw std::invalid_argument("--points '" + spec + "': TOL must be in [0, 1]");
    }
    options.points_auto = true;
    options.points_tolerance = tolerance;
    return;
  }
  const int n = number(spec, [](const std::string& t, std::size_t* u) { return std::stoi(t, u); });
  if (n < 1 || n > kMaxPoints) {
    throw std::invalid_argument("--points '" + spec + "': N must be in 1.." +
                                std::to_string(kMaxPoints));
  }
  options.points = n;
  options.points_auto = false;
}

FittedBody fitBody(const BodyPoints& body, const std::string& source, const FitOptions& options,
                   const FitProgress& progress) {
  const CanonicalTargets canonical = canonicalTargets(body);
  if (!options.points_auto) return fitFixed(body, canonical, source, options, progress);
  // --points auto: fits at n = 1, 2, ... until vol(n) <= (1 + TOL) vol(n + 1); n = kAutoMaxPoints
  // if no smaller n qualifies. The volumes compared are the validated exact ones.
  const auto start = std::chrono::steady_clock::now();
  std::vector<FittedBody> fits;
  std::vector<std::vector<Vec3>> canonical_fits;  // fits[k]'s points in the canonical frame
  canonical_fits.reserve(kAutoMaxPoints);         // `fewer` below points into it
  std::vector<double> volumes;
  FitOptions fixed = options;
  fixed.points_auto = false;
  // Each n gets its expected share of the bar (fit_cost.hpp): n = 8 takes 10 to 30 times as long
  // as n = 1. The bar jumps to the end if the search stops before kAutoMaxPoints.
  std::vector<double> expected;
  for (int n = 1; n <= kAutoMaxPoints; ++n) {
    expected.push_back(expectedFitSeconds(canonical.targets.size(), n));
  }
  const ProgressShares shares(expected);
  auto fitAt = [&](int n) {
    fixed.points = n;
    auto part = [&](double fraction) {
      if (progress) progress(shares.at(n - 1, fraction));
    };
    // The fit at n = 1 (for n = 2) or 2 (for n >= 3) is the fewer-points start: reuse it.
    const std::vector<Vec3>* fewer = n < 2 ? nullptr : &canonical_fits[n == 2 ? 0 : 1];
    canonical_fits.emplace_back();
    fits.push_back(fitFixed(body, canonical, source, fixed, part, fewer, &canonical_fits.back()));
    volumes.push_back(fits.back().stats.volume);
  };
  fitAt(1);
  std::size_t chosen = 0;
  for (int n = 1; n < kAutoMaxPoints; ++n) {
    fitAt(n + 1);
    chosen = fits.size() - 1;
    if (volumes[n - 1] <= (1.0 + options.points_tolerance) * volumes[n]) {
      chosen = n - 1;
      break;
    }
  }
  FittedBody result = std::move(fits[chosen]);
  result.stats.points_auto = true;
  result.stats.points_tolerance = options.points_tolerance;
  result.stats.auto_volumes = volumes;
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) progress(1.0);
  return result;
}

nlohmann::json fitJson(const FitStats& s) {
  nlohmann::json fit = {
      {"source", replaceInvalidUtf8(s.source)},  // JSON is UTF-8; a path need not be
      {"vertices", s.vertices},
      {"hull_vertices", s.hull_vertices},
      {"points", s.points},
      {"radius", s.radius},
      {"volume", s.volume},
      {"hull_volume", s.hull_volume},
      {"volume_ratio", s.volume_ratio ? nlohmann::json(*s.volume_ratio) : nlohmann::json()},
      {"validated", "exact"},
      {"max_excess", s.max_excess},
      {"input_rounding", s.input_rounding},
      {"optimizer", s.optimizer},
      {"volume_mode", s.volume_mode},
      {"restarts", s.restarts},
      {"slp_starts", s.slp_starts},
      {"best_start", s.best_start},
      {"refine_rounds", s.refine_rounds},
      {"refined", s.refined},
      {"seed", s.seed},
      {"slp_iterations", s.slp_iterations},
      {"seconds", s.seconds},
  };
  if (s.points_auto) {
    fit["points_auto"] = {{"tolerance", s.points_tolerance}, {"volumes", s.auto_volumes}};
  }
  return fit;
}

std::string uniqueName(const std::string& wanted, std::set<std::string>& used) {
  const std::string base = wanted.empty() ? std::string("body") : wanted;
  std::string name = base;
  for (int k = 2; used.count(name); ++k) name = base + "_" + std::to_string(k);
  used.insert(name);
  return name;
}

std::string utf8Name(const std::string& raw, const std::string& context,
                     std::vector<std::string>& warnings) {
  if (firstInvalidUtf8(raw) == std::string_view::npos) return raw;
  std::string name = replaceInvalidUtf8(raw);
  warnings.push_back(context + ": the name '" + raw + "' is not valid UTF-8; it becomes '" + name +
                     "'");
  return name;
}

Model fixedBodiesModel(const std::string& name, const std::vector<NamedBody>& bodies) {
  Model model;
  model.name = name;
  Frame world;
  world.name = "world";
  model.frames.push_back(world);
  for (const NamedBody& entry : bodies) {
    Body body;
    body.name = entry.name;
    body.frame = "world";
    body.shape = entry.body.shape;
    body.fit = fitJson(entry.body.stats);
    model.bodies.push_back(std::move(body));
  }
  validateModel(model, name);
  return model;
}

}  // namespace ssch::fit
