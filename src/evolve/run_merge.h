// Puts the folders of a Slurm job array's tasks (`finforge evolve --array-task I --array-tasks N`)
// together into the folder one run of the whole experiment writes: the same results.json, history.csv
// (rows in generation, run, individual order), best_design.json and figures, byte for byte.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "materials/material_database.h"

namespace finforge {

// InputError naming the folder when a task is missing, repeated, unfinished or from another experiment.
void merge_array_runs(const std::vector<std::string>& task_dirs, const std::string& out_dir,
                      std::shared_ptr<const MaterialDatabase> database);

}  // namespace finforge
