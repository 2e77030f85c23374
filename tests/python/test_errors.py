"""Bad input raises ValueError naming the field, with the command line's message."""
import json

import pytest

import finforge
from conftest import EXAMPLES, cli_error


def write(path, document):
    path.write_text(json.dumps(document))
    return path


def test_unknown_key_in_a_file_has_the_cli_message(scratch):
    bad = write(scratch / "bad.json", {"fin": {"length_cm": 8, "lenght_cm": 9}})
    expected = cli_error("simulate", bad)
    assert "lenght_cm" in expected
    with pytest.raises(ValueError) as e:
        finforge.Design.from_file(bad)
    assert str(e.value) == expected
    with pytest.raises(ValueError) as e:
        finforge.simulate(bad)
    assert str(e.value) == expected


def test_unknown_key_in_a_dict_names_the_key():
    with pytest.raises(ValueError, match="lenght_cm"):
        finforge.Design({"fin": {"lenght_cm": 9}})
    with pytest.raises(ValueError, match="lenght_cm"):
        finforge.simulate({"fin": {"lenght_cm": 9}})


def test_out_of_range_value_names_field_and_value(scratch):
    bad = write(scratch / "neg.json", {"fin": {"thickness_mm": -1}})
    expected = cli_error("simulate", bad)
    with pytest.raises(ValueError) as e:
        finforge.simulate(bad)
    assert str(e.value) == expected and "thickness" in expected and "-1" in expected


def test_wrong_type_is_refused():
    with pytest.raises(ValueError, match="youngs_modulus_gpa"):
        finforge.Design({"fin": {"youngs_modulus_gpa": "stiff"}})
    with pytest.raises(ValueError, match="design"):
        finforge.simulate(42)
    with pytest.raises(ValueError, match="segments"):
        finforge.Design().updated({"fin": {"segments": 0}})


def test_missing_file_has_the_cli_message(scratch):
    missing = scratch / "nope.json"
    expected = cli_error("simulate", missing)
    with pytest.raises(ValueError) as e:
        finforge.Design.from_file(missing)
    assert str(e.value) == expected


def test_experiment_errors_have_the_cli_message(scratch):
    doc = json.loads((EXAMPLES / "quick.json").read_text())
    doc["design_file"] = str(EXAMPLES / "paper_fin.json")
    doc["generations"] = -3
    bad = write(scratch / "exp.json", doc)
    expected = cli_error("evolve", bad, "--out", scratch / "o")
    with pytest.raises(ValueError) as e:
        finforge.evolve(bad, out=scratch / "o2")
    assert str(e.value) == expected and "generations" in expected
    with pytest.raises(ValueError, match="generations"):
        finforge.evolve(doc, out=scratch / "o3")
    assert not (scratch / "o2").exists() and not (scratch / "o3").exists()


def test_other_verbs_name_their_fields(scratch):
    with pytest.raises(ValueError, match="NOPE"):
        finforge.materials.show("NOPE")
    with pytest.raises(ValueError, match="modulus_gpa"):
        finforge.materials.match(modulus_gpa=-1)
    with pytest.raises(ValueError, match="moduli_gpa/modulus_range"):
        finforge.sweep()
    with pytest.raises(ValueError, match="modulus_range"):
        finforge.sweep(modulus_range="1GPa:0.5GPa:0.1GPa")
    with pytest.raises(ValueError, match="format"):
        finforge.export(EXAMPLES / "printed_fin.json", out=scratch / "x.obj", format="obj")
    with pytest.raises(ValueError, match="replicates"):
        finforge.trials.plan([EXAMPLES / "printed_fin.json"], out=scratch / "t", replicates=0)
    with pytest.raises(ValueError, match="sd_cm_s"):
        finforge.trials.power(0.5, sd_cm_s=0)
    with pytest.raises(ValueError, match="threads"):
        finforge.sweep(moduli_gpa=[1.0], threads=-1)
