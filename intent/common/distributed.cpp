#include "intent/common/distributed.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "intent/common/error.hpp"

#ifdef INTENT_WITH_MPI
#include <mpi.h>
#endif

namespace intent::distributed {
namespace {

int g_rank = 0, g_size = 1;
double g_communication_seconds = 0.0;

#ifdef INTENT_WITH_MPI
bool g_started = false;

// Launchers announce themselves in the environment of the processes they
// start: OpenMPI's mpirun, MPICH / Intel MPI (PMI), and PMIx launchers such as
// srun --mpi=pmix. (Not SLURM_* alone: a batch script's own shell has those.)
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

// The launcher says which rank this process is; MPI must agree. It does not
// when MPI_Comm_rank binds to another library's stub (MUMPS' sequential
// build exports one that answers 0): every rank would then act as rank 0.
void check_rank_against_launcher(int rank) {
  const char* said = nullptr;
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if ((said = std::getenv(v))) break;
  if (said && std::atoi(said) != rank)
    throw Error("", "mpi",
                "the launcher started this process as rank " + std::string(said) + " but MPI_Comm_rank says " +
                    std::to_string(rank) + ": the binary binds MPI to another library's stub (link order)");
}
#endif

}  // namespace

void init(int* argc, char*** argv) {
#ifdef INTENT_WITH_MPI
  if (g_started || !launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  // Errors come back as return codes, turned into intent::Error (and, from
  // main, into an abort of the whole job) instead of killing this rank alone.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_started = true;
  check_rank_against_launcher(g_rank);
  std::atexit(finalize);
#else
  (void)argc, (void)argv;
#endif
}

void finalize() {
#ifdef INTENT_WITH_MPI
  if (!g_started) return;
  g_started = false;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
#endif
}

int rank() { return g_rank; }
int size() { return g_size; }

int cores_per_rank() {
  int local = g_size;
  for (const char* v : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "PMIX_LOCAL_SIZE"})
    if (const char* value = std::getenv(v); value && g_size > 1) {
      local = std::atoi(value);
      break;
    }
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, cores / std::max(1, local));
}

std::pair<int, int> slice(int count) {
  const long long n = count;
  return {static_cast<int>(n * g_rank / g_size), static_cast<int>(n * (g_rank + 1) / g_size)};
}

double communication_seconds() { return g_communication_seconds; }

std::vector<double> all_gather(const std::vector<double>& local) {
  if (g_size == 1) return local;
#ifdef INTENT_WITH_MPI
  const auto began = std::chrono::steady_clock::now();
  struct Timer {
    std::chrono::steady_clock::time_point began;
    ~Timer() {
      g_communication_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    }
  } timer{began};
  std::vector<int> counts(g_size), offsets(g_size);
  const int mine = static_cast<int>(local.size());
  if (MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD) != MPI_SUCCESS)
    throw Error("", "mpi", "MPI_Allgather of the block sizes failed (a rank is gone?)");
  int total = 0;
  for (int r = 0; r < g_size; ++r) offsets[r] = total, total += counts[r];
  std::vector<double> all(static_cast<std::size_t>(total));
  if (MPI_Allgatherv(local.data(), mine, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                     MPI_COMM_WORLD) != MPI_SUCCESS)
    throw Error("", "mpi", "MPI_Allgatherv of the gradients failed (a rank is gone?)");
  return all;
#else
  return local;
#endif
}

void abort_job(int code) {
#ifdef INTENT_WITH_MPI
  if (g_started && g_size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#else
  (void)code;
#endif
}

}  // namespace intent::distributed
