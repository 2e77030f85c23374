// Progress lines: the count, the rate and the time left; quiet for a quick step; one meter over batches.
#include "core/progress.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "core/thread_pool.h"

namespace finforge {
namespace {

struct Printed {
  std::vector<std::pair<std::string, bool>> lines;
  ProgressMeter::Sink sink() {
    return [this](const std::string& line, bool final) { lines.emplace_back(line, final); };
  }
};

TEST(ProgressMeter, EveryCountPrintsWithTheRateAndTheTimeLeftAtAZeroInterval) {
  Printed p;
  ProgressMeter meter("match", "simulations", p.sink(), 0.0);
  for (std::size_t done = 1; done <= 3; ++done) meter(done, 3);
  ASSERT_EQ(p.lines.size(), 3u);
  EXPECT_EQ(p.lines[0].first.rfind("match: 1/3 simulations, ", 0), 0u) << p.lines[0].first;
  EXPECT_NE(p.lines[0].first.find(" simulations/s"), std::string::npos);
  EXPECT_NE(p.lines[1].first.find(" s left"), std::string::npos) << p.lines[1].first;
  EXPECT_FALSE(p.lines[1].second);
  // The last count ends the line, with the time the batch took instead of the time left.
  EXPECT_TRUE(p.lines[2].second);
  EXPECT_EQ(p.lines[2].first.find("left"), std::string::npos) << p.lines[2].first;
  EXPECT_EQ(p.lines[2].first.rfind("match: 3/3 simulations", 0), 0u);
}

TEST(ProgressMeter, AStepQuickerThanTheIntervalPrintsNothing) {
  Printed p;
  ProgressMeter meter("sweep", "moduli", p.sink(), 1e9);
  for (std::size_t done = 1; done <= 50; ++done) meter(done, 50);
  EXPECT_TRUE(p.lines.empty());
}

TEST(ProgressMeter, ACountBelowTheLastStartsANewBatch) {
  Printed p;
  ProgressMeter meter("match", "simulations", p.sink(), 0.0);
  meter(1, 2), meter(2, 2), meter(1, 5);
  ASSERT_EQ(p.lines.size(), 3u);
  EXPECT_EQ(p.lines[2].first.rfind("match: 1/5 simulations", 0), 0u) << p.lines[2].first;
}

// From simulate_all's workers, one call at a time: every count arrives once, in order.
TEST(ProgressMeter, CountsFromAThreadPoolArriveOnceEach) {
  Printed p;
  ProgressMeter meter("batch", "runs", p.sink(), 0.0);
  ThreadPool pool(3);
  std::mutex counting;
  std::size_t done = 0;
  pool.parallel_for(40, [&](std::size_t) {
    const std::lock_guard<std::mutex> lock(counting);
    meter(++done, 40);
  });
  ASSERT_EQ(p.lines.size(), 40u);
  for (std::size_t i = 0; i < 40; ++i)
    EXPECT_EQ(p.lines[i].first.rfind("batch: " + std::to_string(i + 1) + "/40 runs", 0), 0u);
}

}  // namespace
}  // namespace finforge
