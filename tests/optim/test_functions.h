// Standard test functions for the optimisers (minimised; the problems below maximise -f), and a helper
// that counts evaluations until a run first comes within a target.
#pragma once

#include <cmath>
#include <vector>

#include "optim/batch_evaluator.h"
#include "optim/lockstep.h"
#include "optim/optimizer.h"

namespace finforge::testing {

enum class TestFunction { kSphere, kEllipsoid, kRosenbrock };

// Sphere sum x^2; ellipsoid sum 10^(6 (i-1)/(n-1)) x^2 (condition 1e6); Rosenbrock
// sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2. The sphere and ellipsoid are shifted so that their
// optimum is at x_i = 1, away from the centre of the bounds.
inline double test_function(TestFunction f, const std::vector<double>& x) {
  const std::size_t n = x.size();
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (f == TestFunction::kRosenbrock) {
      if (i + 1 < n) sum += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
    } else {
      const double scale =
          f == TestFunction::kSphere || n == 1 ? 1.0 : std::pow(1e6, double(i) / double(n - 1));
      sum += scale * (x[i] - 1) * (x[i] - 1);
    }
  }
  return sum;
}

class TestProblem : public Problem {
 public:
  TestProblem(TestFunction f, int n, double lower = -5, double upper = 5)
      : f_(f), n_(n), lo_(lower), hi_(upper) {}
  std::vector<GeneBounds> bounds() const override { return std::vector<GeneBounds>(n_, {lo_, hi_}); }
  Evaluation evaluate(const Genes& g) const override { return {-test_function(f_, g), true}; }

 private:
  TestFunction f_;
  int n_;
  double lo_, hi_;
};

// Evaluations until the best f <= target (counting whole generations, as a lock-step run spends
// them), or -1 when the run ends first.
inline long evaluations_to_target(Algorithm& algorithm, const Problem& problem, double target) {
  const auto bounds = problem.bounds();
  BatchEvaluator evaluator(problem, 1, 0);
  std::vector<LockstepRun> runs{{&algorithm, {}}};
  long evaluations = 0;
  for (int gen = 0; gen <= algorithm.total_generations(); ++gen) {
    evaluations += static_cast<long>(step_generation(runs, gen, bounds, evaluator));
    const auto& best = runs[0].population.members[runs[0].population.best_index()].evaluation;
    if (best.valid && -best.fitness <= target) return evaluations;
  }
  return -1;
}

}  // namespace finforge::testing
