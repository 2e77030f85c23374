#!/usr/bin/python3
"""The chain step against ODE's dense step on every example fin design, N = 3 .. 48 segments, and for the
uniform fins E = 1 MPa .. 20 GPa: the largest relative difference of the steady speed.

Usage: scripts/chain_step_check.py [BINARY]   (default ./build/finforge; run from the repository root)
Exit status 1 when any difference reaches 0.5 % (the issue's bar), or a run is valid under one step only.
"""
import json
import subprocess
import sys

BINARY = sys.argv[1] if len(sys.argv) > 1 else "./build/finforge"
SEGMENTS = [3, 6, 12, 24, 48]
MODULI = ["1MPa", "20MPa", "200MPa", "1.9GPa", "20GPa"]
# Uniform fins take --modulus; the shaped, graded and voxel fins keep their own materials.
DESIGNS = {"examples/paper_fin.json": MODULI, "examples/printed_fin.json": MODULI,
           "examples/shaped_graded_fin.json": [None], "examples/voxel_graded_fin.json": [None]}
# The voxel fin's resins are the J-series printer's.
EXTRA = {"examples/voxel_graded_fin.json": ["--printer", "materials/j850_printer.json"]}


def steady_cm_s(design, segments, modulus, solver):
    cmd = [BINARY, "simulate", design, "--json", "--segments", str(segments), "--constraint-solver", solver]
    if modulus:
        cmd += ["--modulus", modulus]
    cmd += EXTRA.get(design, [])
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode == 3:  # diverged: reported, and must diverge under both steps
        return None
    if run.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {run.returncode}: {run.stderr.strip()}")
    return json.loads(run.stdout)["steady_speed_cm_s"]


def main():
    worst, cases, diverged, failed = 0.0, 0, 0, False
    for design, moduli in DESIGNS.items():
        for modulus in moduli:
            for n in SEGMENTS:
                dense = steady_cm_s(design, n, modulus, "dense")
                chain = steady_cm_s(design, n, modulus, "chain")
                cases += 1
                if (dense is None) != (chain is None):
                    print(f"{design} N={n} E={modulus}: dense {dense}, chain {chain}")
                    failed = True
                    continue
                if dense is None:
                    diverged += 1
                    continue
                rel = abs(chain - dense) / abs(dense)
                worst = max(worst, rel)
                if rel >= 0.005:
                    failed = True
                    print(f"{design} N={n} E={modulus}: dense {dense:.6g}, chain {chain:.6g} cm/s")
    print(f"{cases} cases ({diverged} diverged under both steps); largest relative difference of the "
          f"steady speed {worst:.2e}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
