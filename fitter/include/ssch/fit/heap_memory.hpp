// How a fitting process's heap takes memory from the kernel and gives it back. Both settings are
// process-wide, so the library makes neither behind its user's back: ssch-fit and the fitter
// benchmark retain freed memory first thing in main, and the mesh loader prefaults the heap only
// inside its own child process (mesh_loader.hpp), which dies after one file.
//
// Both fix the same cost: a fresh 4 KiB page takes a fault when first written, about 10 us each
// on the 2-vCPU VM of the benchmarks (README, "Using ssch-fit on meshes", has the measurements).
#pragma once

#include <cstddef>

namespace ssch::fit {

/// The trim threshold retainFreedMemory sets: a process holds up to this much free heap before
/// it gives any back. Far above one step LP's working set (under 1 MiB for a hull of 2,562
/// corners at n = 8), and small beside a fit's peak (181 MB for a 490,000-vertex scan).
inline constexpr int kRetainedFreeBytes = 64 << 20;

/// Keeps freed heap memory in the process: raises glibc's trim threshold (mallopt
/// M_TRIM_THRESHOLD) to kRetainedFreeBytes.
///
/// Why: lp_solve allocates its working arrays on every solve and frees them after, and the SLP
/// solves one step LP per iteration (step_lp.hpp), thousands per body. glibc hands the top of the
/// heap back to the kernel whenever more than 128 KiB of it is free (brk, or madvise in a
/// thread's arena), so every solve took its memory back with faults that zero it. On panda's
/// URDF at 2 threads that was 12,638 brk and 6,965 madvise calls and 1.1 s of system time in a
/// 2.7 s run (strace -c -f).
///
/// Returns whether it did: false on another C library, or under a sanitizer whose allocator
/// replaces glibc's (the call then changes nothing).
bool retainFreedMemory();

/// Prepares `bytes` of this process's main heap so that the next allocations of up to that much
/// take no page faults: allocates a block from the heap (not a mapping of its own, which free()
/// would unmap), asks the kernel to back it with 2 MiB pages where transparent huge pages allow
/// it ("madvise" or "always" mode), populates it in one call (MADV_POPULATE_WRITE, Linux 5.14),
/// and frees it into a heap that keeps it (retainFreedMemory). Meant for a short-lived process
/// about to call a library that allocates and writes one large buffer: the mesh loader's child,
/// for assimp's OBJ reader.
///
/// Returns whether the block is populated or backed by huge pages; false when neither advice is
/// supported, under a sanitizer, or when the block cannot be allocated (then the allocations
/// only fault as usual).
bool prefaultHeap(std::size_t bytes);

}  // namespace ssch::fit
