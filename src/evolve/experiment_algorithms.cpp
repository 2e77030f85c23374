#include "evolve/experiment_algorithms.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

#include "evolve/field_errors.h"

namespace finforge {
namespace {

using field_errors::reject;
using field_errors::str;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};

// Each algorithm's numeric keys, one row each (MuJoCo's field-table idea): reading, writing and the
// refusal of another algorithm's keys all walk it.
template <class P>
struct SettingKey {
  const char* key;
  int P::*whole = nullptr;
  double P::*real = nullptr;
};

template <class P>
const std::vector<SettingKey<P>>& setting_keys();
template <>
const std::vector<SettingKey<HillClimberParams>>& setting_keys() {
  static const std::vector<SettingKey<HillClimberParams>> k = {
      {"evaluations", &HillClimberParams::evaluations}};
  return k;
}
template <>
const std::vector<SettingKey<GeneticParams>>& setting_keys() {
  using P = GeneticParams;
  static const std::vector<SettingKey<P>> k = {{"population", &P::population},
                                               {"generations", &P::generations},
                                               {"tournament_size", &P::tournament_size},
                                               {"elite_fraction", nullptr, &P::elite_fraction},
                                               {"crossover_rate", nullptr, &P::crossover_rate},
                                               {"mutation_rate", nullptr, &P::mutation_rate}};
  return k;
}
template <>
const std::vector<SettingKey<CmaesParams>>& setting_keys() {
  using P = CmaesParams;
  static const std::vector<SettingKey<P>> k = {{"population", &P::population},
                                               {"generations", &P::generations},
                                               {"initial_step_fraction", nullptr, &P::initial_step},
                                               {"restarts", &P::max_restarts},
                                               {"tolerance_x_fraction", nullptr, &P::tolerance_x},
                                               {"tolerance_fitness", nullptr, &P::tolerance_fun}};
  return k;
}
template <>
const std::vector<SettingKey<Nsga2Params>>& setting_keys() {
  using P = Nsga2Params;
  static const std::vector<SettingKey<P>> k = {{"population", &P::population},
                                               {"generations", &P::generations},
                                               {"crossover_rate", nullptr, &P::crossover_rate},
                                               {"mutation_rate", nullptr, &P::mutation_rate},
                                               {"crossover_eta", nullptr, &P::crossover_eta},
                                               {"mutation_eta", nullptr, &P::mutation_eta}};
  return k;
}

// The hill climber and the GA bring a point back into the bounds by a rule; CMA-ES and NSGA-II handle
// bounds themselves. NSGA-II reads the problem's objectives.
template <class P>
constexpr bool kHasBoundsRule = std::is_same_v<P, HillClimberParams> || std::is_same_v<P, GeneticParams>;

template <class P>
std::vector<std::string> keys_of() {
  std::vector<std::string> out;
  for (const auto& k : setting_keys<P>()) out.push_back(k.key);
  if constexpr (kHasBoundsRule<P>) out.push_back("bounds_rule");
  if constexpr (std::is_same_v<P, Nsga2Params>)
    out.insert(out.end(), {"objectives", "hypervolume_reference"});
  return out;
}

// The keys each algorithm reads, in the order of kAlgorithmNames: a key of another algorithm is refused,
// so a setting that would do nothing (or a typo'd algorithm) is caught.
const std::vector<std::vector<std::string>>& algorithm_keys() {
  static const std::vector<std::vector<std::string>> keys = {
      keys_of<HillClimberParams>(), keys_of<GeneticParams>(), keys_of<CmaesParams>(), keys_of<Nsga2Params>()};
  return keys;
}

const std::vector<std::string> kAlgorithmNames = {"hill_climber", "genetic", "cmaes", "nsga2"};

// "cmaes", "hill_climber or genetic", "genetic, cmaes or nsga2": the algorithms that read `key`.
std::string readers_of(const std::string& key) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < kAlgorithmNames.size(); ++i) {
    const auto& keys = algorithm_keys()[i];
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) names.push_back(kAlgorithmNames[i]);
  }
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

void refuse_other_algorithms_keys(JsonObjectReader& r, const ExperimentDef& e) {
  const auto& own = algorithm_keys()[e.algorithm.index()];
  for (const auto& keys : algorithm_keys())
    for (const auto& key : keys)
      if (std::find(own.begin(), own.end(), key) == own.end() && r.child(key) != nullptr)
        throw InputError(r.field(key) + ": given for algorithm '" + algorithm_name(e.algorithm) +
                         "' (expected only with " + readers_of(key) + ")");
}

