// OpenBLAS's worker threads, started on demand rather than while the process loads.
//
// Why: OpenBLAS (linked statically, see CMakeLists.txt DELAYLMI_STATIC_DEPS) starts one worker
// thread per CPU from its load-time constructor, each mapping a 128 MiB buffer, before main
// runs — and the solver then uses one BLAS thread unless `--threads` asks for more
// (sdp::Settings::threads = 1). On this project's 2-CPU machines that start costs ≈ 1 ms of
// the ≈ 10 ms a small SDP (control1) takes from exec to exit.
//
// How: the constructor below has a priority, so it runs before every constructor without one,
// OpenBLAS's gotoblas_init among them (prioritised entries come first in .init_array, whatever
// the link order). If the user has not set a thread count in the environment, it sets
// OPENBLAS_NUM_THREADS=1 for OpenBLAS to read; main() removes it again at once
// (restore_blas_environment), and `--threads N` starts N − 1 workers through
// openblas_set_num_threads. With a shared OpenBLAS, whose constructor runs before any of the
// executable's, the setting simply comes too late and changes nothing.
//
// Consequence for the other commands (receptance, place, statespace, teleop), which call
// OpenBLAS through Eigen without a thread setting of their own: they now run it on one thread
// too, as `sdp solve` always did, unless the environment sets a count. Their matrices are
// small (tens of rows), so OpenBLAS's threads brought no speed, and on a loaded machine they
// cost much (receptance tc1, GA, next to a compiler on the other core: 11–19 s with them,
// 6–7 s without); results no longer depend on the number of CPUs (before: last-digit
// differences in the receptance roots).
#include "blas_threads.hpp"

#include <cstdlib>
#include <fstream>
#include <string>

#include <sched.h>

namespace delaylmi::cli {

namespace {

bool g_deferred = false;
bool g_was_empty = false;  // OPENBLAS_NUM_THREADS was set, but empty: restored as such

bool thread_count_in_environment() {
  for (const char* name : {"OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS"}) {
    const char* value = std::getenv(name);
    if (value != nullptr && *value != '\0') return true;
  }
  return false;
}

__attribute__((constructor(101))) void defer_blas_threads() {
  if (thread_count_in_environment()) return;
  // Set but empty counts as unset for OpenBLAS too (one worker per CPU), so it is overwritten.
  g_was_empty = std::getenv("OPENBLAS_NUM_THREADS") != nullptr;
  g_deferred = setenv("OPENBLAS_NUM_THREADS", "1", 1) == 0;
}

}  // namespace

void restore_blas_environment() {
  if (!g_deferred) return;
  if (g_was_empty) {
    setenv("OPENBLAS_NUM_THREADS", "", 1);
  } else {
    unsetenv("OPENBLAS_NUM_THREADS");
  }
}

int blas_threads_for(int requested) {
  if (requested > 0 || !g_deferred) return requested;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  const int cpus = CPU_COUNT(&set);
  return cpus > 0 ? cpus : 1;
}

int process_threads() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Threads:", 0) == 0) {
      try {
        return std::stoi(line.substr(8));
      } catch (const std::exception&) {
        return -1;
      }
    }
  }
  return -1;
}

}  // namespace delaylmi::cli
