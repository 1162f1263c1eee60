// The SLP's step LP (step_lp.hpp) on smooth bodies of many hull corners
// (tests/support/step_problem.hpp): constraint generation, the default, against the same LP
// with every row at once, on the same problems in the same run. Run with
//   build/tests/bench/step_lp_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true --benchmark_enable_random_interleaving=true
// and compare the medians of each pair (README, "The step LP").
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_main.hpp"
#include "ssch/fit/heap_memory.hpp"
#include "ssch/fit/step_lp.hpp"
#include "support/step_problem.hpp"
#include "test_random.hpp"

namespace ssch::bench {
namespace {

/// Ten problems of `corners` targets at n points, with the step box at 1 % of the scale, the
/// size of the SLP's steps near its end, where most of its iterations are.
std::vector<test::StepProblem> problems(int corners, int n) {
  test::Random random(static_cast<std::uint64_t>(corners) * 10 + static_cast<std::uint64_t>(n));
  std::vector<test::StepProblem> result;
  for (int k = 0; k < 10; ++k) result.push_back(test::stepProblem(random, corners, n, 0.0045));
  return result;
}

void solveAll(benchmark::State& state, const std::vector<test::StepProblem>& cases,
              const fit::StepLpOptions& options) {
  std::size_t rows = 0;
  for (const test::StepProblem& p : cases) rows += p.rows.size();
  for (auto _ : state) {
    for (const test::StepProblem& p : cases) {
      const auto y = fit::solveStepLp(p.cost, p.rows, p.r, p.s, options);
      if (!y) state.SkipWithError("the LP failed");
      benchmark::DoNotOptimize(y);
    }
  }
  state.counters["rows per LP"] = static_cast<double>(rows) / static_cast<double>(cases.size());
}

/// "KIND/nN/cornersC". Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on
/// "literal" + std::string.
std::string caseName(const char* kind, int n, int corners) {
  std::string name = kind;
  name += "/n";
  name += std::to_string(n);
  name += "/corners";
  name += std::to_string(corners);
  return name;
}

}  // namespace

void registerAll() {
  fit::retainFreedMemory();  // as ssch-fit does (heap_memory.hpp)
  const fit::StepLpOptions whole{std::numeric_limits<std::size_t>::max(), 1};
  for (int n : {4, 8}) {
    for (int corners : {2562, 10000, 45000}) {
      const auto cases = std::make_shared<std::vector<test::StepProblem>>(problems(corners, n));
      benchmark::RegisterBenchmark(
          caseName("generated", n, corners).c_str(),
          [cases](benchmark::State& state) { solveAll(state, *cases, fit::StepLpOptions{}); })
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(
          caseName("whole", n, corners).c_str(),
          [cases, whole](benchmark::State& state) { solveAll(state, *cases, whole); })
          ->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace ssch::bench
