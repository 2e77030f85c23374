"""finforge.materials: the command line's database, matches and bound designs."""
import json

import finforge
from conftest import EXAMPLES, cli, cli_json


def test_list_and_show_equal_the_cli_json():
    assert finforge.materials.list() == cli_json("materials", "list", "--json")["materials"]
    assert finforge.materials.show("RGD835") == cli_json("materials", "show", "RGD835", "--json")


def test_match_equals_the_cli_json():
    design = EXAMPLES / "paper_fin.json"
    expected = cli_json("materials", "match", "--design", design, "--top", "3", "--json")
    assert finforge.materials.match(design=design, top=3) == expected
    expected = cli_json("materials", "match", "--modulus", "0.05GPa", "--json")
    assert finforge.materials.match(modulus_gpa=0.05) == expected
    assert len(expected["matches"]) == 5


def test_match_progress_is_called_on_this_thread_and_can_stop_the_match():
    import threading
    design = EXAMPLES / "paper_fin.json"
    seen = []
    main = threading.get_ident()
    r = finforge.materials.match(design=design, top=3, rank="speed",
                                 progress=lambda p: seen.append((p["done"], p["total"], threading.get_ident())))
    assert r == finforge.materials.match(design=design, top=3, rank="speed")  # it moves no number
    assert seen and all(t == main for _, _, t in seen)
    assert all(0 < d <= total for d, total, _ in seen)
    assert seen[-1][0] == seen[-1][1]  # the last batch's last count

    class Stop(Exception):
        pass

    def stop(p):
        raise Stop()
    try:
        finforge.materials.match(design=design, rank="speed", progress=stop)
        assert False, "the match ran on"
    except Stop:
        pass


def test_apply_writes_what_the_cli_writes(scratch):
    design = EXAMPLES / "paper_fin.json"
    cli("materials", "apply", design, "--material", "FLX9895-DM", "--keep-stiffness", "--out", scratch / "c.json")
    bound = finforge.materials.apply(design, "FLX9895-DM", keep_stiffness=True)
    assert bound.to_dict() == json.loads((scratch / "c.json").read_text())
    # K = E d h^3 / (12 l) is kept: the thickness moved to make up for the material's modulus.
    assert abs(bound.fin_stiffness_n_m / finforge.Design.from_file(design).fin_stiffness_n_m - 1) < 1e-9


def test_resins_are_the_printer_state_as_on_the_command_line(scratch):
    import pytest

    design = EXAMPLES / "printed_fin.json"
    expected = cli_json("materials", "--resins", "FLX930,RGD835", "match", "--design", design, "--rank", "speed",
                        "--top", "3", "--json")
    got = finforge.materials.match(design=design, top=3, rank="speed", resins=["FLX930", "RGD835"])
    assert got == expected
    assert got["matches"][0]["code"] in ("FLX9885-DM", "FLX9895-DM")
    assert all(set(m["resins"]) <= {"FLX930", "RGD835"} for m in got["matches"])
    with pytest.raises(ValueError, match=r"resins\[0\]: 'NOPE' is not in the materials database"):
        finforge.materials.match(modulus_gpa=1.0, resins=["NOPE", "RGD835"])
    fin = {"fin": {"material": "FLX9540-DM", "thickness_mm": 1.5}}
    with pytest.raises(ValueError, match="'FLX9540-DM' needs FLX930 or FLX980 \\+ RGD525"):
        finforge.export(fin, out=str(scratch / "fin.3mf"))
    finforge.export(fin, out=str(scratch / "fin.3mf"), resins=["FLX930", "RGD525"])
    assert (scratch / "fin.3mf").stat().st_size > 1000
