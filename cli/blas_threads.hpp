#pragma once
// OpenBLAS's thread count: the one piece of process-wide state delaylmi sets, and only here, in
// the program (the libraries never change it; a program using them chooses its own count).
#include <string>

namespace delaylmi::cli {

/// The program's default, called once by main() before any command runs: one OpenBLAS thread
/// (bitwise reproducible results; the matrices of every command but a large `sdp solve` are too
/// small for more to pay), unless the environment chose a count (OPENBLAS_NUM_THREADS,
/// GOTO_NUM_THREADS, OMP_NUM_THREADS), which OpenBLAS has then already applied.
void use_default_blas_threads();

/// `sdp solve --threads N`: N > 0 threads, or for 0 the environment's count, else one per CPU
/// this process may run on. At most that many CPUs. Returns the reason when the count is
/// refused or OpenBLAS did not start the threads; empty on success.
std::string set_blas_threads(int requested);

/// The CPUs this process may run on (sched_getaffinity), at least 1.
int available_cpus();

/// OpenBLAS's thread count now.
int blas_threads();

/// Threads of this process now (Linux /proc/self/status), or −1 where unknown.
int process_threads();

}  // namespace delaylmi::cli
