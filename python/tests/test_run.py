"""raildyn.run / receptance / study against the command line."""
import json
import math
import pathlib
import tomllib

import numpy as np
import pytest

import raildyn
from conftest import FLAGSHIP, SOURCE, cli, cli_run, read_csv_text


@pytest.fixture(scope="module")
def flagship():
    return raildyn.run(str(FLAGSHIP))


def test_flagship_pmax_equals_the_cli_summary(flagship, tmp):
    summary = cli_run(FLAGSHIP, tmp / "out")
    for wheel, w in summary["wheels"].items():
        py = flagship["summary"]["wheels"][wheel]
        for key in ("max_contact_force_N", "min_contact_force_N", "static_contact_force_N", "time_of_max_s"):
            assert abs(py[key] - w[key]) <= 1e-12 * abs(w[key]), key
    assert flagship["summary"]["steps"] == summary["steps"] == 9000
    assert flagship["summary"]["input"] == summary["input"]


def test_time_series_are_the_csv_columns_to_their_digits(flagship, tmp):
    cli_run(FLAGSHIP, tmp / "out")
    header, rows = read_csv_text(tmp / "out" / "timeseries.csv")
    series = flagship["time_series"]
    assert list(series) == header
    assert "t_s" in series and "F_w1_N" in series and "rail_dip_a_m_per_s2" in series
    for k, name in enumerate(header):
        a = series[name]
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (len(rows),)
        text = ["%.10g" % v for v in a]
        mismatches = sum(t != r[k] for t, r in zip(text, rows))
        assert mismatches == 0, name
    # P_max of the summary is the maximum over all steps (output.every = 1)
    assert series["F_w1_N"].max() == flagship["summary"]["wheels"]["w1"]["max_contact_force_N"]


def test_dict_input_equals_file_input(flagship):
    case = tomllib.loads(FLAGSHIP.read_text())
    from_dict = raildyn.run(case)
    assert list(from_dict["time_series"]) == list(flagship["time_series"])
    for name, a in flagship["time_series"].items():
        assert np.array_equal(from_dict["time_series"][name], a), name
    s_dict, s_file = dict(from_dict["summary"]), dict(flagship["summary"])
    assert s_dict.pop("case_file") == "<dict>"
    assert s_file.pop("case_file") == str(FLAGSHIP)
    for s in (s_dict, s_file):
        s.pop("wall_s")
    assert s_dict == s_file


def test_set_overrides_like_the_cli(tmp):
    sets = ["vehicle.speed=60 km/h", "solver.distance=1.5 m"]
    summary = cli_run(FLAGSHIP, tmp / "out", *[a for s in sets for a in ("--set", s)])
    for given in (sets, {"vehicle.speed": "60 km/h", "solver.distance": "1.5 m"}):
        r = raildyn.run(FLAGSHIP, set=given)  # a pathlib.Path works as well as a str
        assert r["summary"]["wheels"]["w1"]["max_contact_force_N"] == summary["wheels"]["w1"]["max_contact_force_N"]
        assert r["summary"]["input"]["vehicle"]["speed"] == pytest.approx(60 / 3.6, rel=1e-15)


def bad_case_file(tmp):
    text = FLAGSHIP.read_text().replace('damping = "25 kN s/m"', 'dampin = "25 kN s/m"')
    path = tmp / "bad.toml"
    path.write_text(text)
    return path


def test_bad_key_raises_value_error_with_the_cli_message(tmp):
    path = bad_case_file(tmp)
    code, _, err = cli("run", path, "-o", tmp / "out")
    assert code == 2
    assert err.startswith("raildyn: error: ")
    message = err[len("raildyn: error: "):].rstrip("\n")
    assert "track.pad.dampin: unknown key" in message
    with pytest.raises(ValueError) as e:
        raildyn.run(str(path))
    assert str(e.value) == message
    assert isinstance(e.value, raildyn.InputError)


def test_bad_key_in_a_dict_names_the_dict_and_the_key(tmp):
    path = bad_case_file(tmp)
    _, _, err = cli("run", path, "-o", tmp / "out")
    file_message = err[len("raildyn: error: "):].rstrip("\n")
    with pytest.raises(ValueError) as e:
        raildyn.run(tomllib.loads(path.read_text()))
    # same text, "<dict>" for "bad.toml:LINE" (the line of generated TOML would mean nothing)
    prefix = f"{path}:"
    assert file_message.startswith(prefix)
    rest = file_message[len(prefix):].split(":", 1)[1]
    assert str(e.value) == "<dict>:" + rest


