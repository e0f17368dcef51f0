"""timeseries.h5 ([output] format = "hdf5") read with h5py (Debian python3-h5py)."""
import json

import numpy as np
import pytest

import raildyn
from conftest import FLAGSHIP, cli_run, read_csv_text

h5py = pytest.importorskip("h5py")

SETS = ["solver.distance=2 m"]  # 3600 steps


def test_h5_datasets_equal_the_csv_run_and_the_python_arrays(tmp):
    args = [a for s in SETS for a in ("--set", s)]
    summary = cli_run(FLAGSHIP, tmp / "h5", *args, "--set", "output.format=hdf5")
    cli_run(FLAGSHIP, tmp / "csv", *args)
    header, rows = read_csv_text(tmp / "csv" / "timeseries.csv")
    py = raildyn.run(FLAGSHIP, set=SETS)["time_series"]
    units = {"t_s": "s", "F_w1_N": "N", "zw_w1_m": "m", "rail_dip_a_m_per_s2": "m/s^2"}
    with h5py.File(tmp / "h5" / "timeseries.h5", "r") as f:
        assert sorted(f.keys()) == sorted(header)  # h5py lists by name
        assert f.attrs["columns"] == ",".join(header)  # the CSV order
        created = []
        f.id.links.iterate(lambda name: created.append(name.decode()), idx_type=h5py.h5.INDEX_CRT_ORDER)
        assert created == header  # creation order is tracked: CSV order
        assert json.loads(f.attrs["summary_json"]) == summary
        for k, name in enumerate(header):
            d = f[name][()]
            assert d.dtype == np.float64 and d.shape == (len(rows),)
            assert np.array_equal(d, py[name]), name  # full precision
            assert ["%.10g" % v for v in d] == [r[k] for r in rows], name  # the CSV's 10 digits
        for name, unit in units.items():
            assert f[name].attrs["unit"] == unit
    assert not (tmp / "h5" / "timeseries.csv").exists()
