"""finforge.trials: plans, power and analysis as the command line makes them."""
import csv
import json
import random

import pytest

import finforge
from conftest import EXAMPLES, cli, cli_json

SIX = sorted((EXAMPLES / "trials" / "paper_six_fins").glob("*_*.json"))


def fill(plan_dir, factor, seed):
    """A filled sheet: every trial timed at `factor` x the prediction, with 5 % seeded noise. The sheet
    is blind (fins by code), so the predictions come from the key in plan.json."""
    rows = list(csv.DictReader(open(plan_dir / "plan.csv")))
    key = {f["code"]: f["predicted_speed_cm_s"] for f in json.loads((plan_dir / "plan.json").read_text())["fins"]}
    rng = random.Random(seed)
    for r in rows:
        speed = factor * key[r["fin"]] / 100 * (1 + 0.05 * rng.gauss(0, 1))
        r["measured_distance_m"] = "1"
        r["measured_time_s"] = f"{1 / speed:.3f}"
    with open(plan_dir / "filled.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    return plan_dir / "filled.csv"


def test_plan_writes_the_cli_files(scratch):
    cli("trials", "plan", *SIX, "--out", scratch / "cli", "--seed", "3")
    p = finforge.trials.plan(SIX, out=scratch / "py", seed=3)
    for name in ("plan.csv", "sheet.html", "key.html"):
        assert (scratch / "py" / name).read_bytes() == (scratch / "cli" / name).read_bytes()
    written = json.loads((scratch / "py" / "plan.json").read_text())
    assert p["trials"] == written["trials"]
    assert [f["predicted_speed_cm_s"] for f in p["fins"]] == [f["predicted_speed_cm_s"] for f in written["fins"]]
    assert len(p["trials"]) == 30 and len(p["fins"]) == 6


def test_plan_takes_design_objects_and_names_them(scratch):
    designs = {"soft": finforge.Design.from_file(SIX[0]), "stiff": finforge.Design.from_file(SIX[-1])}
    p = finforge.trials.plan(designs, out=scratch / "t", replicates=3)
    assert [f["fin"] for f in p["fins"]] == ["soft", "stiff"]
    assert (scratch / "t" / "designs" / "soft.json").exists() and len(p["trials"]) == 6


def test_power_equals_the_cli():
    out = cli("trials", "power", "--difference", "0.5cm/s", "--sd", "0.3cm/s").stdout
    r = finforge.trials.power(0.5, sd_cm_s=0.3)
    assert out.startswith(f"{r['replicates_per_fin']} trials per fin") and r["power"] >= 0.8


def test_analyze_equals_the_cli_and_calibrates(scratch):
    finforge.trials.plan(SIX, out=scratch / "plan")
    sheet = fill(scratch / "plan", 1.8, seed=5)
    cli("trials", "analyze", scratch / "plan" / "plan.json", sheet, "--out", scratch / "cli")
    a = finforge.trials.analyze(scratch / "plan" / "plan.json", sheet, out=scratch / "py")
    assert (scratch / "py" / "analysis.json").read_bytes() == (scratch / "cli" / "analysis.json").read_bytes()
    assert (scratch / "py" / "calibrated.json").read_bytes() == (scratch / "cli" / "calibrated.json").read_bytes()
    assert a["out"] == str(scratch / "py")
    # 1.8 x the predictions: the measured/predicted ratio says so, and the drag comes down to meet it.
    assert a["measured_over_predicted"] == pytest.approx(1.8, rel=0.05)
    cal = finforge.Design.from_file(scratch / "py" / "calibrated.json")
    assert cal.to_dict()["body"]["surge_drag_coefficient"] < finforge.Design().to_dict()["body"][
        "surge_drag_coefficient"]


def test_a_short_tank_is_refused_as_by_the_cli(scratch):
    with pytest.raises(ValueError, match="tank_length|--tank-length: 1.2 m is shorter than fin"):
        finforge.trials.plan(SIX, out=scratch / "short", tank_length_m=1.2)
    p = finforge.trials.plan(SIX, out=scratch / "long", tank_length_m=3.0)
    assert all(f["tank_needed_m"] <= 3.0 for f in p["fins"])
    assert not (scratch / "short" / "plan.json").exists()


def test_a_converged_plan_equals_the_clis(scratch):
    cli("trials", "plan", *SIX, "--converged", "--out", scratch / "cli")
    p = finforge.trials.plan(SIX, out=scratch / "py", converged=True)
    assert (scratch / "py" / "plan.json").read_bytes() == (scratch / "cli" / "plan.json").read_bytes()
    assert p["converged"] is True
    assert all(f["design"]["fin"]["segments"] >= 12 for f in p["fins"])


def test_two_days_analysed_together_equal_the_cli(scratch):
    plan = EXAMPLES / "trials" / "paper_six_fins" / "plan"
    args = [plan / "plan.json", plan / "measured.csv", plan / "plan.json", plan / "measured_day2.csv"]
    cli("trials", "analyze", *args, "--out", scratch / "cli", "--no-calibration")
    a = finforge.trials.analyze([args[0], args[2]], [args[1], args[3]], out=scratch / "py", calibrate=False)
    assert (scratch / "py" / "analysis.json").read_bytes() == (scratch / "cli" / "analysis.json").read_bytes()
    assert [f["n"] for f in a["fins"]] == [10] * 6
    assert [e["term"] for e in a["model"]["effects"]] == ["block (within session)", "session"]
    with pytest.raises(ValueError, match="2 sheets for 1 plans"):
        finforge.trials.analyze(args[0], [args[1], args[3]], out=scratch / "bad")


def test_open_plan_equals_the_cli_open_sheet(scratch):
    cli("trials", "plan", *SIX, "--out", scratch / "cli", "--open")
    finforge.trials.plan(SIX, out=scratch / "py", blind=False)
    for name in ("plan.csv", "sheet.html", "plan.json"):
        assert (scratch / "py" / name).read_bytes() == (scratch / "cli" / name).read_bytes()
    assert not (scratch / "py" / "key.html").exists()
    assert "predicted_speed_cm_s" in (scratch / "py" / "plan.csv").read_text().splitlines()[0]


def test_next_equals_the_cli_and_calibration_reports_its_uncertainty(scratch):
    planned = []
    finforge.trials.plan(SIX, out=scratch / "plan", progress=planned.append)
    assert planned and planned[-1] == {"done": 6, "total": 6}  # after each fin's predictions
    sheet = fill(scratch / "plan", 1.3, seed=7)
    fits = []
    a = finforge.trials.analyze(scratch / "plan" / "plan.json", sheet, out=scratch / "a", coefficients="auto",
                                progress=fits.append)
    assert fits and fits[-1] == {"done": 2, "total": 2}  # drag, then drag + thrust: AICc's two fits
    u = a["calibration"]["uncertainty"]
    assert u["selection"] == "AICc" and len(u["candidates"]) == 2 and u["residual_dof"] >= 4
    lo, hi = u["fitted"][0]["ci95"]
    assert lo < u["fitted"][0]["value"] < hi
    calibrated = scratch / "a" / "calibrated.json"
    cli("trials", "next", calibrated, "--fins", "2", "--out", scratch / "cli")
    seen = []
    n = finforge.trials.next(calibrated, out=scratch / "py", fins=2, progress=seen.append)
    assert (scratch / "py" / "next.json").read_bytes() == (scratch / "cli" / "next.json").read_bytes()
    assert seen and seen[-1]["done"] == seen[-1]["total"] > 0  # every candidate's simulations counted
    picked = sorted((c for c in n["candidates"] if "pick" in c), key=lambda c: c["pick"])
    assert len(picked) == 2 and picked[0]["predicted_optimum"]
    # The fins swum already are not picked again, and the other criterion is the CLI's too.
    swum = scratch / "plan" / "plan.json"
    cli("trials", "next", calibrated, "--fins", "2", "--measured", swum, "--criterion", "d-optimal",
        "--out", scratch / "cli_measured")
    m = finforge.trials.next(calibrated, out=scratch / "py_measured", fins=2, measured=swum,
                             criterion="d-optimal")
    assert (scratch / "py_measured" / "next.json").read_bytes() == (
        scratch / "cli_measured" / "next.json").read_bytes()
    assert m["criterion"].endswith("D-optimal on the calibrated log coefficients")
    measured = [c for c in m["candidates"] if c.get("measured")]
    assert measured and not any("pick" in c for c in measured)
    # A calibrated design's simulate carries its interval, as the CLI's.
    r = finforge.simulate(calibrated)
    assert r["steady_speed_95_cm_s"]["low"] < r["steady_speed_cm_s"] < r["steady_speed_95_cm_s"]["high"]
    assert r == cli_json("simulate", calibrated, "--json")
    # On converged chains too, the same bytes as the CLI's.
    cli("trials", "next", calibrated, "--fins", "2", "--converged", "--out", scratch / "cli_converged")
    finforge.trials.next(calibrated, out=scratch / "py_converged", fins=2, converged=True)
    assert (scratch / "py_converged" / "next.json").read_bytes() == (
        scratch / "cli_converged" / "next.json").read_bytes()
    plan = json.loads((scratch / "py_converged" / "plan.json").read_text())
    assert plan["converged"] is True
