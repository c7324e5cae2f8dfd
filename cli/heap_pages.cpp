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
// MADV_HUGEPAGE from kSmallPagesLead bytes after its start on (the break is first moved so
// that this point is a huge-page boundary; before that, the distance to the next boundary was
// left to chance, 0–2 MiB of 4 KiB pages: all the heap a small problem uses — truss2 took
// 190 heap faults, ≈ 1.7 ms of 11, now one huge-page fault). Later growth beyond the step uses
// normal pages (a new mapping without the advice). Every step is best effort: on failure the
// process simply keeps 4 KiB pages.
#include "heap_pages.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

namespace delaylmi::cli {

namespace {
constexpr std::size_t kMiB = std::size_t{1} << 20;
constexpr std::size_t kTopPad = 64 * kMiB;
constexpr std::uintptr_t kHugePage = 2 * kMiB;
constexpr std::size_t kPage = 4096;
// The heap's first bytes from the set-up on stay on 4 KiB pages (with what is left of the heap
// start-up made): one huge-page fault costs about as much as 40–50 small ones here (zeroing
// 2 MiB), so a process that touches little heap (truss1: ≈ 30 pages) is better off without.
constexpr std::size_t kSmallPagesLead = 128 * 1024;
}  // namespace

void prefer_huge_heap_pages() {
  if (const char* off = std::getenv("DELAYLMI_NO_HUGE_PAGES"); off != nullptr && *off != '\0') {
    return;
  }
  // 32 MiB is glibc's upper limit for the threshold; blocks above it stay separate mmaps.
  if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(32 * kMiB)) == 0) return;
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(512 * kMiB));
  mallopt(M_TOP_PAD, static_cast<int>(kTopPad));
  // The probe below must be larger than the heap's free top chunk (else malloc serves it
  // without growing the heap); keepcost is that chunk's size.
  const std::size_t probe_size = mallinfo2().keepcost + kPage;
  const std::size_t lead = std::max(kSmallPagesLead, (probe_size + 2 * kPage) & ~(kPage - 1));
  // Move the break (address space only: nothing touches the gap) so that the heap's growth
  // starts `lead` bytes below a huge-page boundary. glibc's malloc treats the moved break as a
  // foreign sbrk: its next growth starts there, and the old top is freed as an ordinary chunk.
  void* const start = sbrk(0);
  if (start == reinterpret_cast<void*>(-1)) return;
  const auto start_address = reinterpret_cast<std::uintptr_t>(start);
  const auto target = ((start_address + lead + kHugePage - 1) & ~(kHugePage - 1)) - lead;
  if (target > start_address &&
      sbrk(static_cast<std::intptr_t>(target - start_address)) == reinterpret_cast<void*>(-1)) {
    return;
  }
  void* const before = sbrk(0);
  // An allocation larger than the free top forces a brk step of kTopPad + probe_size. Its
  // chunk header and the new top's header are written at once, before the advice: they must
  // lie below the boundary (a 2 MiB range with a 4 KiB page in it is not given a huge page
  // later), hence probe_size < lead. (volatile: the compiler may otherwise drop a malloc/free
  // pair whose block is unused.)
  void* volatile probe = std::malloc(probe_size);
  std::free(probe);
  void* const after = sbrk(0);
  if (before == reinterpret_cast<void*>(-1) || after == reinterpret_cast<void*>(-1)) return;
  const auto lo = (reinterpret_cast<std::uintptr_t>(before) + kHugePage - 1) & ~(kHugePage - 1);
  const auto hi = reinterpret_cast<std::uintptr_t>(after) & ~(kHugePage - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

}  // namespace delaylmi::cli
