"""raildyn.hammer against the command line (docs/input.md §16)."""
import json

import numpy as np
import pytest

import raildyn
from conftest import SOURCE, cli

EXAMPLE = SOURCE / "examples" / "seed000_irj_hammer.toml"
SHORT = ['hammer.duration="0.02 s"']


def test_hammer_matches_the_cli(tmp):
    py = raildyn.hammer(str(EXAMPLE), set=SHORT, threads=1)
    code, _, err = cli("hammer", EXAMPLE, "-o", tmp / "out", "-q", "--set", SHORT[0])
    assert code == 0, err
    doc = json.loads((tmp / "out" / "summary.json").read_text())
    assert [g["valid_band_Hz"] for g in py["summary"]["hit_points"]] == [g["valid_band_Hz"] for g in doc["hit_points"]]
    acc = py["accelerance"]
    assert acc["f_Hz"][-1] <= 5000
    column = np.loadtxt(tmp / "out" / "accelerance.csv", delimiter=",", skiprows=1, usecols=1)
    assert np.array_equal(acc["rail_end_abs_m_per_s2_per_N"], column)  # the same computation, bit for bit
    assert "rail_end_force_N" in py["hits"]


def test_hammer_bad_input_raises_input_error():
    with pytest.raises(raildyn.InputError, match="hammer.f_max"):
        raildyn.hammer(str(EXAMPLE), set=['hammer.f_max="-1 kHz"'])
