"""finforge.sweep and finforge.model: every point is the simulator's (or the model's) own number."""
import csv
import io

import numpy as np

import finforge
from conftest import EXAMPLES, cli


def test_each_sweep_point_is_simulate_at_that_modulus():
    d = finforge.Design.from_file(EXAMPLES / "paper_fin.json")
    s = finforge.sweep(d, moduli_gpa=[0.2, 1.0, 2.5], threads=2)
    for i, e in enumerate(s["youngs_modulus_gpa"]):
        r = finforge.simulate(d.updated({"fin": {"youngs_modulus_gpa": float(e)}}))
        assert s["speed_cm_s"][i] == r["mean_speed_cm_s"] and s["steady_speed_cm_s"][i] == r["steady_speed_cm_s"]
        assert s["fin_stiffness_n_m"][i] == r["fin_stiffness_n_m"]
    assert s["valid"].all() and s["best"] == int(np.argmax(s["speed_cm_s"]))


def test_sweep_equals_the_cli_csv_and_does_not_depend_on_threads():
    spec = "0.1GPa:3GPa:0.1GPa"  # 30 points: several chunks
    one = finforge.sweep(modulus_range=spec, threads=1)
    two = finforge.sweep(modulus_range=spec, threads=2)
    for key in ("youngs_modulus_gpa", "speed_cm_s", "steady_speed_cm_s"):
        assert np.array_equal(one[key], two[key])
    rows = list(csv.DictReader(io.StringIO(cli("sweep", "--sweep-modulus", spec).stdout.split("argmax")[0])))
    assert len(rows) == 30
    assert np.allclose([float(r["speed_cm_s"]) for r in rows], one["speed_cm_s"], rtol=1e-9)


def test_model_is_the_anchored_model_of_the_cli():
    spec = "0.05GPa:5GPa:0.05GPa"
    m = finforge.model(modulus_range=spec)
    rows = list(csv.DictReader(io.StringIO(cli("model", "--sweep-modulus", spec).stdout.split("argmax")[0])))
    assert np.allclose([float(r["speed_cm_s"]) for r in rows], m["speed_cm_s"], rtol=1e-9)
    assert np.isnan(m["steady_speed_cm_s"]).all()
    assert m["valid"].all() and (m["speed_cm_s"] > 0).all()


def test_progress_counts_up_to_every_modulus_and_can_stop_the_sweep():
    seen = []
    finforge.model(moduli_gpa=[0.1 * k for k in range(1, 11)], progress=seen.append)
    assert [p["total"] for p in seen] == [10] * len(seen)
    assert [p["done"] for p in seen] == sorted(p["done"] for p in seen) and seen[-1]["done"] == 10

    class Stop(Exception):
        pass

    def stop(p):
        raise Stop()

    try:
        finforge.sweep(moduli_gpa=[0.5, 1.0, 1.5, 2.0, 2.5], threads=1, progress=stop)
    except Stop:
        pass
    else:
        raise AssertionError("the callback's exception did not stop the sweep")
