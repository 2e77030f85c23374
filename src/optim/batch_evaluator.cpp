#include "optim/batch_evaluator.h"

namespace finforge {

BatchEvaluator::BatchEvaluator(const Problem& problem, int threads, std::size_t cache_capacity)
    : problem_(problem), pool_(threads), capacity_(cache_capacity) {
  backend_ = [this](const std::vector<const Genes*>& genomes, std::vector<Evaluation>& results) {
    pool_.parallel_for(genomes.size(), [&](std::size_t k) { results[k] = problem_.evaluate(*genomes[k]); });
  };
}

BatchEvaluator::BatchEvaluator(const Problem& problem, ComputeBackend backend, std::size_t cache_capacity)
    : problem_(problem), pool_(1), backend_(std::move(backend)), capacity_(cache_capacity) {}

std::vector<Evaluation> BatchEvaluator::evaluate(const std::vector<Genes>& batch) {
  std::vector<Evaluation> out(batch.size());
  // Distinct genomes not in the cache, each simulated once; duplicates within the batch share it.
  std::map<Genes, std::size_t> pending_index;
  std::vector<const Genes*> pending;
  std::vector<std::size_t> slot(batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (const auto hit = cache_.find(batch[i]); hit != cache_.end()) {
      out[i] = hit->second;
      slot[i] = SIZE_MAX;
      ++cache_hits_;
      continue;
    }
    const auto [it, inserted] = pending_index.try_emplace(batch[i], pending.size());
    if (inserted) {
      pending.push_back(&batch[i]);
    } else {
      ++cache_hits_;
    }
    slot[i] = it->second;
  }
  std::vector<Evaluation> results(pending.size());
  backend_(pending, results);
  simulations_ += static_cast<long>(pending.size());
  for (std::size_t i = 0; i < batch.size(); ++i)
    if (slot[i] != SIZE_MAX) out[i] = results[slot[i]];
  for (std::size_t k = 0; k < pending.size(); ++k) {
    if (capacity_ == 0) break;
    if (cache_.size() >= capacity_) {
      cache_.erase(insertion_order_.front());
      insertion_order_.pop_front();
    }
    cache_.emplace(*pending[k], results[k]);
    insertion_order_.push_back(*pending[k]);
  }
  return out;
}

}  // namespace finforge
