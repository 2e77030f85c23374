"""The example notebooks are committed without outputs and execute top to bottom (nbconvert)."""
import json
import os
import subprocess
import sys

import pytest

from conftest import EXAMPLES

NOTEBOOKS = sorted((EXAMPLES / "notebooks").glob("*.ipynb"))


def test_there_are_the_two_notebooks():
    assert [n.name for n in NOTEBOOKS] == ["evolve_match_export.ipynb", "paper_figures.ipynb"]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda n: n.stem)
def test_committed_without_outputs(notebook):
    cells = json.loads(notebook.read_text())["cells"]
    for c in cells:
        if c["cell_type"] == "code":
            assert c["outputs"] == [] and c["execution_count"] is None, c["source"][:60]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda n: n.stem)
def test_executes_top_to_bottom(notebook, scratch):
    r = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                        "--ExecutePreprocessor.timeout=600", "--output-dir", str(scratch), str(notebook)],
                       capture_output=True, text=True, env={**{k: v for k, v in os.environ.items() if k != "MPLBACKEND"}, "PYDEVD_DISABLE_FILE_VALIDATION": "1"},
                       cwd=notebook.parent)
    assert r.returncode == 0, r.stderr[-3000:]
    cells = json.loads((scratch / notebook.name).read_text())["cells"]
    outputs = [o for c in cells if c["cell_type"] == "code" for o in c["outputs"]]
    assert not [o for o in outputs if o["output_type"] == "error"]
    # Every figure was drawn (inline, as in Jupyter): one PNG per plotting cell.
    plots = sum("plt.subplots" in "".join(c["source"]) for c in cells if c["cell_type"] == "code")
    pngs = sum("image/png" in o.get("data", {}) for o in outputs)
    assert plots > 0 and pngs == plots
