#include "evolve/run_merge.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "core/json_reader.h"
#include "core/output_lock.h"
#include "evolve/evolution_figures.h"
#include "evolve/evolution_runner.h"

namespace finforge {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot be read (expected a finished task's folder)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// history.csv's rows keyed by (generation, run, individual), the order a whole run writes them in.
using RowKey = std::tuple<long, long, long>;

void add_rows(const std::string& text, const std::string& source, std::string& header,
              std::map<RowKey, std::string>& rows) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (header.empty()) header = line;
  if (line != header) throw InputError(source + ": its history has other columns (expected one experiment)");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    long gen = 0, run = 0, individual = 0;
    char c1 = 0, c2 = 0;
    std::istringstream cells(line);
    if (!(cells >> run >> c1 >> gen >> c2 >> individual))
      throw InputError(source + ": a malformed history row");
    if (!rows.emplace(RowKey{gen, run, individual}, line).second)
      throw InputError(source + ": run " + std::to_string(run) +
                       " appears in two tasks (expected each run once)");
  }
}

// A task's "refinement" into the merged one: the same settings, its candidates appended, its flips added.
void merge_refinement(const nlohmann::json& task, nlohmann::json& merged) {
  if (merged.is_null()) {
    merged = task;
    return;
  }
  for (const auto& c : task.at("candidates")) merged["candidates"].push_back(c);
  merged["ranking_flips"] = merged.at("ranking_flips").get<int>() + task.at("ranking_flips").get<int>();
  if (task.contains("left_the_front"))  // NSGA-II: fronts are per run, so their counts add
    merged["left_the_front"] = merged.at("left_the_front").get<int>() + task.at("left_the_front").get<int>();
}

}  // namespace

void merge_array_runs(const std::vector<std::string>& task_dirs, const std::string& out_dir,
                      std::shared_ptr<const MaterialDatabase> database) {
  if (task_dirs.empty())
    throw InputError("merge: no task folders given (expected the job array's --out folders)");
  nlohmann::json experiment_json;
  std::map<long, nlohmann::json> runs;
  long evaluations = 0;
  std::string header;
  std::map<RowKey, std::string> rows;
  nlohmann::json
      refinement;  // refined experiments: the tasks' candidates, in run order as one run writes them
  for (const std::string& dir : task_dirs) {
    const std::string source = (fs::path(dir) / "results.json").string();
    const nlohmann::json r = read_json_file(source);
    if (experiment_json.is_null()) experiment_json = r.at("experiment");
    if (r.at("experiment") != experiment_json)
      throw InputError(source + ": written for another experiment (expected the tasks of one job array)");
    evaluations += r.at("evaluations").get<long>();
    for (const auto& run : r.at("runs"))
      if (!runs.emplace(run.at("run").get<long>(), run).second)
        throw InputError(source + ": run " + std::to_string(run.at("run").get<long>()) +
                         " appears in two tasks (expected each run once)");
    add_rows(read_all(fs::path(dir) / "history.csv"), dir, header, rows);
    if (r.contains("refinement")) merge_refinement(r.at("refinement"), refinement);
  }
  const ExperimentDef e = experiment_from_json(experiment_json, "merge: experiment", std::move(database));
  for (long r = 0; r < e.runs; ++r)
    if (!runs.count(r))
      throw InputError("merge: run " + std::to_string(r) + " of " + std::to_string(e.runs) +
                       " is in none of the folders (expected every task of the job array)");
  // The best as a whole run picks it: the first run, in run order, that no later one beats.
  nlohmann::json out = {
      {"experiment", experiment_json}, {"evaluations", evaluations}, {"runs", nlohmann::json::array()}};
  Individual best;
  int best_run = -1;
  for (const auto& [r, run] : runs) {
    out["runs"].push_back(run);
    Individual candidate;
    for (const auto& g : e.genes) candidate.genes.push_back(run.at("best_genes").at(g.name).get<double>());
    candidate.evaluation = {run.at("best_fitness_cm_s").get<double>(), run.at("best_valid").get<bool>()};
    if (best_run < 0 || better(candidate.evaluation, best.evaluation))
      best = candidate, best_run = static_cast<int>(r);
  }
  const ExperimentDef reported =
      e.refine.enabled() ? at_resolution(e, runs.at(best_run).at("best_segments").get<int>()) : e;
  out["best"] = best_entry(reported, best_run, best);
  if (e.refine.enabled()) {
    out["best"]["segments"] = reported.design.fin.segments;
    std::stable_sort(refinement["candidates"].begin(), refinement["candidates"].end(),
                     [](const auto& a, const auto& b) { return a.at("run") < b.at("run"); });
    out["refinement"] = refinement;
  }
  const OutputFolderLock lock(out_dir, "--out");
  std::string history = header + "\n";
  for (const auto& [key, line] : rows) history += line + "\n";
  write_file_atomically((fs::path(out_dir) / "history.csv").string(), history);
  write_file_atomically((fs::path(out_dir) / "results.json").string(), out.dump(2) + "\n");
  write_best_design(reported, best_run, best.genes, out_dir);
  write_evolution_figures(e, (fs::path(out_dir) / "history.csv").string(), out_dir);
}

}  // namespace finforge
