#!/bin/bash
# A job array for replicate runs, where MPI jobs queue long: task I runs the experiment's runs
# I, I + N, I + 2N, ... (each exactly as in the whole run); a dependent job merges the folders into
# the folder one whole run writes. Submit from the project root:
#   jobid=$(sbatch --parsable examples/cluster/evolve_array.sbatch)
#   sbatch --dependency=afterok:$jobid --wrap \
#     "build/finforge merge out/cluster_array/task_* --out out/cluster_array/merged"
#SBATCH --job-name=finforge-array
#SBATCH --array=0-9
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=finforge-array-%A_%a.log
set -euo pipefail
EXPERIMENT=${EXPERIMENT:-examples/paper_ga.json}
OUT=${OUT:-out/cluster_array}
TASK_DIR="$OUT/task_${SLURM_ARRAY_TASK_ID}"
RESUME=""
[ -f "$TASK_DIR/checkpoint.json" ] && RESUME="--resume"
build/finforge evolve "$EXPERIMENT" --out "$TASK_DIR" --threads "$SLURM_CPUS_PER_TASK" --quiet $RESUME \
  --array-task "$SLURM_ARRAY_TASK_ID" --array-tasks "$SLURM_ARRAY_TASK_COUNT"
