#include "evolve/refinement.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "evolve/experiment.h"
#include "evolve/objectives.h"
#include "optim/batch_evaluator.h"
#include "optim/nsga2.h"
#include "optim/pareto.h"
#include "sim/converged_chain.h"

namespace finforge {

ExperimentDef at_resolution(const ExperimentDef& experiment, int segments) {
  ExperimentDef e = experiment;
  e.design = on_converging_chain(e.design, segments);
  return e;
}

std::vector<int> refinement_ladder(int segments, int max_segments) {
  std::vector<int> ladder{segments};
  while (ladder.back() < max_segments) ladder.push_back(std::min(2 * ladder.back(), max_segments));
  return ladder;
}

namespace {

// The run's best distinct genomes on the coarse chain, best first (valid ones only); with several
// objectives, from its first front: a dominated design is not a candidate however good its first objective.
std::vector<Individual> top_of(const Population& p, int top, bool front) {
  std::vector<Individual> sorted = front ? first_front(p) : p.members;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Individual& a, const Individual& b) {
    return better(a.evaluation, b.evaluation);
  });
  std::vector<Individual> out;
  for (const Individual& m : sorted) {
    if (static_cast<int>(out.size()) == top || !m.evaluation.valid) break;
    const bool seen =
        std::any_of(out.begin(), out.end(), [&](const Individual& o) { return o.genes == m.genes; });
    if (!seen) out.push_back(m);
  }
  return out;
}

// Doubling the chain moved the fitness, and every objective, by at most the tolerance (relative to the
// finer figure).
bool settled(const Evaluation& coarser, const Evaluation& finer, double tolerance) {
  if (!coarser.valid || !finer.valid) return false;
  const auto close = [&](double a, double b) { return doubling_settled(a, b, tolerance); };
  if (!close(coarser.fitness, finer.fitness) || coarser.objectives.size() != finer.objectives.size())
    return false;
  for (std::size_t k = 0; k < finer.objectives.size(); ++k)
    if (!close(coarser.objectives[k], finer.objectives[k])) return false;
  return true;
}

// NSGA-II: which of a run's candidates no other refined candidate of that run dominates.
void mark_refined_fronts(std::vector<RefinedCandidate>& candidates) {
  for (RefinedCandidate& c : candidates) {
    c.on_refined_front = c.refined.valid;
    for (const RefinedCandidate& other : candidates)
      if (&other != &c && other.run == c.run && other.refined.valid &&
          dominates(other.refined.objectives, c.refined.objectives))
        c.on_refined_front = false;
  }
}

}  // namespace

std::vector<RefinedCandidate> refine_candidates(const ExperimentDef& e,
                                                const std::vector<const Population*>& populations,
                                                const std::vector<int>& run_ids, int threads,
                                                long& simulations) {
  std::vector<RefinedCandidate> candidates;
  const bool fronts = FinProblem(e).objective_count() > 1;
  for (std::size_t r = 0; r < populations.size(); ++r) {
    const std::vector<Individual> top = top_of(*populations[r], e.refine.top, fronts);
    for (std::size_t k = 0; k < top.size(); ++k)
      candidates.push_back({run_ids[r], static_cast<int>(k), top[k], {}, false, 0, {}});
  }
  for (const int segments : refinement_ladder(e.design.fin.segments, e.refine.max_segments)) {
    std::vector<Genes> batch;
    std::vector<RefinedCandidate*> climbing;
    for (RefinedCandidate& c : candidates) {
      const bool done = c.converged || (!c.ladder.empty() && !c.ladder.back().evaluation.valid);
      if (done) continue;
      batch.push_back(c.coarse.genes);
      climbing.push_back(&c);
    }
    if (batch.empty()) break;
    const FinProblem problem(at_resolution(e, segments));
    BatchEvaluator evaluator(problem, threads);
    const std::vector<Evaluation> results = evaluator.evaluate(batch);
    simulations += evaluator.simulations();
    for (std::size_t i = 0; i < climbing.size(); ++i) {
      RefinedCandidate& c = *climbing[i];
      c.ladder.push_back({segments, results[i]});
      c.segments = segments;
      c.refined = results[i];
      // Two doublings in a row, not one: a narrow band can make one doubling agree by coincidence
      // (docs/shaped-fins.md, "Converged speeds").
      const std::size_t n = c.ladder.size();
      c.converged = n >= 3 &&
                    settled(c.ladder[n - 3].evaluation, c.ladder[n - 2].evaluation, e.refine.tolerance) &&
                    settled(c.ladder[n - 2].evaluation, c.ladder[n - 1].evaluation, e.refine.tolerance);
    }
  }
  if (fronts) mark_refined_fronts(candidates);
  return candidates;
}

const RefinedCandidate* best_refined(const std::vector<RefinedCandidate>& candidates, int run) {
  const RefinedCandidate* best = nullptr;
  for (const RefinedCandidate& c : candidates)
    if (c.run == run && (best == nullptr || better(c.refined, best->refined))) best = &c;
  return best;
}

int ranking_flips(const std::vector<RefinedCandidate>& candidates) {
  int flips = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    for (std::size_t j = i + 1; j < candidates.size(); ++j) {
      const RefinedCandidate &a = candidates[i], &b = candidates[j];
      if (a.run != b.run) continue;
      const bool coarse_a_first = a.coarse_rank < b.coarse_rank;
      const bool refined_a_first = better(a.refined, b.refined) || !better(b.refined, a.refined);
      if (coarse_a_first != refined_a_first) ++flips;
    }
  return flips;
}

nlohmann::json refinement_to_json(const ExperimentDef& e, const std::vector<RefinedCandidate>& candidates) {
  const bool fronts = FinProblem(e).objective_count() > 1;
  nlohmann::json list = nlohmann::json::array();
  int left_front = 0;
  for (const RefinedCandidate& c : candidates) {
    nlohmann::json ladder = nlohmann::json::array();
    for (const RefinedRung& rung : c.ladder) {
      ladder.push_back({{"segments", rung.segments},
                        {"fitness_cm_s", rung.evaluation.valid ? nlohmann::json(rung.evaluation.fitness)
                                                               : nlohmann::json(nullptr)}});
      if (fronts) ladder.back()["objectives"] = objectives_to_json(e, rung.evaluation);
    }
    left_front += c.on_refined_front ? 0 : 1;
    list.push_back(
        {{"run", c.run},
         {"coarse_rank", c.coarse_rank},
         {"coarse_fitness_cm_s", c.coarse.evaluation.fitness},
         {"ladder", ladder},
         {"converged", c.converged},
         {"segments", c.segments},
         {"fitness_cm_s", c.refined.valid ? nlohmann::json(c.refined.fitness) : nlohmann::json(nullptr)}});
    if (fronts) {
      list.back()["coarse_objectives"] = objectives_to_json(e, c.coarse.evaluation);
      list.back()["objectives"] = objectives_to_json(e, c.refined);
      list.back()["on_refined_front"] = c.on_refined_front;
    }
  }
  nlohmann::json out = {{"top", e.refine.top},
                        {"tolerance", e.refine.tolerance},
                        {"max_segments", e.refine.max_segments},
                        {"hydro_forces", "distributed"},
                        {"ranking_flips", ranking_flips(candidates)},
                        {"candidates", list}};
  if (fronts) out["left_the_front"] = left_front;  // coarse front members a refined one dominates
  return out;
}

}  // namespace finforge
