#!/usr/bin/env bash
# The out-of-family lab's structural gap without its noise (scripts/lab_noise_free_fit.cpp), built against
# an existing build's libraries. About 5 minutes on 2 cores. Usage: scripts/lab_noise_free_fit.sh
# [COEFFICIENTS] [MUNK 0|1] (from the repository root, after cmake --build build).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
b=$root/build
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
g++ -std=c++20 -O2 -I"$root/src" -I"$root" -I/usr/include/eigen3 -o "$work/fit" \
  "$root/scripts/lab_noise_free_fit.cpp" "$b/src/trials/libfinforge_trials.a" \
  "$b/materials/libfinforge_materials.a" "$b/src/sim/libfinforge_sim.a" "$b/src/optim/libfinforge_optim.a" \
  "$b/src/core/libfinforge_core.a" $(pkg-config --libs ode) -lpthread
"$work/fit" "${1:-drag+damping+modulus}" "${2:-0}"
