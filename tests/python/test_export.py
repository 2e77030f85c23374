"""finforge.export writes the command line's files, byte for byte."""
import pytest

import finforge
from conftest import EXAMPLES, cli

PRINTED = EXAMPLES / "trials" / "paper_six_fins" / "3_flx9885dm.json"


@pytest.mark.parametrize("fmt", ["stl", "3mf"])
def test_export_equals_the_cli_file(scratch, fmt):
    cli("export", PRINTED, "--format", fmt, "--holes", "2x2mm@10mm", "--out", scratch / f"cli.{fmt}")
    r = finforge.export(finforge.Design.from_file(PRINTED), out=scratch / f"py.{fmt}", format=fmt,
                        holes="2x2mm@10mm")
    assert (scratch / f"py.{fmt}").read_bytes() == (scratch / f"cli.{fmt}").read_bytes()
    assert r["out"] == str(scratch / f"py.{fmt}") and r["bodies"]


def test_a_plate_of_graded_and_uniform_fins(scratch):
    designs = [EXAMPLES / "shaped_graded_fin.json", EXAMPLES / "shaped_graded_fin.json"]
    cli("export", *designs, "--out", scratch / "cli.3mf")
    finforge.export(designs, out=scratch / "py.3mf")
    assert (scratch / "py.3mf").read_bytes() == (scratch / "cli.3mf").read_bytes()


def test_a_violation_writes_nothing(scratch):
    thin = finforge.Design.from_file(PRINTED).updated({"fin": {"thickness_mm": 0.05}})
    with pytest.raises(ValueError, match="thick"):
        finforge.export(thin, out=scratch / "thin.3mf")
    assert not (scratch / "thin.3mf").exists()
    r = finforge.export(thin, out=scratch / "thin.3mf", force=True)
    assert r["warnings"] and (scratch / "thin.3mf").exists()