def test_values_without_a_toml_equivalent_are_rejected():
    case = tomllib.loads(FLAGSHIP.read_text())
    case["track"]["pad"]["stiffness"] = None
    with pytest.raises(ValueError, match=r"<dict>: track\.pad\.stiffness = None: TOML has no null"):
        raildyn.run(case)
    with pytest.raises(TypeError):
        raildyn.run(42)


def test_numpy_values_in_a_dict():
    case = tomllib.loads(FLAGSHIP.read_text())
    case["solver"]["distance"] = np.float64(1.0)
    case["track"]["bays"] = np.int64(100)
    r = raildyn.run(case)
    assert r["summary"]["steps"] == 1800  # 1 m at 100 km/h, 2e-5 s


def test_postprocess_arrays_equal_the_cli_files(tmp):
    case = tomllib.loads(FLAGSHIP.read_text())
    case["postprocess"] = {"psd": True, "indicators": True}
    path = tmp / "pp.toml"
    # the same case as a file for the CLI: the flagship text plus a [postprocess] table
    path.write_text(FLAGSHIP.read_text() + "\n[postprocess]\npsd = true\nindicators = true\n")
    summary = cli_run(path, tmp / "out")
    r = raildyn.run(case)
    assert r["summary"]["postprocess"] == summary["postprocess"]
    header, rows = read_csv_text(tmp / "out" / "psd.csv")
    assert list(r["psd"]) == header
    for k, name in enumerate(header):
        assert ["%.10g" % v for v in r["psd"][name]] == [row[k] for row in rows], name


def test_receptance_columns_equal_the_cli_csv(tmp):
    case = SOURCE / "examples" / "seed002_track_receptance.toml"
    sets = ["receptance.count=60"]
    code, _, err = cli("receptance", case, "-o", tmp / "out", "-q", "--threads", "2",
                       *[a for s in sets for a in ("--set", s)])
    assert code == 0, err
    r = raildyn.receptance(str(case), set=sets, threads=1)
    summary = json.loads((tmp / "out" / "summary.json").read_text())
    assert r["summary"]["frfs"] == summary["frfs"]
    header, rows = read_csv_text(tmp / "out" / "receptance.csv")
    assert list(r["receptance"]) == header
    for k, name in enumerate(header):
        expected = np.array([float(row[k]) for row in rows])
        assert np.array_equal(r["receptance"][name], expected), name  # 17 digits: exact
    f = r["receptance"]["f_Hz"]
    assert len(f) == 60


def test_two_rail_run_names_both_wheels_like_the_cli(tmp):
    # A dip on the left rail (docs/input.md §4.2.10): the left wheel hits it harder.
    case = SOURCE / "examples" / "two_rail_dip_left.toml"
    sets = ["solver.distance=4 m"]
    summary = cli_run(case, tmp / "out", *[a for s in sets for a in ("--set", s)])
    r = raildyn.run(case, set=sets)
    assert set(r["summary"]["wheels"]) == {"w1_left", "w1_right"} == set(summary["wheels"])
    for w in ("w1_left", "w1_right"):
        assert r["summary"]["wheels"][w]["max_contact_force_N"] == summary["wheels"][w]["max_contact_force_N"]
        assert r["time_series"]["F_%s_N" % w].max() == summary["wheels"][w]["max_contact_force_N"]
    wheels = r["summary"]["wheels"]
    assert wheels["w1_left"]["max_contact_force_N"] > wheels["w1_right"]["max_contact_force_N"]
    assert "rail_dip_left_u_m" in r["time_series"] and "rail_dip_right_u_m" in r["time_series"]


def test_crossing_run_equals_the_cli(tmp):
    # The tabulated contact of a crossing (docs/input.md §4.11): the wheel loses
    # contact on the wing rail and hits the nose, in Python as on the command line.
    case = SOURCE / "examples" / "seed003_crossing_run.toml"
    summary = cli_run(case, tmp / "out")
    r = raildyn.run(case)
    w = r["summary"]["wheels"]["w1"]
    for key in ("max_contact_force_N", "min_contact_force_N", "static_contact_force_N", "time_of_max_s"):
        assert w[key] == summary["wheels"]["w1"][key], key
    assert w["max_contact_force_N"] > 2 * w["static_contact_force_N"]
    assert w["min_contact_force_N"] == 0.0
    assert w["contact_loss_s"] > 0
    # one column set per contact point of the table's rails; the wheel's force is their sum
    series = r["time_series"]
    total = series["F_w1.wing_N"] + series["F_w1.nose_N"]
    assert abs(total.max() - w["max_contact_force_N"]) <= 1e-9 * w["max_contact_force_N"]


