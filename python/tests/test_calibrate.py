"""raildyn.calibrate against the command line (docs/input.md §13)."""
import json

import numpy as np
import pytest

import raildyn
from conftest import SOURCE, cli

EXAMPLE = SOURCE / "examples" / "calibrate_synthetic.toml"


def test_calibrate_matches_the_cli_and_recovers_the_true_values(tmp):
    py = raildyn.calibrate(str(EXAMPLE), set=["calibrate.starts=1"], threads=1)
    code, _, err = cli("calibrate", EXAMPLE, "-o", tmp / "out", "-q", "--set", "calibrate.starts=1")
    assert code == 0, err
    doc = json.loads((tmp / "out" / "calibration.json").read_text())
    truth = [180e6, 30e3, 80e6, 60e3]
    for p, q, t in zip(py["calibration"]["parameters"], doc["parameters"], truth):
        assert p["key"] == q["key"]
        assert p["value"] == q["value"]  # the same computation, bit for bit
        assert abs(np.log(p["value"] / t)) <= 2 * p["sigma_log"], p["key"]
    fit = py["fit"]["direct_sleeper"]
    assert fit["f_Hz"].shape == fit["fitted"].shape == (200,)
    assert np.allclose(20 * np.log10(fit["fitted"] / fit["measured"]), fit["residual_dB"], atol=1e-9)
    assert "[track.pad]" in py["fitted_toml"]


def test_calibrate_bad_input_raises_input_error():
    with pytest.raises(raildyn.InputError, match="calibrate"):
        raildyn.calibrate(str(EXAMPLE), set=["calibrate.parameter.0.start=1e12"])
