#!/bin/bash
# One MPI job: every rank simulates, rank 0 also runs the optimiser and writes the folder.
# Submit from the project root:  sbatch examples/cluster/evolve_mpi.sbatch
# The outputs are the same bytes as `finforge evolve` on one machine (docs/cluster.md).
#SBATCH --job-name=finforge-evolve
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=finforge-evolve-%j.log
set -euo pipefail
EXPERIMENT=${EXPERIMENT:-examples/shaped_graded_ga.json}
OUT=${OUT:-out/cluster_evolve}
# --resume carries on a job that stopped (a node that died, the time limit) from its checkpoint.
RESUME=""
[ -f "$OUT/checkpoint.json" ] && RESUME="--resume"
mpirun build/finforge evolve "$EXPERIMENT" --out "$OUT" --quiet $RESUME
