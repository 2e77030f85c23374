"""The GIL is released while C++ runs: other Python threads go on, and threads run simulations side by side."""
import threading

import finforge

LONG = {"fin": {"segments": 20}, "simulation": {"duration_s": 40}}


def test_python_threads_run_while_a_simulation_runs():
    done = threading.Event()
    result = {}

    def worker():
        result["r"] = finforge.simulate(LONG)
        done.set()

    t = threading.Thread(target=worker)
    t.start()
    spins = 0
    while not done.is_set():
        spins += 1
    t.join()
    assert result["r"]["valid"]
    # Holding the GIL for the whole run would leave this thread a few switch intervals at most.
    assert spins > 200_000, spins


def test_simulations_in_threads_equal_serial_ones():
    designs = [{"fin": {"youngs_modulus_gpa": e}} for e in (0.3, 0.9, 2.0, 4.0)]
    serial = [finforge.simulate(d) for d in designs]
    out = [None] * len(designs)

    def run(i):
        out[i] = finforge.simulate(designs[i])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(designs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == serial


def expect_ctrl_c_stops(setup, call):
    """Runs `call` (Python source, after `setup`) in a fresh interpreter that sends itself SIGINT after 1 s:
    it must raise KeyboardInterrupt within 20 s."""
    import os
    import subprocess
    import sys

    script = f"""
import os, signal, threading, time, finforge
{setup}
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
t = time.monotonic()
try:
    {call}
    print("finished")
except KeyboardInterrupt:
    print("interrupted after", time.monotonic() - t)
"""
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300, env=os.environ)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("interrupted after"), r.stdout
    assert float(r.stdout.split()[-1]) < 20


LONG_RUN = '"simulation": {"duration_s": 600, "time_step_ms": 2}'


def test_ctrl_c_stops_one_long_simulation():
    # An hour of swimming at 20 segments is minutes of C++: SIGINT must reach it within a few thousand steps.
    expect_ctrl_c_stops(
        "", 'finforge.simulate({"fin": {"segments": 20}, "simulation": {"duration_s": 3600, "time_step_ms": 2}})'
    )


def test_ctrl_c_stops_a_match_running_on_worker_threads():
    # A match simulates every grade on worker threads, where Python sees no signal: the main thread watches
    # for it and the workers stop at their next interrupt check. Unstopped this is hours of C++.
    expect_ctrl_c_stops(
        'design = {"fin": {"segments": 20}, ' + LONG_RUN + "}",
        "finforge.materials.match(design=design, robust=True, threads=2)",
    )


def test_ctrl_c_stops_a_trial_plan_and_leaves_no_plan():
    # A plan predicts each fin over its material's range on worker threads; Ctrl-C stops it, and the
    # folder holds no plan.
    import os
    import tempfile

    out = os.path.join(tempfile.mkdtemp(), "plan")
    expect_ctrl_c_stops(
        'fin = {"fin": {"segments": 20, "material": "FLX9885-DM"}, ' + LONG_RUN + "}",
        f'finforge.trials.plan({{"a": fin, "b": fin}}, out={out!r}, threads=2)',
    )
    assert not os.path.exists(os.path.join(out, "plan.json"))


def test_dicts_that_contain_themselves_or_nest_deeply_are_value_errors():
    import pytest

    looped = {}
    looped["fin"] = looped
    with pytest.raises(ValueError, match="nested deeper than 64 levels"):
        finforge.simulate(looped)
    deep = []
    for _ in range(100_000):
        deep = [deep]
    with pytest.raises(ValueError, match="nested deeper than 64 levels"):
        finforge.simulate({"fin": {"bands": deep}})


def test_first_arrays_from_two_threads_do_not_deadlock():
    out = [None, None]

    def run(i):
        out[i] = finforge.simulate({"simulation": {"duration_s": 1}}, trajectory=True)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert all(o is not None and len(o["trajectory"]["time_s"]) > 0 for o in out)
