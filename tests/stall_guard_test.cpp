// Tests of StallGuard (stall_guard.hpp): a run that burns CPU without beating is reported once,
// with its label; a run that beats, sleeps or has ended is not. And the reason it exists: Debian's
// NLopt 2.7.1 COBYLA loops forever on the problem of NLopt issue #370, and the guard reports it.
#include "ssch/fit/stall_guard.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <nlopt.hpp>
#include <string>
#include <thread>
#include <vector>

#include "ssch/fit/child_process.hpp"

namespace ssch::fit {
namespace {

double threadCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// Burns CPU on this thread until `stop` is set or `cpu_seconds` of CPU have passed, beating
/// every `beat_every` CPU seconds (never if 0).
void burn(StallGuard::Run& run, const std::atomic<bool>& stop, double cpu_seconds,
          double beat_every) {
  const double start = threadCpuSeconds();
  double last_beat = start;
  volatile unsigned long turns = 0;  // volatile: the loop is not optimised away
  while (!stop.load()) {
    for (int k = 0; k < 10000; ++k) turns = turns + 1;
    const double now = threadCpuSeconds();
    if (now - start > cpu_seconds) return;
    if (beat_every > 0.0 && now - last_beat > beat_every) {
      run.beat();
      last_beat = now;
    }
  }
}

struct Reports {
  std::atomic<int> count{0};
  std::string label;
  double quiet = 0.0;
  std::atomic<bool> stop{false};

  StallGuard::OnStall callback() {
    return [this](const std::string& run, double seconds) {
      label = run;
      quiet = seconds;
      ++count;
      stop = true;
    };
  }
};

TEST(StallGuard, ARunBurningCpuWithoutBeatsIsReportedOnce) {
  Reports reports;
  const auto start = std::chrono::steady_clock::now();
  {
    StallGuard guard(0.2, reports.callback());
    std::vector<std::thread> runs;
    for (int k = 0; k < 2; ++k) {  // two stuck runs: still one report
      runs.emplace_back([&] {
        StallGuard::Run run(&guard, "spinner");
        burn(run, reports.stop, 60.0, 0.0);
      });
    }
    for (std::thread& t : runs) t.join();
    EXPECT_EQ(guard.runsStarted(), 2u);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(reports.count.load(), 1);
  EXPECT_EQ(reports.label, "spinner");
  EXPECT_GT(reports.quiet, 0.2);
  EXPECT_LT(seconds, 30.0);  // 0.2 s of CPU; the wall time allows for a loaded machine
}

TEST(StallGuard, ARunThatBeatsIsNotReported) {
  Reports reports;
  StallGuard guard(0.1, reports.callback());
  StallGuard::Run run(&guard, "beating");
  burn(run, reports.stop, 1.0, 0.01);  // 1 s of CPU, a beat every 10 ms of it
  EXPECT_EQ(reports.count.load(), 0);
}

TEST(StallGuard, ASleepingRunIsNotReported) {
  // Wall time without beats does not count: a run waiting for a core on a loaded machine is not
  // stuck.
  Reports reports;
  StallGuard guard(0.05, reports.callback());
  StallGuard::Run run(&guard, "sleeping");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(reports.count.load(), 0);
}

TEST(StallGuard, AnEndedRunIsNotWatched) {
  Reports reports;
  StallGuard guard(0.05, reports.callback());
  { StallGuard::Run run(&guard, "ended"); }
  StallGuard::Run unwatched(nullptr, "not watched");  // a null guard: beat() is a no-op
  unwatched.beat();
  burn(unwatched, reports.stop, 0.5, 0.0);  // this thread burns on, without a watched run
  EXPECT_EQ(reports.count.load(), 0);
  EXPECT_EQ(guard.runsStarted(), 1u);
}

TEST(StallGuard, RejectsANonPositiveQuietTime) {
  EXPECT_THROW(StallGuard(0.0, {}), std::invalid_argument);
  EXPECT_THROW(StallGuard(std::nan(""), {}), std::invalid_argument);
}

// NLopt issue #370: COBYLA on f(x) = (2 - cos x0 + x1^2)^2 from (0, 0) with maxeval 668 never
// returns; maxeval 667 returns. The loop is in its trust-region step, which evaluates nothing.
// The child is killed by its CPU budget if the guard fails; the guard ends it with exit code 3.
constexpr int kStalledExit = 3;

double issue370(unsigned, const double* x, double*, void* data) {
  static_cast<StallGuard::Run*>(data)->beat();
  const double v = 2.0 - std::cos(x[0]) + x[1] * x[1];
  return v * v;
}

ChildOutcome cobylaOnIssue370(int max_evaluations) {
  ChildBudget budget;
  budget.cpu_seconds = 60.0;
  return runInChild(
      [max_evaluations] {
        StallGuard guard(0.5, [](const std::string&, double) { std::_Exit(kStalledExit); });
        StallGuard::Run run(&guard, "nlopt-cobyla");
        nlopt::opt opt(nlopt::LN_COBYLA, 2);
        opt.set_min_objective(issue370, &run);
        opt.set_maxeval(max_evaluations);
        opt.set_maxtime(1.0);
        std::vector<double> x{0.0, 0.0};
        double value = 0.0;
        opt.optimize(x, value);
        return std::to_string(value);
      },
      budget);
}

TEST(StallGuard, ReportsNloptCobylaLoopingForeverOnIssue370) {
  const ChildOutcome finished = cobylaOnIssue370(667);
  ASSERT_EQ(finished.end, ChildOutcome::End::kAnswered);
  EXPECT_EQ(std::stod(finished.answer), 1.0);  // the minimum, (2 - 1 + 0)^2

  const ChildOutcome stuck = cobylaOnIssue370(668);
  if (nlopt::version_major() == 2 && nlopt::version_minor() == 7) {
    EXPECT_EQ(stuck.end, ChildOutcome::End::kExitCode);
    EXPECT_EQ(stuck.exit_code, kStalledExit);
  } else {  // another NLopt may have fixed the loop; then it must answer, never hang
    EXPECT_TRUE(stuck.end == ChildOutcome::End::kAnswered ||
                (stuck.end == ChildOutcome::End::kExitCode && stuck.exit_code == kStalledExit));
  }
}

}  // namespace
}  // namespace ssch::fit
