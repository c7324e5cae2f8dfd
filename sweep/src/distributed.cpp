// Sweeps across machines (sweep/distributed.hpp): rank 0 hands out points and writes the
// results file, the other ranks compute. Built with MPI when CMake finds it.
#include <sweep/distributed.hpp>

#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "results_writer.hpp"

#ifdef DELAYLMI_WITH_MPI
// The calls below use MPI's name-shifted interface (PMPI_Init, …; MPI standard §15.2), which
// every implementation provides: the sequential MUMPS that Ipopt links exports stubs named
// MPI_Init, MPI_Comm_rank and MPI_Finalize (libdmumps_seq), and which of two definitions of
// MPI_Init the program binds to would otherwise depend on the order of the link line.
#include <mpi.h>
#endif

namespace delaylmi::sweep {

Launch detect_launch() {
  // The rank count the launcher gives its processes: Open MPI's mpirun, MPICH/Hydra and Slurm
  // (PMI), PMIx.
  Launch l;
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_NTASKS"}) {
    if (const char* v = std::getenv(name)) {
      const int size = std::atoi(v);
      if (size > 0) {
        l.size = size;
        l.launcher_variable = name;
        break;
      }
    }
  }
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK", "SLURM_PROCID"}) {
    if (const char* v = std::getenv(name)) {
      l.rank = std::atoi(v);
      break;
    }
  }
  return l;
}

#ifndef DELAYLMI_WITH_MPI

bool built_with_mpi() { return false; }

RunSummary run_sweep_distributed(const SweepSpec&, const RunOptions&, bool* coordinator) {
  if (coordinator != nullptr) *coordinator = true;
  throw std::invalid_argument(
      "this delaylmi was built without MPI, so it cannot share a sweep between the ranks of "
      "mpirun or srun: install Open MPI (libopenmpi-dev) and build again, or run the sweep "
      "without mpirun (it uses the cores of one machine, --jobs)");
}

#else

namespace {

enum Tag : int { kReady = 1, kResult = 2, kWork = 3, kStop = 4 };

void send_string(const std::string& s, int to, int tag) {
  PMPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_string(int from, int tag, MPI_Status* status) {
  MPI_Status probe;
  PMPI_Probe(from, tag, MPI_COMM_WORLD, &probe);
  int count = 0;
  PMPI_Get_count(&probe, MPI_CHAR, &count);
  std::string s(static_cast<std::size_t>(count), '\0');
  PMPI_Recv(s.data(), count, MPI_CHAR, probe.MPI_SOURCE, probe.MPI_TAG, MPI_COMM_WORLD, status);
  return s;
}

/// The other ranks: ask for a point, compute it, send its row, until told to stop.
void work(const SweepSpec& spec) {
  send_string("", 0, kReady);
  while (true) {
    unsigned long long index = 0;
    MPI_Status status;
    PMPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kStop) return;
    send_string(csv_row(evaluate_point(spec, static_cast<std::size_t>(index))), 0, kResult);
  }
}

}  // namespace

bool built_with_mpi() { return true; }

RunSummary run_sweep_distributed(const SweepSpec& spec, const RunOptions& options,
                                 bool* coordinator) {
  int initialised = 0;
  PMPI_Initialized(&initialised);
  if (initialised == 0) {
    const int rc = PMPI_Init(nullptr, nullptr);
    if (rc != MPI_SUCCESS) throw std::runtime_error("sweep: MPI_Init failed");
  }
  int rank = 0;
  int size = 1;
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank);
  PMPI_Comm_size(MPI_COMM_WORLD, &size);
  if (coordinator != nullptr) *coordinator = rank == 0;
  RunSummary summary;
  if (size < 2) {
    summary = run_sweep(spec, options);
    PMPI_Finalize();
    return summary;
  }
  if (rank != 0) {
    work(spec);
    PMPI_Finalize();
    return summary;
  }
  // Rank 0: the same results file, resumption and progress as on one machine; the points go
  // to whichever rank asks next. On an error (the results file refused, a row that does not
  // read back) every rank is told to stop before the error is reported.
  int stopped = 0;
  const auto stop = [&](int to) {
    const unsigned long long none = 0;
    PMPI_Send(&none, 1, MPI_UNSIGNED_LONG_LONG, to, kStop, MPI_COMM_WORLD);
    ++stopped;
  };
  const auto next_message = [&](MPI_Status* status) {
    return receive_string(MPI_ANY_SOURCE, MPI_ANY_TAG, status);
  };
  try {
    ResultsWriter writer(spec, options);
    const std::vector<std::size_t> pending = writer.pending(options.max_points);
    std::size_t next = 0;
    while (stopped < size - 1) {
      MPI_Status status;
      const std::string message = next_message(&status);
      if (status.MPI_TAG == kResult) {
        std::string why;
        std::optional<PointResult> r = parse_row(spec, message, &why);
        if (!r) {
          throw std::runtime_error("sweep: rank " + std::to_string(status.MPI_SOURCE) +
                                   " sent a row that does not read back: " + why);
        }
        writer.add(std::move(*r));
      }
      if (next < pending.size()) {
        const auto index = static_cast<unsigned long long>(pending[next++]);
        PMPI_Send(&index, 1, MPI_UNSIGNED_LONG_LONG, status.MPI_SOURCE, kWork, MPI_COMM_WORLD);
      } else {
        stop(status.MPI_SOURCE);
      }
    }
    summary = writer.finish();
  } catch (...) {
    // Each rank still running sends one more message (ready, or the row of its point).
    while (stopped < size - 1) {
      MPI_Status status;
      (void)next_message(&status);
      stop(status.MPI_SOURCE);
    }
    PMPI_Finalize();
    throw;
  }
  PMPI_Finalize();
  return summary;
}

#endif

}  // namespace delaylmi::sweep
