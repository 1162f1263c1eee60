#include "ssch/fit/heap_memory.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>

#include "ssch/fit/child_process.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#endif

namespace ssch::fit {

bool retainFreedMemory() {
#if defined(__GLIBC__)
  // AddressSanitizer and ThreadSanitizer bring their own allocators, which ignore mallopt.
  if (childUnderSanitizer()) return false;
  return mallopt(M_TRIM_THRESHOLD, kRetainedFreeBytes) == 1;
#else
  return false;
#endif
}

bool prefaultHeap(std::size_t bytes) {
#if defined(__GLIBC__)
  if (!retainFreedMemory()) return false;  // also false under a sanitizer
  // 2 MiB more than asked, so that a huge-page-aligned span still covers `bytes` after the block's
  // unaligned start.
  constexpr std::size_t kHugePage = std::size_t{2} << 20;
  const std::size_t block_bytes = bytes + kHugePage;
  // Requests from this size up are mapped on their own and unmapped by free(). 32 MiB is the
  // largest threshold glibc accepts on 64 bits (4 MiB x sizeof(long)).
  constexpr std::size_t kMmapThreshold = std::size_t{32} << 20;
  if (block_bytes >= kMmapThreshold || mallopt(M_MMAP_THRESHOLD, kMmapThreshold) != 1) {
    return false;
  }
  void* block = std::malloc(block_bytes);
  if (block == nullptr) return false;
  // madvise takes whole pages: the span of pages inside the block.
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto start = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t begin = (start + page - 1) & ~(page - 1);
  const std::uintptr_t end = (start + block_bytes) & ~(page - 1);
  void* span = reinterpret_cast<void*>(begin);
  // Both are advice: a kernel without transparent huge pages, or older than 5.14, refuses one
  // with EINVAL (and older C library headers lack MADV_POPULATE_WRITE); the pages then fault as
  // usual.
  bool huge = false;
  bool populated = false;
#ifdef MADV_HUGEPAGE
  huge = madvise(span, end - begin, MADV_HUGEPAGE) == 0;
#endif
#ifdef MADV_POPULATE_WRITE
  populated = madvise(span, end - begin, MADV_POPULATE_WRITE) == 0;
#endif
  std::free(block);
  return huge || populated;
#else
  (void)bytes;
  return false;
#endif
}

}  // namespace ssch::fit
