// Hansen's (mu/mu_w, lambda)-CMA-ES with cumulative step-size adaptation (N. Hansen, "The CMA
// Evolution Strategy: A Tutorial", arXiv:1604.00772, the default parameters of its Table 1), written
// as proposals out, fitnesses in: propose() samples lambda points, accept() updates the distribution.
// Every adapted quantity lives in Population::strategy, so a checkpoint restores a run exactly.
//
// Bounds: the distribution lives in coordinates scaled to the gene ranges ([0, 1] per gene) and is
// never clipped; the point evaluated is the sample folded into [0, 1] by reflection at the bounds (a
// period-2 triangle wave, the piecewise-linear case of the boundary transformation of Hansen's
// cma.py). The update learns from the unfolded sample, so an optimum on a bound is an interior optimum
// of the folded landscape. Integer genes (GeneBounds::integer): the margin of Hamano et al. (GECCO
// 2022, "CMA-ES with Margin"): a per-gene scale A keeps the probability of sampling outside the cell
// nearest the mean at least alpha = 1 / (n lambda), so the search never freezes on one material.
// Restarts (IPOP, Auger and Hansen 2005): after a stop criterion the run starts again from a new
// uniform point with twice the population, until max_restarts are spent; then it finishes early.
#pragma once

#include <string>
#include <vector>

#include "optim/optimizer.h"

namespace finforge {

struct CmaesParams {
  int population = 0;            // lambda, >= 2; 0: 4 + floor(3 ln n), the default
  int generations = 100;         // lock-step generations after the initial one, restarts included
  double initial_step = 0.3;     // sigma0 as a fraction of each gene's range, (0, 1]
  int max_restarts = 0;          // IPOP restarts, each doubling lambda, >= 0
  double tolerance_x = 1e-11;    // stop: sigma x every axis's spread below this (fractions of the range)
  double tolerance_fun = 1e-12;  // stop: best fitness over the recent generations spans less than this
};

// Why a restart (or the run) stopped; 0 while it runs.
enum class CmaesStop { kNone = 0, kToleranceX = 1, kToleranceFun = 2, kConditionCov = 3 };
std::string to_string(CmaesStop stop);

// The parts of a CMA-ES strategy a report shows.
struct CmaesSummary {
  int lambda = 0;
  int restarts = 0;       // restarts begun
  bool finished = false;  // stopped with no restart left: proposes nothing more
  CmaesStop last_stop = CmaesStop::kNone;
  double sigma = 0.0;        // current step size, fractions of the range
  std::vector<double> mean;  // current mean, gene units (folded into the bounds)
};
CmaesSummary summarize_cmaes(const Population& population, const std::vector<GeneBounds>& bounds);

class Cmaes : public Algorithm {
 public:
  Cmaes(CmaesParams params, std::uint64_t seed) : Algorithm(seed), params_(params) {}
  std::vector<Genes> initial(const std::vector<GeneBounds>& bounds) override;
  std::vector<Genes> propose(const Population& current, const std::vector<GeneBounds>& bounds) override;
  // The population keeps one member, the best individual seen so far, and the strategy.
  Population accept(const Population& current, std::vector<Individual> evaluated) const override;
  int total_generations() const override { return params_.generations; }

 private:
  std::vector<Genes> sample(const std::vector<GeneBounds>& bounds);
  CmaesParams params_;
  // Between propose() and accept(): the strategy the samples came from and the unfolded samples.
  std::vector<double> sampled_strategy_;
  std::vector<std::vector<double>> samples_;
  std::vector<bool> integer_;
  std::vector<double> cell_width_;  // integer genes: one cell in scaled coordinates
};

// The default population for n genes: 4 + floor(3 ln n).
int default_cmaes_population(int genes);

}  // namespace finforge
