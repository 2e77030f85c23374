"""Shared fixtures: the command line beside the module, and the repository's examples."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("FINFORGE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY = os.environ.get("FINFORGE_BINARY", str(SOURCE / "build" / "finforge"))
EXAMPLES = SOURCE / "examples"


def cli(*args, check=True):
    """Runs `finforge ARGS`; returns the CompletedProcess (text)."""
    r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"finforge {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
    return r


def cli_json(*args):
    return json.loads(cli(*args).stdout)


def cli_error(*args):
    """The one-line message of a refused command (exit status 2), without the 'finforge: error: '."""
    r = cli(*args, check=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("finforge: error: "), line
    return line[len("finforge: error: "):]


@pytest.fixture
def scratch(tmp_path):
    return tmp_path
