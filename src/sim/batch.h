// One way to simulate many designs: every layer that needs several simulations (sweeps, material
// matches, trial plans and analysis, the pipeline) calls this rather than looping over simulate().
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "sim/fin_design.h"
#include "sim/simulation.h"

namespace finforge {

// Simulates every design from rest, in input order, on `threads` workers (0: every core). Each result
// depends only on its design, so the thread count never changes a byte. A design that fails
// validation throws its InputError (the first such design's). `interrupt`, when set, is every run's
// SimulationOptions::interrupt (it may be called from any worker; a throw stops the batch).
// `progress`, when set, is called after each run with the count done (1 .. N, one call at a time, from
// any worker) and N: a progress line (core/progress.h). Neither changes a number.
using BatchProgress = std::function<void(std::size_t done, std::size_t total)>;
std::vector<SimulationResult> simulate_all(std::span<const FinDesign> designs, int threads,
                                           const std::function<void()>* interrupt = nullptr,
                                           const BatchProgress* progress = nullptr);
std::vector<SimulationResult> simulate_all(std::span<const FinDesign> designs, ThreadPool& pool,
                                           const std::function<void()>* interrupt = nullptr,
                                           const BatchProgress* progress = nullptr);

}  // namespace finforge
