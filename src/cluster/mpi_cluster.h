// Evolution on a cluster over MPI (Open MPI): `mpirun -np K finforge evolve ...` (or `run`). Rank 0 runs
// the command as on one machine (the optimiser, the genome cache, the checkpoints, every output); each
// batch of distinct genomes is dealt to the ranks dynamically, rank 0 included: a rank that finishes is
// given the next genome (two are kept in flight per worker), so fast and slow designs balance. Genomes
// and results travel as raw doubles with their batch index. A result depends only on its genome, so the
// outputs are the same bytes for any number of ranks and threads (the same binary on every node).
//
// Messages (MPI_COMM_WORLD): rank 0 -> worker: kProblem (the experiment as JSON text), kWork (index,
// genes), kStop; worker -> rank 0: kResult (index, valid, fitness, objective count, objectives).
// A worker that dies ends the whole job (Open MPI's default error handler); the checkpoint of the last
// whole generation stays, and `--resume` continues it on any number of ranks.
#pragma once

#include "evolve/experiment.h"
#include "optim/batch_evaluator.h"

namespace finforge::cluster {

// True when this process was started by mpirun (or srun) as one of two or more ranks.
bool launched_with_several_ranks();

// MPI_Init on construction; on destruction rank 0 tells every worker to stop, then MPI_Finalize.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

// A worker rank's life: serve simulations for rank 0 until told to stop. Returns the exit status.
int serve_simulations();

// Rank 0: a backend that sends the experiment to every worker, then deals each batch over all ranks.
ComputeBackend make_mpi_backend(const ExperimentDef& experiment, const Problem& problem);

// How many simulations each rank ran in this process's last batches (rank 0 first): for the
// measurements of docs/cluster.md.
std::vector<long> simulations_per_rank();

}  // namespace finforge::cluster
