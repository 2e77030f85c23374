#!/usr/bin/env bash
# Instructions (valgrind's callgrind, the same on any machine) per 10 simulated seconds (2500 steps of
# 4 ms) for ODE's integration alone (scripts/ode_step_floor.cpp) and for finforge's whole chain-step
# rollout of examples/shaped_graded_fin.json, at 6, 12, 24 and 48 segments. Each figure is the
# difference of a 30 s and a 10 s run, so start-up cancels. Usage: scripts/ode_step_floor.sh [BINARY]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
binary=$(realpath "${1:-$root/build/finforge}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
g++ -O2 -o "$work/floor" "$root/scripts/ode_step_floor.cpp" $(pkg-config --cflags --libs ode)
count() { valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$@" >/dev/null 2>&1
          sed -n 's/^summary: //p' "$work/cg.out"; }
printf '%-4s %-22s %-22s\n' N "ODE alone (instr)" "finforge chain (instr)"
for n in 6 12 24 48; do
  ode=$(( ($(count "$work/floor" $n 7500) - $(count "$work/floor" $n 2500)) / 2 ))
  args=(simulate "$root/examples/shaped_graded_fin.json" --segments $n --constraint-solver chain)
  ff=$(( ($(count "$binary" "${args[@]}" --duration 30s) - $(count "$binary" "${args[@]}" --duration 10s)) / 2 ))
  printf '%-4s %-22s %-22s\n' $n $ode $ff
done
