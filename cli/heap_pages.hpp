#pragma once

namespace delaylmi::cli {

/// Puts the main heap on transparent huge pages when the kernel allows it on request (see
/// heap_pages.cpp); a no-op where it does not, or when DELAYLMI_NO_HUGE_PAGES is set.
/// Call first in main(), before large allocations.
void prefer_huge_heap_pages();

}  // namespace delaylmi::cli
