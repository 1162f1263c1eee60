// Tests of runInChild and runInChildren (child_process.hpp): the answer's bytes come back whole; a
// child that aborts, loops, blocks on a lock, throws, allocates past its budget or answers past its
// limit is reported, never the caller's end; the child's stderr is silenced; and runInChildren's
// children run side by side, never more than asked, with each outcome in its task's place.
#include "ssch/fit/child_process.hpp"

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ssch::fit {
namespace {

TEST(ChildProcess, AnswersComeBackByteForByte) {
  std::string bytes(3 << 20, '\0');  // larger than a pipe's buffer, with every byte value
  for (std::size_t k = 0; k < bytes.size(); ++k) bytes[k] = static_cast<char>(k * 7919 % 256);
  const ChildOutcome outcome = runInChild([&] { return bytes; }, {});
  EXPECT_EQ(outcome.end, ChildOutcome::End::kAnswered);
  EXPECT_EQ(outcome.answer, bytes);
  EXPECT_EQ(runInChild([] { return std::string(); }, {}).end, ChildOutcome::End::kAnswered);
}

TEST(ChildProcess, AnAbortIsReportedAsItsSignal) {
  const ChildOutcome outcome = runInChild([]() -> std::string { std::abort(); }, {});
  EXPECT_EQ(outcome.end, ChildOutcome::End::kSignal);
  EXPECT_EQ(outcome.signal, SIGABRT);
  EXPECT_TRUE(outcome.answer.empty());
}

TEST(ChildProcess, AnEndlessLoopIsStoppedByTheCpuBudget) {
  ChildBudget budget;
  budget.cpu_seconds = 0.1;
  const auto start = std::chrono::steady_clock::now();
  const ChildOutcome outcome = runInChild(
      []() -> std::string {
        volatile unsigned long turns = 0;
        for (;;) turns = turns + 1;  // volatile: the loop is not optimised away
      },
      budget);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(outcome.end, ChildOutcome::End::kCpuBudget);
  EXPECT_LT(seconds, 30.0);  // 0.1 s of CPU; the wall time allows for a loaded machine
}

TEST(ChildProcess, AnEscapedExceptionIsAnExitCode) {
  const ChildOutcome outcome =
      runInChild([]() -> std::string { throw std::runtime_error("escaped"); }, {});
  EXPECT_EQ(outcome.end, ChildOutcome::End::kExitCode);
  EXPECT_EQ(outcome.exit_code, 2);
}

// The hazard of forking beside other threads: the child inherits a lock that another thread of
// the parent holds, with no thread to release it, and waits on it forever without burning CPU.
// Only the wall-clock budget ends that.
TEST(ChildProcess, AChildBlockedOnALockHeldByAnotherThreadIsStoppedByTheWallBudget) {
  std::mutex lock;
  std::atomic<bool> held{false};
  std::atomic<bool> release{false};
  std::thread holder([&] {
    const std::lock_guard guard(lock);
    held = true;
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  while (!held) std::this_thread::yield();
  ChildBudget budget;
  budget.cpu_seconds = 30.0;  // never reached: the child burns no CPU
  budget.wall_seconds = 0.3;
  const auto start = std::chrono::steady_clock::now();
  const ChildOutcome outcome = runInChild(
      [&] {
        const std::lock_guard guard(lock);  // the parent's holder does not exist in the child
        return std::string("locked");
      },
      budget);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  release = true;
  holder.join();
  EXPECT_EQ(outcome.end, ChildOutcome::End::kWallBudget);
  EXPECT_TRUE(outcome.answer.empty());
  EXPECT_GE(seconds, 0.3);
  EXPECT_LT(seconds, 30.0);
  // With the lock free, the same work answers within the budget, through the same polling read.
  budget.wall_seconds = 30.0;
  const std::string bytes(3 << 20, 'x');  // larger than a pipe's buffer: several polls
  const ChildOutcome free = runInChild(
      [&] {
        const std::lock_guard guard(lock);
        return bytes;
      },
      budget);
  EXPECT_EQ(free.end, ChildOutcome::End::kAnswered);
  EXPECT_EQ(free.answer, bytes);
}

TEST(ChildProcess, AllocatingPastTheMemoryBudgetThrowsInTheChild) {
  if (childUnderSanitizer()) GTEST_SKIP() << "no memory budget under Address- or ThreadSanitizer";
  ChildBudget budget;
  budget.memory_bytes = std::uint64_t{256} << 20;
  const ChildOutcome outcome = runInChild(
      [] {
        try {
          std::vector<char> big(std::size_t{2} << 30, 1);  // 2 GiB
          return std::string("allocated ") + big[12345];
        } catch (const std::bad_alloc&) {
          return std::string("bad_alloc");
        }
      },
      budget);
  EXPECT_EQ(outcome.end, ChildOutcome::End::kAnswered);
  EXPECT_EQ(outcome.answer, "bad_alloc");
  // Within the budget an allocation succeeds.
  const ChildOutcome within = runInChild(
      [] {
        std::vector<char> buffer(std::size_t{64} << 20, 1);  // 64 MiB
        return std::string(1, buffer[12345]);
      },
      budget);
  EXPECT_EQ(within.answer, std::string(1, '\1'));
}

TEST(ChildProcess, AnAnswerPastItsLimitIsCutOffAndTheChildKilled) {
  ChildBudget budget;
  budget.answer_bytes = std::uint64_t{1} << 20;
  budget.wall_seconds = 30.0;  // a child left writing into the full pipe would block until then
  const auto start = std::chrono::steady_clock::now();
  const ChildOutcome outcome =
      runInChild([] { return std::string(std::size_t{4} << 20, 'x'); }, budget);  // 4 MiB
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(outcome.end, ChildOutcome::End::kAnswerTooLong);
  EXPECT_TRUE(outcome.answer.empty());
  EXPECT_LT(seconds, 15.0);  // killed at the limit, not by the wall-clock budget
  // An answer of exactly the limit is read whole, one byte more is not.
  const std::string exact(budget.answer_bytes, 'y');
  const ChildOutcome at_limit = runInChild([&] { return exact; }, budget);
  EXPECT_EQ(at_limit.end, ChildOutcome::End::kAnswered);
  EXPECT_EQ(at_limit.answer, exact);
  EXPECT_EQ(runInChild([&] { return exact + 'z'; }, budget).end, ChildOutcome::End::kAnswerTooLong);
}

TEST(ChildProcess, TheChildsStderrIsSilencedOutsideTheSanitizers) {
  if (childUnderSanitizer()) GTEST_SKIP() << "stderr is kept under Address- or ThreadSanitizer";
  int capture[2];
  ASSERT_EQ(pipe(capture), 0);
  const int saved = dup(STDERR_FILENO);
  dup2(capture[1], STDERR_FILENO);
  const ChildOutcome outcome = runInChild(
      [] {
        std::fputs("a line assimp would print\n", stderr);
        return std::string("done");
      },
      {});
  dup2(saved, STDERR_FILENO);
  close(saved);
  close(capture[1]);
  char buffer[64];
  const ssize_t got = read(capture[0], buffer, sizeof buffer);
  close(capture[0]);
  EXPECT_EQ(outcome.answer, "done");
  EXPECT_EQ(got, 0) << "the child wrote to the caller's stderr";
}

TEST(ChildProcess, ManyChildrenEachEndTheirOwnWayInTheirTasksPlace) {
  ChildBudget looping;
  looping.cpu_seconds = 0.1;
  ChildBudget long_answer;
  long_answer.answer_bytes = 1000;
  const std::string big(3 << 20, 'b');  // larger than a pipe's buffer: read in many rounds
  std::vector<ChildTask> tasks = {
      {[] { return std::string("first"); }, {}},
      {[]() -> std::string { std::abort(); }, {}},
      {[]() -> std::string {
         volatile unsigned long turns = 0;
         for (;;) turns = turns + 1;
       },
       looping},
      {[&] { return big; }, {}},
      {[]() -> std::string { throw std::runtime_error("escaped"); }, {}},
      {[] { return std::string(2000, 'x'); }, long_answer},
      {[] { return std::string("last"); }, {}},
  };
  for (int parallel : {1, 3, 16}) {
    const std::vector<ChildOutcome> outcomes = runInChildren(tasks, parallel);
    ASSERT_EQ(outcomes.size(), tasks.size());
    EXPECT_EQ(outcomes[0].answer, "first");
    EXPECT_EQ(outcomes[1].end, ChildOutcome::End::kSignal);
    EXPECT_EQ(outcomes[1].signal, SIGABRT);
    EXPECT_EQ(outcomes[2].end, ChildOutcome::End::kCpuBudget);
    EXPECT_EQ(outcomes[3].answer, big);
    EXPECT_EQ(outcomes[4].end, ChildOutcome::End::kExitCode);
    EXPECT_EQ(outcomes[5].end, ChildOutcome::End::kAnswerTooLong);
    EXPECT_TRUE(outcomes[5].answer.empty());
    EXPECT_EQ(outcomes[6].answer, "last");
  }
  EXPECT_TRUE(runInChildren({}, 4).empty());
}

// Causal, not timed: the first child can only answer once the second has run, so with room for
// two they run at the same time, and with room for one the first waits until its wall budget ends.
TEST(ChildProcess, ChildrenRunSideBySideUpToTheParallelLimit) {
  int relay[2];
  ASSERT_EQ(pipe(relay), 0);
  // The waiting child's wall budget: long enough never to end it when the two run side by side.
  auto tasks = [&](double wait_seconds) {
    ChildBudget waiting;
    waiting.wall_seconds = wait_seconds;
    return std::vector<ChildTask>{
        {[&] {
           char byte = 0;
           return read(relay[0], &byte, 1) == 1 ? std::string(1, byte) : std::string("none");
         },
         waiting},
        {[&] { return write(relay[1], "!", 1) == 1 ? std::string("sent") : std::string("not"); },
         {}},
    };
  };
  const std::vector<ChildOutcome> side_by_side = runInChildren(tasks(60.0), 2);
  EXPECT_EQ(side_by_side[0].answer, "!");
  EXPECT_EQ(side_by_side[1].answer, "sent");
  const std::vector<ChildOutcome> one_at_a_time = runInChildren(tasks(0.3), 1);
  EXPECT_EQ(one_at_a_time[0].end, ChildOutcome::End::kWallBudget);
  EXPECT_EQ(one_at_a_time[1].answer, "sent");
  close(relay[0]);
  close(relay[1]);
}

TEST(ChildProcess, NoMoreChildrenLiveAtOnceThanAllowed) {
  // Counters in memory that the children share with each other (fork keeps MAP_SHARED shared).
  void* shared = mmap(nullptr, 2 * sizeof(std::atomic<int>), PROT_READ | PROT_WRITE,
                      MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(shared, MAP_FAILED);
  auto* alive = new (shared) std::atomic<int>(0);
  auto* most = new (static_cast<std::atomic<int>*>(shared) + 1) std::atomic<int>(0);
  ASSERT_TRUE(alive->is_lock_free());
  auto work = [&] {
    const int now = alive->fetch_add(1) + 1;
    for (int seen = most->load(); seen < now && !most->compare_exchange_weak(seen, now);) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    alive->fetch_sub(1);
    return std::string("done");
  };
  const std::vector<ChildTask> tasks(12, ChildTask{work, {}});
  for (int parallel : {1, 3}) {
    most->store(0);
    for (const ChildOutcome& outcome : runInChildren(tasks, parallel)) {
      EXPECT_EQ(outcome.answer, "done");
    }
    EXPECT_GE(most->load(), 1);
    EXPECT_LE(most->load(), parallel);
  }
  munmap(shared, 2 * sizeof(std::atomic<int>));
}

}  // namespace
}  // namespace ssch::fit
