"""finforge.simulate gives the command line's numbers to the last bit, and a trajectory in SI units."""
import csv
import json
import math

import numpy as np
import pytest

import finforge
from conftest import EXAMPLES, cli, cli_json

DESIGNS = ["paper_fin.json", "printed_fin.json", "shaped_graded_fin.json",
           "trials/paper_six_fins/1_flx980.json", "trials/paper_six_fins/6_rgd835.json"]


@pytest.mark.parametrize("name", DESIGNS)
def test_simulate_equals_cli_json_to_the_last_bit(name):
    path = EXAMPLES / name
    expected = cli_json("simulate", path, "--json")
    # The file's own dict (json.loads) reads as the file does; a design's to_dict() is in file units
    # (mm, GPa), so a round trip through it may move a value by an ulp, as writing a file would.
    for design in (path, str(path), finforge.Design.from_file(path), json.loads(path.read_text())):
        assert finforge.simulate(design) == expected  # == on floats: bit for bit


def test_default_design_is_the_cli_default():
    assert finforge.simulate() == cli_json("simulate", "--json")


def test_updated_design_equals_cli_flags():
    d = finforge.Design.from_file(EXAMPLES / "paper_fin.json").updated(
        {"fin": {"youngs_modulus_gpa": 0.5, "segments": 5}, "gait": {"frequency_hz": 1.5}})
    expected = cli_json("simulate", EXAMPLES / "paper_fin.json", "--modulus", "0.5GPa", "--segments", "5",
                        "--frequency", "1.5Hz", "--json")
    assert finforge.simulate(d) == expected


def test_design_round_trips_through_its_dict_and_file(scratch):
    d = finforge.Design.from_file(EXAMPLES / "shaped_graded_fin.json")
    d.save(scratch / "copy.json")
    again = finforge.Design.from_file(scratch / "copy.json")
    assert again.to_dict() == d.to_dict()
    assert finforge.Design(d.to_dict()).fin_stiffness_n_m == d.fin_stiffness_n_m


def test_fin_stiffness_is_e_d_h3_over_12_l():
    d = finforge.Design({"fin": {"youngs_modulus_gpa": 2.0, "height_cm": 2.5, "thickness_mm": 1.0,
                                 "length_cm": 8.0}})
    assert d.fin_stiffness_n_m == pytest.approx(2e9 * 0.025 * 1e-3**3 / (12 * 0.08), rel=1e-12)


def test_trajectory_has_one_frame_a_step_in_si_units(scratch):
    path = EXAMPLES / "paper_fin.json"
    design = finforge.Design.from_file(path)
    r = finforge.simulate(design, trajectory=True)
    t = r.pop("trajectory")
    assert r == cli_json("simulate", path, "--json")  # recording changes nothing
    n = design.to_dict()["fin"]["segments"]
    frames = len(t["time_s"])
    for key in ("time_s", "body_x_m", "body_y_m", "body_yaw_rad", "servo_torque_n_m"):
        assert t[key].shape == (frames,) and t[key].dtype == np.float64
    for key in ("segment_x_m", "segment_y_m", "segment_yaw_rad", "joint_angle_rad"):
        assert t[key].shape == (frames, n)
    dt = design.to_dict()["simulation"]["time_step_ms"] / 1000
    assert frames == r["steps"] + 1 or frames == r["steps"]
    assert np.allclose(np.diff(t["time_s"]), dt, rtol=1e-9)
    # Metres: the body swims mean_speed x duration along x (the initial heading).
    duration = design.to_dict()["simulation"]["duration_s"]
    assert t["body_x_m"][-1] - t["body_x_m"][0] == pytest.approx(r["mean_speed_cm_s"] / 100 * duration, rel=1e-6)
    # Radians: the servo's angle swings about its amplitude (15 deg).
    amp = math.radians(design.to_dict()["gait"]["amplitude_deg"])
    late = t["joint_angle_rad"][frames // 2:, 0]
    assert 0.8 * amp < late.max() < 1.2 * amp
    # Rigid segments: neighbouring centres one segment length apart.
    seg = design.to_dict()["fin"]["length_cm"] / 100 / n
    gaps = np.hypot(np.diff(t["segment_x_m"], axis=1), np.diff(t["segment_y_m"], axis=1))
    assert np.allclose(gaps, seg, rtol=0.02)
    # And the same motion as the CLI's --trajectory CSV (written at 9 significant digits).
    cli("simulate", path, "--trajectory", scratch / "t.csv")
    rows = list(csv.DictReader(open(scratch / "t.csv")))
    assert len(rows) == frames
    assert np.allclose([float(x["body_x_m"]) for x in rows], t["body_x_m"], rtol=1e-8, atol=1e-12)
    assert np.allclose([float(x["joint1_angle_rad"]) for x in rows], t["joint_angle_rad"][:, 1], rtol=1e-8,
                       atol=1e-12)


def test_sampled_trajectory_is_thinner():
    r = finforge.simulate(trajectory=True, sample_interval_s=0.1)
    assert 95 <= len(r["trajectory"]["time_s"]) <= 102


def test_help_shows_units_and_defaults():
    doc = finforge.simulate.__doc__
    assert "trajectory: bool = False" in doc and "steady_speed_cm_s" in doc and "body_x_m" in doc
    assert "threads: int = 0" in finforge.sweep.__doc__
