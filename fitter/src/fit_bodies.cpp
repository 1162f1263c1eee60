#include "ssch/fit/fit_bodies.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>
#include <utility>
#include <vector>

#include "ssch/fit/fit_cost.hpp"

namespace ssch::fit {
namespace {

/// The bodies' progress reports summed into one, weighted by their expected seconds.
class ProgressSum {
 public:
  ProgressSum(std::vector<double> weights, const BodiesProgress& report)
      : weights_(std::move(weights)),
        done_(weights_.size(), 0.0),
        total_(std::accumulate(weights_.begin(), weights_.end(), 0.0)),
        report_(report) {}

  void update(std::size_t body, double fraction) {
    if (!report_) return;
    const std::lock_guard lock(mutex_);
    fraction = std::clamp(fraction, done_[body], 1.0);  // a body's reports never go back
    sum_ += weights_[body] * (fraction - done_[body]);
    if (fraction == 1.0 && done_[body] < 1.0) ++finished_;
    done_[body] = fraction;
    // The running sum can round above the total or, at the end, below it.
    const double share = finished_ == weights_.size() ? 1.0 : std::min(sum_ / total_, 1.0);
    shown_ = std::max(shown_, share);
    report_(shown_, finished_);
  }

 private:
  const std::vector<double> weights_;
  std::vector<double> done_;  ///< each body's last fraction
  const double total_;
  const BodiesProgress& report_;
  std::mutex mutex_;
  double sum_ = 0.0;
  double shown_ = 0.0;
  std::size_t finished_ = 0;
};

}  // namespace

std::vector<FittedBody> fitBodies(std::span<const BodyToFit> bodies, int threads,
                                  const BodiesProgress& progress) {
  const int total_threads = resolvedThreads(threads);
  const std::size_t count = bodies.size();
  const int workers = static_cast<int>(std::min<std::size_t>(total_threads, count));
  const int inner_threads = workers > 0 ? std::max(1, total_threads / workers) : 1;

  std::vector<double> expected(count);
  for (std::size_t i = 0; i < count; ++i) {
    expected[i] = expectedFitSeconds(bodies[i].points->hull.size(), bodies[i].options);
  }
  std::vector<std::size_t> order(count);  // longest expected first; ties: the input order
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return expected[a] > expected[b]; });
  ProgressSum sum(expected, progress);

  std::vector<FittedBody> results(count);
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < count;) {
      const std::size_t i = order[k];
      try {
        FitOptions options = bodies[i].options;
        options.threads = inner_threads;
        results[i] = fitBody(*bodies[i].points, bodies[i].source, options,
                             [&](double fraction) { sum.update(i, fraction); });
        sum.update(i, 1.0);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next.store(count);  // start no further body
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace ssch::fit