void read_bounds_rule(JsonObjectReader& r, BoundsRule& rule) {
  read_choice<BoundsRule>(r, "bounds_rule",
                          {{"reflect", BoundsRule::kReflect}, {"clamp", BoundsRule::kClamp}},
                          "reflect or clamp", rule);
}

void read_objectives(JsonObjectReader& r, ExperimentDef& e) {
  if (const nlohmann::json* list = r.child("objectives")) {
    if (!list->is_array()) throw InputError(r.field("objectives") + ": is not an array of objective names");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string field = r.field("objectives[" + std::to_string(i) + "]");
      const std::string name = (*list)[i].is_string() ? (*list)[i].get<std::string>() : (*list)[i].dump();
      const auto& cat = objective_catalogue();
      const auto it = std::find_if(cat.begin(), cat.end(), [&](const auto& o) { return o.name == name; });
      if (it == cat.end())
        throw InputError(field + ": '" + name +
                         "' is not an objective (expected one of: " + objective_names() + ")");
      if (std::find(e.objectives.begin(), e.objectives.end(), it->kind) != e.objectives.end())
        throw InputError(field + ": '" + name + "' appears twice");
      e.objectives.push_back(it->kind);
    }
  }
  const nlohmann::json* reference = r.child("hypervolume_reference");
  if (reference == nullptr) return;
  JsonObjectReader ref(*reference, r.field("hypervolume_reference"));
  e.hypervolume_reference.assign(e.objectives.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < e.objectives.size(); ++i)
    ref.number(objective_info(e.objectives[i]).name, e.hypervolume_reference[i]);
  ref.reject_unknown_keys();
}

// Each algorithm's keys; the defaults that depend on the genome (CMA-ES's lambda, NSGA-II's mutation
// rate) are resolved here, so that files and checkpoints state what ran.
template <class P>
void read_settings(JsonObjectReader& r, P& p, int genes) {
  if constexpr (std::is_same_v<P, CmaesParams>) p.population = default_cmaes_population(genes);
  if constexpr (std::is_same_v<P, Nsga2Params>) p.mutation_rate = 1.0 / genes;
  for (const auto& k : setting_keys<P>())
    k.whole != nullptr ? r.integer(k.key, p.*k.whole) : r.number(k.key, p.*k.real);
  if constexpr (kHasBoundsRule<P>) read_bounds_rule(r, p.bounds_rule);
}

void check_population(int population, int generations, int min_population) {
  if (population < min_population || population > 100000)
    reject("population", std::to_string(population), std::to_string(min_population) + " .. 100000");
  if (generations < 0 || generations > 100000)
    reject("generations", std::to_string(generations), "0 .. 100000");
}

void check_rate(const char* key, double rate) {
  if (!(rate >= 0 && rate <= 1)) reject(key, str(rate), "0 .. 1");
}

void check(const HillClimberParams& p) {
  if (p.evaluations < 1 || p.evaluations > 10000000)
    reject("evaluations", std::to_string(p.evaluations), "1 .. 10000000");
}

void check(const GeneticParams& p) {
  check_population(p.population, p.generations, 2);
  if (p.tournament_size < 1 || p.tournament_size > p.population)
    reject("tournament_size", std::to_string(p.tournament_size), "1 .. population");
  if (!(p.elite_fraction >= 0 && p.elite_fraction < 1))
    reject("elite_fraction", str(p.elite_fraction), "0 .. <1");
  check_rate("crossover_rate", p.crossover_rate);
  check_rate("mutation_rate", p.mutation_rate);
}

void check(const CmaesParams& p) {
  check_population(p.population, p.generations, 2);
  if (!(p.initial_step > 0 && p.initial_step <= 1))
    reject("initial_step_fraction", str(p.initial_step), "> 0 and <= 1 (a fraction of each gene's range)");
  if (p.max_restarts < 0 || p.max_restarts > 20)
    reject("restarts", std::to_string(p.max_restarts), "0 .. 20");
  if (!(p.tolerance_x > 0 && p.tolerance_x < 1))
    reject("tolerance_x_fraction", str(p.tolerance_x), "> 0 and < 1");
  if (!(p.tolerance_fun >= 0)) reject("tolerance_fitness", str(p.tolerance_fun), ">= 0");
}

void check(const Nsga2Params& p) {
  check_population(p.population, p.generations, 4);
  check_rate("crossover_rate", p.crossover_rate);
  check_rate("mutation_rate", p.mutation_rate);
  for (const auto& [key, eta] :
       {std::pair{"crossover_eta", p.crossover_eta}, {"mutation_eta", p.mutation_eta}})
    if (!(eta >= 0 && eta <= 1000)) reject(key, str(eta), "0 .. 1000");
}

