// Running untrusted work in a child process, with memory and CPU budgets. ssch-fit reads every
// mesh this way: assimp aborts, crashes or loops forever on some hostile files, and a header may
// declare billions of vertices (mesh_loader.hpp).
//
// runInChild forks. The child runs `work` and sends the bytes it returns through a close-on-exec
// pipe. It then ends with _exit(0), so no atexit handler or stdio buffer of the parent runs twice.
// The parent reads until the pipe closes, reaps the child and reports how it ended. The child:
//  - has RLIMIT_AS = the address space it inherits + ChildBudget::memory_bytes, so an allocation
//    past the budget throws std::bad_alloc in `work`. This is not applied under Address- or
//    ThreadSanitizer, whose shadow memory takes terabytes of address space and whose allocators
//    die instead of throwing (childUnderSanitizer);
//  - is stopped by SIGPROF after ChildBudget::cpu_seconds of user and system time (ITIMER_PROF
//    counts microseconds, where RLIMIT_CPU counts whole seconds; a loop burns CPU);
//  - is killed by the parent after ChildBudget::wall_seconds of real time. A child that blocks
//    burns no CPU: fork copies a lock that another thread of the parent held at that moment, held
//    for good (a logger's or a locale's), and the child waits on it forever;
//  - is killed by the parent once its answer passes ChildBudget::answer_bytes. The parent holds
//    the whole answer in memory, so without this limit a child gone wrong that keeps writing
//    would fill the parent's memory, not its own;
//  - writes no core file;
//  - sends its stderr to /dev/null, because assimp prints its failed assertion before it aborts
//    and the caller reports that in one line. Under those sanitizers stderr is kept, so that their
//    own reports stay visible.
//
// runInChildren runs several such works at once, all forked from the calling thread (which waits
// on all their pipes with one poll), so that reading many meshes takes the time of the slowest
// few rather than of all.
//
// fork copies only the calling thread. In a program that runs other threads, `work` must not need
// a lock that one of them may hold (ssch-fit reads every mesh before it starts threads); if it
// does, the wall-clock budget ends the wait.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace ssch::fit {

struct ChildBudget {
  std::uint64_t memory_bytes = 0;  ///< address space beyond what the child inherits; 0: no limit
  double cpu_seconds = 0.0;        ///< user + system time; 0: no limit
  double wall_seconds = 0.0;       ///< real time from the fork; 0: no limit
  std::uint64_t answer_bytes = 0;  ///< the longest answer the parent reads; 0: no limit
};

struct ChildOutcome {
  enum class End {
    kAnswered,       ///< `work` returned; `answer` holds its bytes
    kSignal,         ///< the child died of `signal` (SIGSEGV, SIGABRT, ...)
    kCpuBudget,      ///< the CPU budget ran out
    kWallBudget,     ///< the wall-clock budget ran out (the parent killed the child)
    kAnswerTooLong,  ///< the answer passed ChildBudget::answer_bytes (the parent killed the child)
    kExitCode,       ///< the child exited with `exit_code` without answering: an exception escaped
                     ///< `work` (exit code 2), or a sanitizer report (AddressSanitizer's is 1)
  };
  End end = End::kAnswered;
  std::string answer;
  int signal = 0;
  int exit_code = 0;
};

/// One work for runInChildren, with its own budget.
struct ChildTask {
  std::function<std::string()> work;
  ChildBudget budget;
};

/// Runs `work` in a child process with `budget` (see above). Throws std::system_error if the pipe
/// or the child cannot be made.
ChildOutcome runInChild(const std::function<std::string()>& work, const ChildBudget& budget);

/// Runs every task in its own child process, as runInChild does, with at most `parallel` (>= 1)
/// children alive at a time; the tasks start in their order. The outcomes are in the order of
/// `tasks`. Throws std::system_error if a pipe or a child cannot be made, after killing and
/// reaping the children already started.
std::vector<ChildOutcome> runInChildren(std::span<const ChildTask> tasks, int parallel);

/// Whether this build runs under Address- or ThreadSanitizer. Then a child has no memory budget
/// (ChildBudget::memory_bytes is ignored), keeps its stderr, and a crash in it is reported by the
/// sanitizer, which ends the child with an exit code (kExitCode) instead of the signal.
bool childUnderSanitizer();

}  // namespace ssch::fit
