#!/usr/bin/python3
"""Makes the SYNTHETIC measurement examples/data/measured_receptance.csv of
examples/calibrate_synthetic.toml: `raildyn receptance` of that case with the
"true" values below, plus Gaussian noise of 0.5 dB on |H| and the same in
phase (0.5 dB / 8.686 rad), seed 24. Usage:
    /usr/bin/python3 examples/data/make_measured_receptance.py build/raildyn
"""
import csv, math, os, subprocess, sys, tempfile

import numpy as np

TRUE = {"track.pad.stiffness": "180e6", "track.pad.damping": "30e3",
        "track.ballast.stiffness": "80e6", "track.ballast.damping": "60e3"}
NOISE_DB = 0.5
FRFS = ["sleeper", "sleeper_to_midspan"]

here = os.path.dirname(os.path.abspath(__file__))
case = os.path.join(here, "..", "calibrate_synthetic.toml")
exe = sys.argv[1] if len(sys.argv) > 1 else "raildyn"
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "r")
    cmd = [exe, "receptance", case, "-o", out, "-q"]
    for k, v in TRUE.items():
        cmd += ["--set", f"{k}={v}"]
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "receptance.csv")) as f:
        rows = list(csv.DictReader(f))
rng = np.random.default_rng(24)
header = ["f_Hz"]
for n in FRFS:
    header += [f"{n}_abs_m_per_N", f"{n}_phase_rad"]
with open(os.path.join(here, "measured_receptance.csv"), "w", newline="") as f:
    f.write("# SYNTHETIC: raildyn receptance of examples/calibrate_synthetic.toml with " +
            ", ".join(f"{k}={v}" for k, v in TRUE.items()) +
            f" + {NOISE_DB} dB Gaussian noise (seed 24); made by examples/data/make_measured_receptance.py\n")
    w = csv.writer(f, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        line = [r["f_Hz"]]
        for n in FRFS:
            a = float(r[f"{n}_abs_m_per_N"]) * 10 ** (NOISE_DB * rng.standard_normal() / 20)
            p = float(r[f"{n}_phase_rad"]) + NOISE_DB / (20 / math.log(10)) * rng.standard_normal()
            line += [f"{a:.6e}", f"{p:.6f}"]
        w.writerow(line)
