// Fitting many bodies at once (a URDF's links, a list of meshes): --threads parallelises across
// bodies as well as across one body's restarts. A body's parallel restarts leave cores idle: its
// canonical frame, box starts, the ends of its stages and its validation run on one thread. Fitted
// one after another on 2 threads, the four robots' URDFs kept 1.5 to 1.7 of the 2 cores busy (user
// + sys over wall time), and more cores would idle more. So with at least as many bodies as threads
// each body gets one thread, and the threads take the bodies the longest expected first
// (fit_cost.hpp), so that no long body starts last. Every fit is bit-identical for any thread
// count (fitter.hpp), so the results depend neither on the threads nor on the order of the fits.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "ssch/fit/fitter.hpp"

namespace ssch::fit {

/// One body to fit: its points, its source (for messages and the model) and its options (their
/// `threads` is ignored: fitBodies shares its own among the bodies).
struct BodyToFit {
  const BodyPoints* points = nullptr;
  std::string source;
  FitOptions options;
};

/// Progress of all the bodies: the share of the expected time done (each body weighs its
/// expectedFitSeconds) and the number of bodies finished. Called from the fitting threads, one
/// call at a time; the fraction never decreases and ends at 1.
using BodiesProgress = std::function<void(double fraction, std::size_t bodies_done)>;

/// Fits every body (fitBody) on `threads` threads in all (0: all hardware threads). With B bodies
/// and T threads, min(T, B) bodies are fitted at a time, each on max(1, T / min(T, B)) threads.
/// The results are in the order of `bodies`. If a fit throws, no further body is started and the
/// first exception thrown is rethrown once the running fits have ended.
std::vector<FittedBody> fitBodies(std::span<const BodyToFit> bodies, int threads,
                                  const BodiesProgress& progress = {});

}  // namespace ssch::fit
