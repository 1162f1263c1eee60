#include "ssch/fit/fitter.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "ssch/fit/fit_objective.hpp"
#include "ssch/fit/initial_guess.hpp"
#include "ssch/fit/validation.hpp"
#include "ssch/volume.hpp"

namespace ssch::fit {

FittedBody fitBody(const BodyPoints& body, const std::string& source, const FitOptions& options,
                   const FitProgress& progress) {
  if (options.points < 1 || options.points > kMaxPoints) {
    throw std::invalid_argument("fitBody: points must be in 1.." + std::to_string(kMaxPoints));
  }
  if (body.hull.empty()) throw std::invalid_argument("fitBody: no hull vertices");
  const auto start = std::chrono::steady_clock::now();
  auto report = [&](double fraction) {
    if (progress) progress(std::clamp(fraction, 0.0, 1.0));
  };
  // Shares of the time, for the progress bar only.
  constexpr double kRestartShare = 0.4;
  constexpr double kSlpShare = 0.55;

  FitStats stats;
  stats.source = source;
  stats.vertices = body.vertices.size();
  stats.hull_vertices = body.hull.size();
  stats.dimension = body.dimension;
  stats.hull_volume = body.hull_volume;
  stats.seed = options.seed;

  const FitObjective objective(body.hull);
  std::vector<Vec3> points;
  double radius = 0.0;
  if (body.hull.size() <= static_cast<std::size_t>(options.points)) {
    points = body.hull;
    radius = objective.radius(points);
    stats.initial_volume = objective.volume(points, radius);
  } else {
    const int threads = options.threads > 0
                            ? options.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    InitialGuessOptions guess_options;
    guess_options.points = options.points;
    guess_options.restarts = options.restarts;
    guess_options.seed = options.seed;
    guess_options.threads = threads;
    guess_options.keep = std::max(options.slp_starts, 1);
    std::vector<InitialGuess> guesses =
        randomInitialGuesses(objective, guess_options,
                             [&](int done, int total) { report(kRestartShare * done / total); });
    if (options.greedy_start) guesses.push_back(greedyInitialGuess(objective, options.points));
    stats.slp_starts = static_cast<int>(guesses.size());
    stats.restarts = std::max(options.restarts, 1);
    stats.initial_volume = guesses.front().volume;  // the best random pick

    // SLP from every start, on up to `threads` threads; each run is deterministic and the choice
    // is made in start order, so the result does not depend on the threads.
    std::vector<SlpResult> results(guesses.size());
    std::vector<int> iterations(guesses.size(), 0);
    std::mutex mutex;
    std::atomic<std::size_t> next(0);
    std::exception_ptr failure;
    auto work = [&] {
      try {
        for (std::size_t k; (k = next.fetch_add(1)) < guesses.size();) {
          SlpOptions slp = options.slp;
          slp.on_iteration = [&, k](int iteration) {
            const std::lock_guard lock(mutex);
            iterations[k] = iteration;
            int sum = 0;
            for (int it : iterations) sum += it;
            const double share =
                static_cast<double>(sum) /
                (static_cast<double>(guesses.size()) * std::max(1, options.slp.max_iterations));
            report(kRestartShare + kSlpShare * share);
          };
          results[k] = optimizeSlp(objective, guesses[k].points, slp);
        }
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next.store(guesses.size());
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::min<int>(threads, static_cast<int>(guesses.size())); ++t) {
      pool.emplace_back(work);
    }
    work();
    for (std::thread& thread : pool) thread.join();
    if (failure) std::rethrow_exception(failure);

    std::size_t best = 0;
    for (std::size_t k = 1; k < results.size(); ++k) {
      if (results[k].volume < results[best].volume) best = k;
    }
    stats.best_start = guesses[best].restart < 0
                           ? std::string("greedy")
                           : "random " + std::to_string(guesses[best].restart);
    stats.slp_iterations = results[best].iterations;
    stats.slp_converged = results[best].converged;
    points = results[best].points;
    radius = results[best].radius;
    if (!(results[best].volume <= guesses[best].volume)) {  // SLP only descends; be sure
      points = guesses[best].points;
      radius = guesses[best].radius;
    }
  }
  report(kRestartShare + kSlpShare);

  // The promise: every vertex, exactly; raise r if needed, then check again.
  const ValidationResult check = validateExact(points, radius, body.vertices);
  stats.violations = check.violations;
  stats.max_excess = check.max_excess;
  radius = check.radius;
  if (check.violations > 0 && validateExact(points, radius, body.vertices).violations > 0) {
    throw std::logic_error(source + ": the raised radius still misses a vertex");
  }

  stats.points = static_cast<int>(points.size());
  stats.radius = radius;
  stats.volume = measure({points, radius}).volume;
  if (body.hull_volume > 0.0) stats.volume_ratio = stats.volume / body.hull_volume;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report(1.0);
  return {Ssch(std::move(points), radius, source), stats};
}

nlohmann::json fitJson(const FitStats& s) {
  nlohmann::json fit = {
      {"source", s.source},
      {"vertices", s.vertices},
      {"hull_vertices", s.hull_vertices},
      {"points", s.points},
      {"radius", s.radius},
      {"volume", s.volume},
      {"hull_volume", s.hull_volume},
      {"volume_ratio", s.volume_ratio ? nlohmann::json(*s.volume_ratio) : nlohmann::json()},
      {"validated", "exact"},
      {"max_excess", s.max_excess},
      {"optimizer", "slp"},
      {"restarts", s.restarts},
      {"slp_starts", s.slp_starts},
      {"best_start", s.best_start},
      {"seed", s.seed},
      {"slp_iterations", s.slp_iterations},
      {"seconds", s.seconds},
  };
  return fit;
}

std::string uniqueName(const std::string& wanted, std::set<std::string>& used) {
  const std::string base = wanted.empty() ? std::string("body") : wanted;
  std::string name = base;
  for (int k = 2; used.count(name); ++k) name = base + "_" + std::to_string(k);
  used.insert(name);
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