template <class P>
void write(const P& p, nlohmann::json& j) {
  for (const auto& k : setting_keys<P>())
    k.whole != nullptr ? (j[k.key] = p.*k.whole) : (j[k.key] = p.*k.real);
  if constexpr (kHasBoundsRule<P>)
    j["bounds_rule"] = p.bounds_rule == BoundsRule::kReflect ? "reflect" : "clamp";
}

void write_objectives(const ExperimentDef& e, nlohmann::json& j) {
  j["objectives"] = nlohmann::json::array();
  nlohmann::json reference = nlohmann::json::object();
  for (std::size_t i = 0; i < e.objectives.size(); ++i) {
    j["objectives"].push_back(objective_info(e.objectives[i]).name);
    if (i < e.hypervolume_reference.size() && !std::isnan(e.hypervolume_reference[i]))
      reference[objective_info(e.objectives[i]).name] = e.hypervolume_reference[i];
  }
  if (!reference.empty()) j["hypervolume_reference"] = reference;
}

// Members a run holds at once, and evaluations it plans (elites are carried, not re-evaluated).
double members_per_run(const AlgorithmSettings& a) {
  return std::visit(Overloaded{[](const HillClimberParams&) { return 1.0; },
                               [](const auto& p) { return static_cast<double>(p.population); }},
                    a);
}

long evaluations_per_run(const AlgorithmSettings& a) {
  return std::visit(
      Overloaded{[](const HillClimberParams& p) { return static_cast<long>(p.evaluations); },
                 [](const GeneticParams& p) {
                   const long elites = elite_count(p.elite_fraction, p.population);
                   return p.population + static_cast<long>(p.generations) * (p.population - elites);
                 },
                 [](const auto& p) { return static_cast<long>(p.population) * (p.generations + 1L); }},
      a);
}

}  // namespace

std::string algorithm_name(const AlgorithmSettings& algorithm) {
  return kAlgorithmNames[algorithm.index()];
}

AlgorithmSettings default_algorithm_settings(const std::string& name) {
  if (name == "hill_climber") return HillClimberParams{};
  if (name == "cmaes") return CmaesParams{};
  if (name == "nsga2") {
    Nsga2Params p;
    p.generations = 100;  // the experiment file's default for every population-based algorithm
    return p;
  }
  return GeneticParams{};
}

void read_algorithm_settings(JsonObjectReader& r, ExperimentDef& e) {
  std::string name = algorithm_name(e.algorithm);
  if (r.string("algorithm", name) &&
      std::find(kAlgorithmNames.begin(), kAlgorithmNames.end(), name) == kAlgorithmNames.end())
    throw InputError(r.field("algorithm") + ": '" + name +
                     "' is not known (expected hill_climber, genetic, cmaes or nsga2)");
  e.algorithm = default_algorithm_settings(name);
  refuse_other_algorithms_keys(r, e);
  const int genes = std::max<int>(1, static_cast<int>(e.genes.size()));
  std::visit([&](auto& p) { read_settings(r, p, genes); }, e.algorithm);
  if (std::holds_alternative<Nsga2Params>(e.algorithm)) read_objectives(r, e);
}

void validate_algorithm_settings(const ExperimentDef& e) {
  std::visit([](const auto& p) { check(p); }, e.algorithm);
  const bool multi = std::holds_alternative<Nsga2Params>(e.algorithm);
  if (multi && (e.objectives.size() < 2 || e.objectives.size() > 6))
    reject("objectives", std::to_string(e.objectives.size()) + " objectives",
           "2 .. 6 for nsga2, from: " + objective_names());
  if (!multi && !e.objectives.empty())
    throw InputError("objectives: given for algorithm '" + algorithm_name(e.algorithm) +
                     "' (expected only with nsga2: the others maximise the fitness)");
  const bool worst_case = std::find(e.objectives.begin(), e.objectives.end(),
                                    ObjectiveKind::kWorstCaseSpeed) != e.objectives.end();
  if (worst_case && !e.printable && e.band_materials.empty())
    throw InputError(
        "objectives: 'worst_case_speed' needs \"printable\": true or graded bands (expected material genes: "
        "the worst case is taken over each material's modulus range)");
  if (e.runs * members_per_run(e.algorithm) > 1e6)
    reject("runs", std::to_string(e.runs),
           "runs x population <= 1000000, the members held in memory at once");
  const double planned =
      static_cast<double>(e.runs) *
      std::visit(Overloaded{[](const HillClimberParams& p) { return 1.0 * p.evaluations; },
                            [](const auto& p) { return p.population * (p.generations + 1.0); }},
                 e.algorithm);
  if (planned > 1e8)
    throw InputError(
        "experiment: " + str(planned) +
        " evaluations planned (expected at most 1e8, about a week on 2 cores: fewer runs, a smaller "
        "population or fewer generations)");
}

