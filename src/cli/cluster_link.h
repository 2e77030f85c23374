// The command line's link to src/cluster: empty (one machine) unless finforge was built with MPI and
// started by mpirun with several ranks.
#pragma once

#include <functional>

#include "evolve/experiment.h"
#include "optim/batch_evaluator.h"

namespace finforge::cli {

using BackendFactory = std::function<ComputeBackend(const ExperimentDef&, const Problem&)>;

// Called first thing in main(): under mpirun, starts MPI; on a worker rank, serves simulations and
// returns its exit status (main returns it); otherwise returns -1 and the command runs as usual.
int start_cluster(int& argc, char**& argv);
// Stops the workers and MPI (rank 0, at the end of main).
void stop_cluster();
// The backend evolve and run use: the MPI ranks, or empty for this machine's threads.
BackendFactory cluster_backend();
// How many ranks simulate (1 without MPI).
int cluster_ranks();

}  // namespace finforge::cli
