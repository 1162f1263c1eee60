#include "ssch/fit/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <system_error>

// AddressSanitizer and ThreadSanitizer map terabytes of shadow memory, and their allocators die
// rather than throw std::bad_alloc when mmap fails (GCC defines __SANITIZE_*, Clang has_feature).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SSCH_UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SSCH_UNDER_SANITIZER 1
#endif
#endif

namespace ssch::fit {
namespace {

/// The child's exit code when an exception escapes `work`.
constexpr int kWorkThrew = 2;

/// The address space mapped now, from /proc/self/statm (0 if it cannot be read).
std::uint64_t mappedBytes() {
  unsigned long pages = 0;
  if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(statm, "%lu", &pages) != 1) pages = 0;
    std::fclose(statm);
  }
  return std::uint64_t{pages} * static_cast<std::uint64_t>(getpagesize());
}

void limitMemory(std::uint64_t budget) {
  if (budget == 0 || childUnderSanitizer()) return;
  const std::uint64_t mapped = mappedBytes();
  rlimit limit{};
  if (mapped == 0 || getrlimit(RLIMIT_AS, &limit) != 0) return;
  const std::uint64_t wanted = mapped + budget;
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur <= wanted) return;  // never raised
  limit.rlim_cur = static_cast<rlim_t>(wanted);
  setrlimit(RLIMIT_AS, &limit);
}

void limitCpu(double seconds) {
  if (!(seconds > 0.0)) return;
  seconds = std::max(seconds, 1e-3);
  itimerval timer{};
  timer.it_value.tv_sec = static_cast<time_t>(seconds);
  timer.it_value.tv_usec = static_cast<suseconds_t>((seconds - std::floor(seconds)) * 1e6);
  setitimer(ITIMER_PROF, &timer, nullptr);
}

void writeAll(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t written = write(fd, bytes.data() + done, bytes.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return;  // the parent sees a short answer
    done += static_cast<std::size_t>(written);
  }
}

enum class ReadEnd { kClosed, kOutOfTime, kTooLong };

/// Reads `fd` until it closes, into `bytes`. Stops early when `wall_seconds` (> 0) runs out, or
/// when `bytes` would pass `max_bytes` (> 0); then `bytes` holds at most `max_bytes`.
ReadEnd readAll(int fd, double wall_seconds, std::uint64_t max_bytes, std::string& bytes) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(wall_seconds);
  char buffer[1 << 16];
  for (;;) {
    if (wall_seconds > 0.0) {
      const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
      if (left <= 0.0) return ReadEnd::kOutOfTime;
      pollfd wait{fd, POLLIN, 0};
      // Whole milliseconds, rounded up, so the last wait does not spin at 0 ms.
      const int ready = poll(&wait, 1, static_cast<int>(std::ceil(left * 1e3)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0) continue;  // the deadline check above decides
    }
    const ssize_t got = read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return ReadEnd::kClosed;
    // Checked before the append, so the parent never holds more than max_bytes of the answer.
    if (max_bytes > 0 && static_cast<std::uint64_t>(got) > max_bytes - bytes.size())
      return ReadEnd::kTooLong;
    bytes.append(buffer, static_cast<std::size_t>(got));
  }
}

[[noreturn]] void runChild(const std::function<std::string()>& work, const ChildBudget& budget,
                           int answer_fd) {
#ifndef SSCH_UNDER_SANITIZER
  const int null = open("/dev/null", O_WRONLY);
  if (null >= 0) dup2(null, STDERR_FILENO);
#endif
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
  limitMemory(budget.memory_bytes);
  limitCpu(budget.cpu_seconds);
  try {
    writeAll(answer_fd, work());
  } catch (...) {
    _exit(kWorkThrew);
  }
  _exit(0);
}

}  // namespace

bool childUnderSanitizer() {
#ifdef SSCH_UNDER_SANITIZER
  return true;
#else
  return false;
#endif
}

ChildOutcome runInChild(const std::function<std::string()>& work, const ChildBudget& budget) {
  int pipe_fds[2];
  // Close-on-exec: no program that another thread starts meanwhile inherits the pipe.
  if (pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw std::system_error(errno, std::generic_category(), "pipe");
  const pid_t child = fork();
  if (child < 0) {
    const int fork_error = errno;
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    throw std::system_error(fork_error, std::generic_category(), "fork");
  }
  if (child == 0) {
    close(pipe_fds[0]);
    runChild(work, budget, pipe_fds[1]);
  }
  close(pipe_fds[1]);
  ChildOutcome outcome;
  const ReadEnd read_end =
      readAll(pipe_fds[0], budget.wall_seconds, budget.answer_bytes, outcome.answer);
  if (read_end != ReadEnd::kClosed) kill(child, SIGKILL);
  close(pipe_fds[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), "waitpid");
  }
  if (read_end == ReadEnd::kOutOfTime) {
    outcome.end = ChildOutcome::End::kWallBudget;
  } else if (read_end == ReadEnd::kTooLong) {
    outcome.end = ChildOutcome::End::kAnswerTooLong;
  } else if (WIFSIGNALED(status)) {
    outcome.signal = WTERMSIG(status);
    outcome.end =
        outcome.signal == SIGPROF ? ChildOutcome::End::kCpuBudget : ChildOutcome::End::kSignal;
  } else if (WEXITSTATUS(status) != 0) {
    outcome.end = ChildOutcome::End::kExitCode;
    outcome.exit_code = WEXITSTATUS(status);
  }
  if (outcome.end != ChildOutcome::End::kAnswered) outcome.answer.clear();
  return outcome;
}

}  // namespace ssch::fit
