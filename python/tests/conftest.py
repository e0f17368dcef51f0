"""Shared fixtures of the Python tests (run by ctest as `python_tests`).

Environment (set by python/CMakeLists.txt): PYTHONPATH = <build>/python,
RAILDYN_CLI = the raildyn executable, RAILDYN_SOURCE_DIR = the source tree,
RAILDYN_TEST_TMP = a scratch folder.
"""
import json
import os
import pathlib
import subprocess
import tempfile

import pytest

SOURCE = pathlib.Path(os.environ.get("RAILDYN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("RAILDYN_CLI", "")
FLAGSHIP = SOURCE / "examples" / "flagship_diff_dip.toml"


@pytest.fixture
def tmp(tmp_path_factory):
    base = os.environ.get("RAILDYN_TEST_TMP")
    if base:
        os.makedirs(base, exist_ok=True)
        return pathlib.Path(tempfile.mkdtemp(dir=base))
    return tmp_path_factory.mktemp("raildyn")


def cli(*args):
    """Runs the raildyn command line; returns (exit code, stdout, stderr)."""
    if not CLI:
        pytest.skip("RAILDYN_CLI is not set (run through ctest)")
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def cli_run(case, out, *extra):
    """`raildyn run CASE -o OUT --force -q`; returns summary.json as a dict."""
    code, _, err = cli("run", case, "-o", out, "--force", "-q", *extra)
    assert code == 0, err
    return json.loads((pathlib.Path(out) / "summary.json").read_text())


def read_csv_text(path):
    """A raildyn CSV as (header, rows of strings)."""
    lines = pathlib.Path(path).read_text().splitlines()
    return lines[0].split(","), [line.split(",") for line in lines[1:]]
