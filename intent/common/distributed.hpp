#pragma once
// Data-parallel meta-training over MPI (issue: distributed meta-training).
// The same binary runs as one process when it was not started by mpirun or
// srun (or was built without MPI): then the world is rank 0 of 1 and every
// call here is a local no-op. MPI itself stays out of this header.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace intent::distributed {

/// Starts MPI when this process was launched by an MPI launcher (mpirun,
/// mpiexec, srun: detected from the environment they set) and the build has
/// MPI; otherwise does nothing. Call once, first thing in main().
void init(int* argc, char*** argv);
/// Ends MPI if init() started it (registered with atexit by init()).
void finalize();

int rank();
int size();
inline bool is_root() { return rank() == 0; }

/// The cores this rank may use: the machine's hardware threads divided by
/// the ranks on this machine (the launcher's local size; all ranks when it
/// says none), at least 1. The default for worker threads.
int cores_per_rank();

/// The tasks [begin, end) of `count` this rank computes: contiguous slices in
/// rank order, sizes differing by at most one.
std::pair<int, int> slice(int count);

/// Every rank's `local` (each of any length), concatenated in rank order, on
/// every rank. With ranks owning slices in order, per-task blocks come out in
/// task order whatever the number of ranks, so that sums over them can be
/// taken in one fixed order. Throws intent::Error if the communication fails.
std::vector<double> all_gather(const std::vector<double>& local);

/// Seconds this process has spent in all_gather, waiting for slower ranks
/// included: the communication (and imbalance) share of a run.
double communication_seconds();

/// Stops every rank of the job with `code` (MPI_Abort) when there are several;
/// returns otherwise. For an error one rank met while the others wait.
void abort_job(int code);

}  // namespace intent::distributed
