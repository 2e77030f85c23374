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


def test_apply_writes_what_the_cli_writes(scratch):
    design = EXAMPLES / "paper_fin.json"
    cli("materials", "apply", design, "--material", "FLX9895-DM", "--keep-stiffness", "--out", scratch / "c.json")
    bound = finforge.materials.apply(design, "FLX9895-DM", keep_stiffness=True)
    assert bound.to_dict() == json.loads((scratch / "c.json").read_text())
    # K = E d h^3 / (12 l) is kept: the thickness moved to make up for the material's modulus.
    assert abs(bound.fin_stiffness_n_m / finforge.Design.from_file(design).fin_stiffness_n_m - 1) < 1e-9
