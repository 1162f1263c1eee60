#include "ssch/fit/stall_guard.hpp"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace ssch::fit {
namespace {

double cpuSeconds(clockid_t clock) {
  timespec now{};
  if (clock_gettime(clock, &now) != 0) return 0.0;
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace

StallGuard::StallGuard(double quiet_cpu_seconds, OnStall on_stall)
    : quiet_cpu_seconds_(quiet_cpu_seconds), on_stall_(std::move(on_stall)) {
  if (!(quiet_cpu_seconds > 0.0)) {
    throw std::invalid_argument("StallGuard: quiet_cpu_seconds must be > 0");
  }
  thread_ = std::thread([this] { watch(); });
}

StallGuard::~StallGuard() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

std::uint64_t StallGuard::runsStarted() const {
  const std::lock_guard lock(mutex_);
  return runs_started_;
}

void StallGuard::add(Run* run) {
  const std::lock_guard lock(mutex_);
  run->cpu_at_last_beat_ = cpuSeconds(run->cpu_clock_);
  runs_.push_back(run);
  ++runs_started_;
}

void StallGuard::remove(Run* run) {
  const std::lock_guard lock(mutex_);
  runs_.erase(std::find(runs_.begin(), runs_.end(), run));
}

void StallGuard::watch() {
  // Ten looks per allowed quiet time: a stall is reported at most 10 % late, and a guard that
  // allows seconds wakes only a few times a second.
  const auto period = std::chrono::duration<double>(quiet_cpu_seconds_ / 10.0);
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, period, [this] { return stopping_; });
    if (stopping_ || reported_) continue;
    for (Run* run : runs_) {
      const double cpu = cpuSeconds(run->cpu_clock_);
      const std::uint64_t beats = run->beats_.load(std::memory_order_relaxed);
      if (beats != run->beats_seen_) {
        run->beats_seen_ = beats;
        run->cpu_at_last_beat_ = cpu;
      } else if (cpu - run->cpu_at_last_beat_ > quiet_cpu_seconds_) {
        reported_ = true;
        const std::string label = run->label_;
        const double quiet = cpu - run->cpu_at_last_beat_;
        // Unlocked, so that on_stall may let the run end (its Run leaves the guard).
        lock.unlock();
        on_stall_(label, quiet);
        lock.lock();
        break;  // runs_ may have changed
      }
    }
  }
}

StallGuard::Run::Run(StallGuard* guard, std::string label)
    : guard_(guard), label_(std::move(label)) {
  if (!guard_) return;
  if (const int error = pthread_getcpuclockid(pthread_self(), &cpu_clock_); error != 0) {
    throw std::system_error(error, std::generic_category(), "pthread_getcpuclockid");
  }
  guard_->add(this);
}

StallGuard::Run::~Run() {
  if (guard_) guard_->remove(this);
}

}  // namespace ssch::fit
