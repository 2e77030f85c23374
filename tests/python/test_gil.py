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
