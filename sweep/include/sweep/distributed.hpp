#pragma once
/// \file
/// Sweeps across machines: `mpirun -np R delaylmi sweep FILE --out results.csv`. Rank 0 hands
/// out points one at a time to whichever rank asks next and writes the results file (the same
/// file, resumption and rows as on one machine); ranks 1 … R−1 compute one point at a time, on
/// one OpenBLAS thread. A rank that dies ends the job (Open MPI's default); the rows written
/// until then stay, and a rerun resumes.

#include <string>

#include <sweep/runner.hpp>

namespace delaylmi::sweep {

/// How this process was started: by an MPI launcher (mpirun, srun) with `size` ranks, read from
/// the launcher's environment (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_SIZE, SLURM_NTASKS).
struct Launch {
  int size = 1;
  int rank = 0;  // OMPI_COMM_WORLD_RANK, PMI_RANK, PMIX_RANK or SLURM_PROCID
  std::string launcher_variable;  // the variable that gave `size` (empty: none)
  [[nodiscard]] bool distributed() const { return size > 1; }
};
[[nodiscard]] Launch detect_launch();

/// Whether this build has MPI (CMake found it).
[[nodiscard]] bool built_with_mpi();

/// The sweep shared between the MPI ranks; every rank calls it. On rank 0 (`*coordinator`
/// true) the summary of the run; on the others an empty summary. Initialises and finalises
/// MPI. Without MPI in the build: std::invalid_argument saying so.
[[nodiscard]] RunSummary run_sweep_distributed(const SweepSpec& spec, const RunOptions& options,
                                               bool* coordinator);

}  // namespace delaylmi::sweep
