// heap_memory.hpp against the kernel's own counts: the program break for retainFreedMemory, the
// page faults of a child process (getrusage) for prefaultHeap.
#include "ssch/fit/heap_memory.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "ssch/fit/child_process.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ssch::fit {
namespace {

/// The end of the main arena's heap (the program break).
std::uintptr_t programBreak() {
  return reinterpret_cast<std::uintptr_t>(sbrk(0));
}

/// How far the program break falls when 4 MB of 32 KB blocks, each below glibc's mmap threshold
/// and so taken from the heap, are allocated, written and freed, newest first, on this thread
/// (the main arena).
std::uintptr_t breakFallAfterFreeing() {
  constexpr std::size_t kBlock = 32 << 10;
  std::vector<void*> blocks(128);
  for (void*& block : blocks) {
    block = std::malloc(kBlock);
    std::memset(block, 1, kBlock);  // a block in use, as lp_solve's are
  }
  const std::uintptr_t top = programBreak();
  for (auto block = blocks.rbegin(); block != blocks.rend(); ++block) std::free(*block);
  return top - programBreak();
}

TEST(HeapMemory, FreedHeapStaysInTheProcess) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "mallopt is glibc's";
#else
  if (childUnderSanitizer()) GTEST_SKIP() << "the sanitizer's allocator ignores mallopt";
  // The control: at glibc's default threshold (128 KB), the 4 MB freed go back to the kernel.
  ASSERT_EQ(mallopt(M_TRIM_THRESHOLD, 128 << 10), 1);
  EXPECT_GT(breakFallAfterFreeing(), std::uintptr_t{1} << 20);
  ASSERT_TRUE(retainFreedMemory());
  EXPECT_EQ(breakFallAfterFreeing(), 0u);
  EXPECT_EQ(breakFallAfterFreeing(), 0u);  // and again: the second round reuses the first's
#endif
}

/// The minor page faults a child process takes to allocate and write a buffer as large as assimp's
/// OBJ stream cache (16 MiB), after `prepare` ran in it.
long faultsOfLargeBuffer(bool prepare) {
  const ChildOutcome outcome = runInChild(
      [prepare] {
        if (prepare && !prefaultHeap(std::size_t{16} << 20)) return std::string("unsupported");
        rusage before{};
        getrusage(RUSAGE_SELF, &before);
        std::vector<char> buffer(std::size_t{16} << 20, '\n');  // written, as assimp's is
        rusage after{};
        getrusage(RUSAGE_SELF, &after);
        if (buffer.back() != '\n') return std::string("unwritten");  // read: the buffer is kept
        return std::to_string(after.ru_minflt - before.ru_minflt);
      },
      ChildBudget{});
  EXPECT_EQ(outcome.end, ChildOutcome::End::kAnswered);
  EXPECT_NE(outcome.answer, "unwritten");
  if (outcome.answer == "unsupported") return -1;
  return std::stol(outcome.answer);
}

TEST(HeapMemory, APrefaultedHeapTakesNoFaultsForTheBufferItWasMadeFor) {
  // The control: 4,096 fresh (or copy-on-write) 4 KiB pages, one fault each.
  EXPECT_GE(faultsOfLargeBuffer(false), 4000);
  const long prefaulted = faultsOfLargeBuffer(true);
  if (prefaulted < 0) GTEST_SKIP() << "no huge pages or MADV_POPULATE_WRITE here, or a sanitizer";
  // Populated: none. Backed by huge pages alone: 8 of them, plus up to 511 small pages before the
  // first 2 MiB boundary.
  EXPECT_LE(prefaulted, 600);
}

}  // namespace
}  // namespace ssch::fit