def test_crossing_in_a_freq_case_raises_value_error_naming_it(tmp):
    case = tomllib.loads((SOURCE / "examples" / "seed003_crossing_run.toml").read_text())
    case["freq"] = {"f_min": "10 Hz", "f_max": "1 kHz"}
    with pytest.raises(ValueError, match="crossing: the tabulated contact of a crossing is a time-domain model"):
        raildyn.freq(case)


def test_two_rail_receptance_points_name_their_rail(tmp):
    case = SOURCE / "examples" / "two_rail_concrete_sleeper.toml"
    sets = ["receptance.count=40"]
    code, _, err = cli("receptance", case, "-o", tmp / "out", "-q", *[a for s in sets for a in ("--set", s)])
    assert code == 0, err
    r = raildyn.receptance(str(case), set=sets, threads=1)
    header, rows = read_csv_text(tmp / "out" / "receptance.csv")
    assert list(r["receptance"]) == header
    for k, name in enumerate(header):
        assert np.array_equal(r["receptance"][name], np.array([float(row[k]) for row in rows])), name


def test_study_table_equals_the_cli_and_run(tmp):
    study = tmp / "study.toml"
    study.write_text(f"""
[study]
title = "speed"
base = "{FLAGSHIP}"
[study.set]
"solver.distance" = "1 m"
[[study.sweep]]
key = "vehicle.speed"
values = ["50 km/h", "100 km/h"]
""")
    code, _, err = cli("study", study, "-o", tmp / "out", "-q", "--threads", "1")
    assert code == 0, err
    r = raildyn.study(str(study), threads=2)
    table = r["table"]
    header, rows = read_csv_text(tmp / "out" / "study.csv")
    assert list(table) == header
    assert table["status"] == ["ok", "ok", "ok"]
    assert list(table["case"]) == [0, 1, 2]
    pmax = table["w1_max_contact_force_N"]
    assert ["%.10g" % v for v in pmax] == [row[header.index("w1_max_contact_force_N")] for row in rows]
    one = raildyn.run(str(FLAGSHIP), set=["solver.distance=1 m", "vehicle.speed=50 km/h"])
    assert r["study"]["cases"][1]["wheels"]["w1"]["max_contact_force_N"] == \
        one["summary"]["wheels"]["w1"]["max_contact_force_N"]


def test_study_input_error_is_a_value_error(tmp):
    study = tmp / "study.toml"
    study.write_text(f'[study]\nbase = "{FLAGSHIP}"\n[[study.sweep]]\nkey = "vehicle.sped"\nvalues = [1]\n')
    code, _, err = cli("study", study, "--dry-run")
    assert code == 2
    with pytest.raises(ValueError) as e:
        raildyn.study(str(study))
    assert str(e.value) == err[len("raildyn: error: "):].rstrip("\n")


def test_study_of_named_cases_gives_the_low_passed_probe_levels(tmp):
    # Seed 003's V1-V9 (examples/seed003_v1_v9.toml, mode = "list"): one row
    # per named case with the probes' 500 Hz low-pass rms; the ballast mat
    # (V5) lowers the soil level, the track geometry correction (V3) hardly
    # changes the rail's (docs/validation.md "Seed 003 ... V1-V9").
    r = raildyn.study(str(SOURCE / "examples" / "seed003_v1_v9.toml"), threads=2, output=tmp / "out")
    table = r["table"]
    assert list(table["label"])[:2] == ["V1 reference", "V2 profile correction (PC)"]
    assert len(table["label"]) == 9
    soil = np.asarray(table["soil_a_m_per_s2_lowpass_500Hz_rms"])
    rail = np.asarray(table["nose_a_m_per_s2_lowpass_500Hz_rms"])
    assert soil[4] < 0.8 * soil[0]
    assert abs(20 * np.log10(rail[2] / rail[0])) < 1.0
    assert r["study"]["mode"] == "list"
