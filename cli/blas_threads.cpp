#include "blas_threads.hpp"

#include <cstdlib>
#include <fstream>
#include <string>

#include <fmt/core.h>
#include <sched.h>

// OpenBLAS's own interface (cblas.h declares it too, with the rest of CBLAS).
extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
}

namespace delaylmi::cli {

namespace {

bool thread_count_in_environment() {
  for (const char* name : {"OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS"}) {
    const char* value = std::getenv(name);
    if (value != nullptr && *value != '\0') return true;
  }
  return false;
}

}  // namespace

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  const int cpus = CPU_COUNT(&set);
  return cpus > 0 ? cpus : 1;
}

int blas_threads() { return openblas_get_num_threads(); }

void use_default_blas_threads() {
  if (!thread_count_in_environment()) openblas_set_num_threads(1);
}

std::string set_blas_threads(int requested) {
  const int cpus = available_cpus();
  if (requested < 0 || requested > cpus) {
    return fmt::format(
        "--threads {}: expected 0 (the environment's count, else one per CPU) or 1..{} (the "
        "CPUs this process may run on)",
        requested,
        cpus);
  }
  if (requested == 0) {
    if (thread_count_in_environment()) return {};  // OpenBLAS read it when it loaded
    requested = cpus;
  }
  openblas_set_num_threads(requested);
  if (const int started = openblas_get_num_threads(); started != requested) {
    return fmt::format(
        "--threads {}: OpenBLAS runs {} thread(s) (its build's limit?)", requested, started);
  }
  return {};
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