void write_algorithm_settings(const ExperimentDef& e, nlohmann::json& j) {
  j["algorithm"] = algorithm_name(e.algorithm);
  std::visit([&](const auto& p) { write(p, j); }, e.algorithm);
  if (std::holds_alternative<Nsga2Params>(e.algorithm)) write_objectives(e, j);
}

void apply_budget(ExperimentDef& e, const AlgorithmBudget& budget, const std::string& flag_prefix) {
  const auto refuse = [&](const char* key) {
    throw InputError(flag_prefix + key + ": given for algorithm '" + algorithm_name(e.algorithm) +
                     "' (expected only with " + readers_of(key) + ")");
  };
  std::visit(Overloaded{[&](HillClimberParams& p) {
                          if (budget.generations) refuse("generations");
                          if (budget.population) refuse("population");
                          if (budget.evaluations) p.evaluations = *budget.evaluations;
                        },
                        [&](auto& p) {
                          if (budget.evaluations) refuse("evaluations");
                          if (budget.generations) p.generations = *budget.generations;
                          if (budget.population) p.population = *budget.population;
                        }},
             e.algorithm);
}

std::unique_ptr<Algorithm> make_algorithm(const ExperimentDef& e, int run) {
  const std::uint64_t seed = derive_run_seed(e.seed, run);
  std::vector<double> variance;
  for (const auto& g : e.genes) variance.push_back(g.mutation_variance);
  return std::visit(Overloaded{[&](HillClimberParams p) -> std::unique_ptr<Algorithm> {
                                 p.step_variance = variance;
                                 return std::make_unique<HillClimber>(std::move(p), seed);
                               },
                               [&](GeneticParams p) -> std::unique_ptr<Algorithm> {
                                 p.mutation_variance = variance;
                                 return std::make_unique<GeneticAlgorithm>(std::move(p), seed);
                               },
                               [&](const CmaesParams& p) -> std::unique_ptr<Algorithm> {
                                 return std::make_unique<Cmaes>(p, seed);
                               },
                               [&](const Nsga2Params& p) -> std::unique_ptr<Algorithm> {
                                 return std::make_unique<Nsga2>(p, seed);
                               }},
                    e.algorithm);
}

long planned_evaluations(const ExperimentDef& e) {
  return e.runs * evaluations_per_run(e.algorithm);
}

long most_evaluations(const ExperimentDef& e) {
  const auto* cmaes = std::get_if<CmaesParams>(&e.algorithm);
  return planned_evaluations(e) << (cmaes != nullptr ? std::min(cmaes->max_restarts, 20) : 0);
}

int generation_count(const ExperimentDef& e) {
  return std::visit(Overloaded{[](const HillClimberParams& p) { return p.evaluations - 1; },
                               [](const auto& p) { return p.generations; }},
                    e.algorithm);
}

std::string generation_unit(const ExperimentDef& e) {
  return std::holds_alternative<HillClimberParams>(e.algorithm) ? "evaluation" : "generation";
}

nlohmann::json algorithm_run_state(const ExperimentDef& e, const Population& p,
                                   const std::vector<GeneBounds>& bounds) {
  if (!std::holds_alternative<CmaesParams>(e.algorithm)) return nullptr;
  const CmaesSummary s = summarize_cmaes(p, bounds);
  return {{"cmaes",
           {{"population", s.lambda},
            {"restarts", s.restarts},
            {"finished_early", s.finished},
            {"last_stop", to_string(s.last_stop)},
            {"step_fraction", s.sigma}}}};
}

void check_algorithm_state(const ExperimentDef& e, const nlohmann::json& population,
                           const std::vector<GeneBounds>& bounds) {
  if (!std::holds_alternative<CmaesParams>(e.algorithm)) return;
  const auto& strategy = population.value("strategy", nlohmann::json());
  if (!strategy.is_array() ||
      !std::all_of(strategy.begin(), strategy.end(), [](const auto& v) { return v.is_number(); }))
    throw std::invalid_argument("a CMA-ES run has no strategy");
  Population probe;
  probe.strategy = strategy.get<std::vector<double>>();
  summarize_cmaes(probe, bounds);
}

}  // namespace finforge
