// Evaluates a batch of genomes on all cores. The one seam between the optimisers and the compute:
// a later backend that spreads evaluations over machines implements the same evaluate().
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "core/thread_pool.h"
#include "optim/optimizer.h"

namespace finforge {

// Computes the evaluations of distinct genomes, results in the same order: the part of the evaluator
// that a cluster backend (src/cluster, MPI) replaces. The default runs them on the thread pool.
using ComputeBackend =
    std::function<void(const std::vector<const Genes*>& genomes, std::vector<Evaluation>& results)>;

class BatchEvaluator {
 public:
  // cache_capacity: how many distinct genomes are remembered (oldest forgotten first), so that a
  // genome seen again is not simulated twice while memory stays bounded over a long run.
  BatchEvaluator(const Problem& problem, int threads, std::size_t cache_capacity = 1 << 16);
  // The same cache in front of another backend (the problem is not called here).
  BatchEvaluator(const Problem& problem, ComputeBackend backend, std::size_t cache_capacity = 1 << 16);

  // Results in batch order. Deterministic whatever the thread count: each result depends only on
  // its genome.
  std::vector<Evaluation> evaluate(const std::vector<Genes>& batch);

  long simulations() const { return simulations_; }
  long cache_hits() const { return cache_hits_; }
  int threads() const { return pool_.size(); }

 private:
  const Problem& problem_;
  ThreadPool pool_;
  ComputeBackend backend_;
  std::size_t capacity_;
  std::map<Genes, Evaluation> cache_;
  std::deque<Genes> insertion_order_;
  long simulations_ = 0, cache_hits_ = 0;
};

}  // namespace finforge
