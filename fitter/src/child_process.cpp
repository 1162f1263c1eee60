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
#include <string>
#include <system_error>
#include <utility>
#include <vector>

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

using Clock = std::chrono::steady_clock;

/// A child that runInChildren started, seen from the parent.
struct RunningChild {
  std::size_t task = 0;  ///< its index in the tasks
  pid_t pid = -1;
  int answer_fd = -1;              ///< the read end of its answer pipe
  Clock::time_point deadline;      ///< where its wall-clock budget ends (max(): no budget)
  std::uint64_t answer_bytes = 0;  ///< ChildBudget::answer_bytes
  std::string answer;              ///< what it has sent so far
};

/// Forks the child of `tasks[index]`.
RunningChild startChild(std::size_t index, const ChildTask& task) {
  int pipe_fds[2];
  // Close-on-exec: no program that another thread starts meanwhile inherits the pipe.
  if (pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw std::system_error(errno, std::generic_category(), "pipe");
  const pid_t pid = fork();
  if (pid < 0) {
    const int fork_error = errno;
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    throw std::system_error(fork_error, std::generic_category(), "fork");
  }
  if (pid == 0) {
    close(pipe_fds[0]);
    runChild(task.work, task.budget, pipe_fds[1]);
  }
  close(pipe_fds[1]);
  RunningChild child;
  child.task = index;
  child.pid = pid;
  child.answer_fd = pipe_fds[0];
  child.deadline = Clock::time_point::max();
  if (task.budget.wall_seconds > 0.0) {
    child.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(task.budget.wall_seconds));
  }
  child.answer_bytes = task.budget.answer_bytes;
  return child;
}

enum class ReadEnd {
  kOpen,       ///< the pipe may bring more
  kClosed,     ///< the child closed it: it answered or died
  kOutOfTime,  ///< the wall-clock budget ran out
  kTooLong,    ///< the answer would pass ChildBudget::answer_bytes
  kAbandoned,  ///< the parent gives up on the child (runInChildren is throwing)
};

/// One read from the child's pipe, which poll found ready.
ReadEnd readSome(RunningChild& child, std::string& buffer) {
  const ssize_t got = read(child.answer_fd, buffer.data(), buffer.size());
  if (got < 0 && errno == EINTR) return ReadEnd::kOpen;
  if (got <= 0) return ReadEnd::kClosed;
  // Checked before the append, so the parent never holds more than answer_bytes of the answer.
  if (child.answer_bytes > 0 &&
      static_cast<std::uint64_t>(got) > child.answer_bytes - child.answer.size())
    return ReadEnd::kTooLong;
  child.answer.append(buffer.data(), static_cast<std::size_t>(got));
  return ReadEnd::kOpen;
}

/// Kills the child unless it closed its pipe itself, reaps it and says how it ended.
ChildOutcome endChild(RunningChild& child, ReadEnd read_end) {
  if (read_end != ReadEnd::kClosed) kill(child.pid, SIGKILL);
  close(child.answer_fd);
  int status = 0;
  while (waitpid(child.pid, &status, 0) < 0) {
    if (errno != EINTR) {
      if (read_end == ReadEnd::kAbandoned) break;  // a destructor: nothing to throw to
      throw std::system_error(errno, std::generic_category(), "waitpid");
    }
  }
  ChildOutcome outcome;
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
  if (outcome.end == ChildOutcome::End::kAnswered) outcome.answer = std::move(child.answer);
  return outcome;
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
  const ChildTask task{work, budget};
  return runInChildren({&task, 1}, 1).front();
}

std::vector<ChildOutcome> runInChildren(std::span<const ChildTask> tasks, int parallel) {
  const std::size_t most = static_cast<std::size_t>(std::max(parallel, 1));
  std::vector<ChildOutcome> outcomes(tasks.size());
  std::vector<RunningChild> running;
  // If a pipe or a fork fails, no child of ours is left behind, running or unreaped.
  struct Reaper {
    std::vector<RunningChild>& children;
    ~Reaper() {
      for (RunningChild& child : children) endChild(child, ReadEnd::kAbandoned);
    }
  } reaper{running};
  std::vector<pollfd> waits;
  std::string buffer(1 << 16, '\0');
  for (std::size_t next = 0; next < tasks.size() || !running.empty();) {
    while (next < tasks.size() && running.size() < most) {
      running.push_back(startChild(next, tasks[next]));
      ++next;
    }
    // Wait until a pipe has bytes or closes, or the first wall-clock budget runs out.
    Clock::time_point first_deadline = Clock::time_point::max();
    waits.clear();
    for (const RunningChild& child : running) {
      first_deadline = std::min(first_deadline, child.deadline);
      waits.push_back({child.answer_fd, POLLIN, 0});
    }
    int timeout_ms = -1;
    if (first_deadline != Clock::time_point::max()) {
      const double left = std::chrono::duration<double>(first_deadline - Clock::now()).count();
      // Whole milliseconds, rounded up, so the last wait does not spin at 0 ms.
      timeout_ms = static_cast<int>(std::ceil(std::max(left, 0.0) * 1e3));
    }
    const int ready = poll(waits.data(), waits.size(), timeout_ms);
    if (ready < 0 && errno != EINTR)
      throw std::system_error(errno, std::generic_category(), "poll");
    const Clock::time_point now = Clock::now();
    for (std::size_t k = running.size(); k-- > 0;) {  // backwards: erasing k keeps waits[j < k]
      RunningChild& child = running[k];
      ReadEnd read_end = ReadEnd::kOpen;
      if (ready > 0 && waits[k].revents != 0) read_end = readSome(child, buffer);
      if (read_end == ReadEnd::kOpen && now >= child.deadline) read_end = ReadEnd::kOutOfTime;
      if (read_end == ReadEnd::kOpen) continue;
      outcomes[child.task] = endChild(child, read_end);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  return outcomes;
}

}  // namespace ssch::fit
