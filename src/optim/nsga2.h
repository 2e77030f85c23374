// NSGA-II (Deb, Pratap, Agarwal and Meyarivan, IEEE TEC 6(2), 2002) as proposals out, fitnesses in:
// propose() breeds N children by binary tournament on (front rank, crowding distance), simulated
// binary crossover and polynomial mutation, both in the bounded form of Deb's reference code
// (nsga2-v1.1, realcross/realmutate); accept() keeps the best N of parents and children by front,
// then by crowding distance. Objectives come in Evaluation::objectives, all maximised; an invalid
// evaluation is dominated by every valid one. Integer genes are bred as reals and read by the problem
// as floor(value), which keeps SBX's distribution of children intact.
#pragma once

#include <vector>

#include "optim/optimizer.h"

namespace finforge {

struct Nsga2Params {
  int population = 40;          // N, >= 4
  int generations = 50;         // after the initial population, >= 0
  double crossover_rate = 0.9;  // chance that a pair of parents is crossed (Deb et al.: 0.9)
  double crossover_eta = 20.0;  // SBX distribution index (Deb et al.: 20); larger: children nearer parents
  double mutation_eta = 20.0;   // polynomial mutation index (Deb et al.: 20)
  double mutation_rate = -1.0;  // chance per gene; < 0: 1 / genes (Deb et al.)
};

// The members' front rank (0: non-dominated) and crowding distance, in member order.
struct ParetoRanks {
  std::vector<int> rank;
  std::vector<double> crowding;
};
ParetoRanks pareto_ranks(const std::vector<Individual>& members);

// The first front of a population, in member order.
std::vector<Individual> first_front(const Population& population);

class Nsga2 : public Algorithm {
 public:
  Nsga2(Nsga2Params params, std::uint64_t seed) : Algorithm(seed), params_(params) {}
  std::vector<Genes> initial(const std::vector<GeneBounds>& bounds) override;
  std::vector<Genes> propose(const Population& current, const std::vector<GeneBounds>& bounds) override;
  Population accept(const Population& current, std::vector<Individual> evaluated) const override;
  int total_generations() const override { return params_.generations; }

 private:
  std::size_t tournament(const ParetoRanks& ranks);
  void crossover(Genes& a, Genes& b, const std::vector<GeneBounds>& bounds);
  void mutate(Genes& genes, const std::vector<GeneBounds>& bounds);
  Nsga2Params params_;
};

}  // namespace finforge
