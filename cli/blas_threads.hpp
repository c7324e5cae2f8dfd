#pragma once

namespace delaylmi::cli {

/// The number of BLAS threads to hand to sdp::Settings::threads for a `--threads` value:
/// N > 0 is N; 0 ("what the environment says") is 0 when the environment chose a count
/// (OPENBLAS_NUM_THREADS, GOTO_NUM_THREADS, OMP_NUM_THREADS), otherwise every CPU this process
/// may run on — OpenBLAS's own default, which blas_threads.cpp defers at load time.
int blas_threads_for(int requested);

/// Undoes the start-up setting of blas_threads.cpp in the environment (child processes see the
/// user's environment). Call first in main().
void restore_blas_environment();

/// Threads of this process now (Linux /proc/self/status), or −1 where unknown: the main
/// thread plus the BLAS workers started so far.
int process_threads();

}  // namespace delaylmi::cli
