// Process set-up: the heap of the main thread on transparent huge pages where the kernel
// offers them on request (THP mode "madvise", Debian's default).
//
// Why: the solver's dense blocks and Schur matrices are first touched page by page; on the
// virtual machines this project runs on a 4 KiB page fault costs ≈ 7 µs, 10–15 % of the wall
// time of mid-size SDPLIB problems (theta3: 7 500 faults; mcp250-1: 5 000). glibc's tunable
// glibc.malloc.hugetlb=1 does the same but only through the environment before exec.
//
// How: large blocks are served from the brk heap (not from separate mmaps), the heap is
// grown in steps of kTopPad and never trimmed, and the first such step is advised
// MADV_HUGEPAGE. Later growth beyond it uses normal pages (a new mapping without the advice).
// Every step is best effort: on failure the process simply keeps 4 KiB pages.
#include "heap_pages.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace delaylmi::cli {

namespace {
constexpr std::size_t kMiB = std::size_t{1} << 20;
constexpr std::size_t kTopPad = 64 * kMiB;
constexpr std::uintptr_t kHugePage = 2 * kMiB;
}  // namespace

void prefer_huge_heap_pages() {
  if (const char* off = std::getenv("DELAYLMI_NO_HUGE_PAGES"); off != nullptr && *off != '\0') {
    return;
  }
  // 32 MiB is glibc's upper limit for the threshold; blocks above it stay separate mmaps.
  if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(32 * kMiB)) == 0) return;
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(512 * kMiB));
  mallopt(M_TOP_PAD, static_cast<int>(kTopPad));
  void* const before = sbrk(0);
  // One allocation larger than the heap's free top forces a brk step of kTopPad + 1 MiB
  // (volatile: the compiler may otherwise drop a malloc/free pair whose block is unused).
  void* volatile probe = std::malloc(kMiB);
  std::free(probe);
  void* const after = sbrk(0);
  if (before == reinterpret_cast<void*>(-1) || after == reinterpret_cast<void*>(-1)) return;
  const auto lo = (reinterpret_cast<std::uintptr_t>(before) + kHugePage - 1) & ~(kHugePage - 1);
  const auto hi = reinterpret_cast<std::uintptr_t>(after) & ~(kHugePage - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

}  // namespace delaylmi::cli
