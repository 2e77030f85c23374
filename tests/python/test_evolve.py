"""finforge.evolve writes the command line's bytes; progress, exceptions, Ctrl-C and resume behave."""
import os
import subprocess
import sys

import pytest

import finforge
from conftest import EXAMPLES, cli

QUICK = EXAMPLES / "quick.json"


def cli_evaluations(folder):
    return sum(1 for _ in open(folder / "history.csv")) - 1


def files(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_evolve_writes_the_cli_bytes_whatever_the_threads(scratch):
    cli("evolve", QUICK, "--out", scratch / "cli", "--threads", "2", "--quiet")
    seen = []
    r = finforge.evolve(QUICK, out=scratch / "py", threads=1, progress=seen.append)
    assert files(scratch / "py") == files(scratch / "cli")
    assert r["best_speed_cm_s"] == pytest.approx(2.5445, abs=1e-4)
    assert r["genes"]["youngs_modulus_gpa"] == pytest.approx(0.42, abs=0.01)
    assert finforge.simulate(r["best_design"])["mean_speed_cm_s"] == r["best_speed_cm_s"]
    assert r["evaluations"] == cli_evaluations(scratch / "cli") and len(r["run_best_speeds_cm_s"]) == 2
    # One call a generation (0: the initial population), counting up to the planned total.
    assert [p["generation"] for p in seen] == list(range(13))
    assert seen[-1]["evaluations_done"] == seen[-1]["evaluations_total"] == r["evaluations"]
    assert all(a["best_speed_cm_s"] <= b["best_speed_cm_s"] for a, b in zip(seen, seen[1:]))


def test_overrides_and_a_dict_experiment_match_the_cli_flags(scratch):
    cli("evolve", QUICK, "--out", scratch / "cli", "--generations", "3", "--seed", "11", "--quiet")
    doc = {"algorithm": "genetic", "runs": 2, "seed": 7, "population": 24, "generations": 12,
           "tournament_size": 3, "elite_fraction": 0.1,
           "genes": [{"name": "youngs_modulus_gpa", "min": 0.0, "max": 5.0, "mutation_variance": 0.1}],
           "description": "Quick check: a short genetic algorithm on the paper fin's modulus (0.3 mm stiffness "
                          "convention)",
           "design_file": str(EXAMPLES / "paper_fin.json")}
    finforge.evolve(doc, out=scratch / "py", generations=3, seed=11)
    assert files(scratch / "py")["history.csv"] == files(scratch / "cli")["history.csv"]


class Stop(Exception):
    pass


def test_a_raising_callback_stops_the_run_and_resume_gives_the_same_bytes(scratch):
    finforge.evolve(QUICK, out=scratch / "whole")

    def stop_at_5(p):
        if p["generation"] == 5:
            raise Stop()

    with pytest.raises(Stop):
        finforge.evolve(QUICK, out=scratch / "cut", progress=stop_at_5)
    assert (scratch / "cut" / "checkpoint.json").exists() and not (scratch / "cut" / "results.json").exists()
    finforge.evolve(QUICK, out=scratch / "cut", resume=True)
    assert files(scratch / "cut") == files(scratch / "whole")


def test_ctrl_c_interrupts_a_run_between_generations(scratch):
    # SIGINT from another thread while C++ runs (no callback): KeyboardInterrupt within a generation.
    script = f"""
import os, signal, threading, time, finforge
threading.Timer(1.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
t = time.monotonic()
try:
    finforge.evolve({str(EXAMPLES / 'paper_ga.json')!r}, out={str(scratch / 'ga')!r}, threads=2)
    print("finished")
except KeyboardInterrupt:
    print("interrupted after", time.monotonic() - t)
"""
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                       env=os.environ)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("interrupted after"), r.stdout
    # The paper GA's generation is 30 x 125 simulations; the whole run would take minutes here.
    assert float(r.stdout.split()[-1]) < 60
    assert (scratch / "ga" / "checkpoint.json").exists()
