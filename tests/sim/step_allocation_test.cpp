// No heap allocation inside the stepping loop after the first step: counts every global operator new
// and every ODE allocation (through ODE's allocator hooks) between the first and the last frame.
#include <gtest/gtest.h>
#include <ode/ode.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim/simulation.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

void* counting_alloc(dsizeint size) {
  ++g_allocations;
  return std::malloc(size);
}
void* counting_realloc(void* p, dsizeint, dsizeint size) {
  ++g_allocations;
  return std::realloc(p, size);
}
void counting_free(void* p, dsizeint) {
  std::free(p);
}

struct AllocationWatch : finforge::TrajectoryObserver {
  long after_first_step = -1;
  long at_last_frame = -1;
  void on_frame(const finforge::FrameView& f) override {
    if (f.time_s == 0.0) return;
    if (after_first_step < 0) after_first_step = g_allocations.load();
    at_last_frame = g_allocations.load();
  }
};

TEST(StepAllocation, NoHeapAllocationAfterTheFirstStep) {
  finforge::ensure_ode_ready_on_this_thread();
  dSetAllocHandler(counting_alloc);
  dSetReallocHandler(counting_realloc);
  dSetFreeHandler(counting_free);
  for (const int segments : {3, 10, 24}) {
    finforge::FinDesign d;
    d.fin.segments = segments;
    // the chain step (sim/chain_constraints.h) from 24 segments: its solve allocates nothing either
    if (segments == 24) d.simulation.constraint_solver = finforge::ConstraintSolver::kChain;
    d.simulation.duration_s = 2.0;
    const finforge::FishModel model = finforge::make_model(d);
    AllocationWatch watch;
    const long before = g_allocations.load();
    const finforge::SimulationResult r = finforge::simulate(model, {&watch, d.simulation.time_step_s});
    ASSERT_TRUE(r.valid);
    EXPECT_GT(watch.after_first_step, before);  // the counters do see the set-up's allocations
    EXPECT_EQ(watch.at_last_frame, watch.after_first_step) << segments << " segments";
  }
}

}  // namespace
