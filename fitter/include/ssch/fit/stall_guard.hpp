// Watching optimizer runs for one that loops forever without making progress.
//
// NLopt 2.7's COBYLA can loop forever inside its trust-region step (trstlp), where it neither
// evaluates the problem nor checks maxeval or maxtime (NLopt issues #118 and #370; the problem of
// #370 loops in Debian's NLopt 2.7.1, stall_guard_test.cpp). A thread stuck there cannot be
// stopped: cancelling it is not safe, and letting it run on would leave it reading the fit's
// objects after they are gone. So the guard only notices it and tells the caller, who ends the
// program with a clear message (ssch-fit: one line and exit code 1, with nothing written).
//
// Each run registers a StallGuard::Run on its own thread and calls beat() at every evaluation. The
// guard's thread looks at every registered run about 10 times per `quiet_cpu_seconds` and calls
// `on_stall` once for the first run that has used more than `quiet_cpu_seconds` of its thread's
// CPU time since its last beat. CPU time, not wall time: a run on a loaded machine (CI, other
// fits) is slowed down but does not look stuck, and a spinning loop burns CPU at full speed.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <ctime>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ssch::fit {

class StallGuard {
 public:
  /// What on_stall is told: the label of the run that stalled and the CPU seconds it spent
  /// since its last beat.
  using OnStall = std::function<void(const std::string& label, double quiet_cpu_seconds)>;

  /// `quiet_cpu_seconds` (> 0): the CPU time a run may spend between two beats. `on_stall` is
  /// called at most once, from the guard's thread; it may end the process (std::_Exit). Starts
  /// the guard's thread. Throws std::invalid_argument for quiet_cpu_seconds <= 0.
  StallGuard(double quiet_cpu_seconds, OnStall on_stall);
  /// Stops the guard's thread. Every Run must have ended before.
  ~StallGuard();
  StallGuard(const StallGuard&) = delete;
  StallGuard& operator=(const StallGuard&) = delete;

  /// One watched run, on the thread that makes it: registers on construction and leaves the
  /// guard on destruction. With a null guard, beat() does nothing, so callers need no branch.
  class Run {
   public:
    /// `label` names the run in the on_stall report (e.g. "nlopt-cobyla").
    Run(StallGuard* guard, std::string label);
    ~Run();
    Run(const Run&) = delete;
    Run& operator=(const Run&) = delete;

    /// The run made progress (an evaluation). Lock-free: one relaxed atomic increment.
    void beat() { beats_.fetch_add(1, std::memory_order_relaxed); }

   private:
    friend class StallGuard;
    StallGuard* guard_;
    std::string label_;
    clockid_t cpu_clock_{};  ///< the registering thread's CPU-time clock
    std::atomic<std::uint64_t> beats_{0};
    // Read and written only by the guard's thread (under the guard's mutex):
    std::uint64_t beats_seen_ = 0;
    double cpu_at_last_beat_ = 0.0;
  };

  /// Runs registered so far (ended ones included).
  std::uint64_t runsStarted() const;

 private:
  void watch();
  void add(Run* run);
  void remove(Run* run);

  const double quiet_cpu_seconds_;
  const OnStall on_stall_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Run*> runs_;
  std::uint64_t runs_started_ = 0;
  bool stopping_ = false;
  bool reported_ = false;
  std::thread thread_;  // last: started once everything above is initialised
};

}  // namespace ssch::fit
