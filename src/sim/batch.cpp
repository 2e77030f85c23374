#include "sim/batch.h"

#include <algorithm>
#include <mutex>

namespace finforge {

std::vector<SimulationResult> simulate_all(std::span<const FinDesign> designs, ThreadPool& pool,
                                           const std::function<void()>* interrupt,
                                           const BatchProgress* progress) {
  std::vector<SimulationResult> results(designs.size());
  SimulationOptions options;
  options.interrupt = interrupt;
  std::mutex counting;
  std::size_t done = 0;
  pool.parallel_for(designs.size(), [&](std::size_t i) {
    if (interrupt != nullptr) (*interrupt)();  // also between runs: a batch of short runs stops too
    results[i] = simulate(make_model(designs[i]), options);
    if (progress == nullptr) return;
    const std::lock_guard<std::mutex> lock(counting);
    (*progress)(++done, designs.size());
  });
  return results;
}

std::vector<SimulationResult> simulate_all(std::span<const FinDesign> designs, int threads,
                                           const std::function<void()>* interrupt,
                                           const BatchProgress* progress) {
  // No more workers than designs: a pool's threads are started even when idle.
  const int workers = std::min<int>(resolve_thread_count(threads), static_cast<int>(designs.size()));
  ThreadPool pool(workers);
  return simulate_all(designs, pool, interrupt, progress);
}

}  // namespace finforge
