#!/usr/bin/python3
"""Makes examples/data/seed003_delijn_table.csv, the contact table of
examples/seed003_delijn.toml: a tram wheel over a FLANGE-BEARING grooved-rail
crossing (seed 003 §3.3, De Lijn). Every value is ASSUMED (the seed gives
only "the passage of the wheel along the crossing panel is realised by
gradually decreasing the depth of the rail groove, until contact takes place
between the outer surface of the wheel flange and the bottom of the rail
groove, so that the wheel tread is then lifted").

1. The tread's candidates on the wing rail and the nose: `raildyn crossing`
   on the crossing below (raildyn's generator, docs/theory.md §15.2).
2. A third table rail, "floor", the groove bottom under the flange tip:
   the wheel centre's depth when the flange tip rests on it (positive =
   lower than on plain track) is CLEARANCE before the up-ramp (the floor
   2 mm below the flange: the tread carries the wheel), rises linearly to
   -LIFT (the tread lifted 1 mm off the running level) over RAMP, stays there
   across the gap and the nose's ramp, and falls back the same way. The flange
   tip's rolling radius is R0 + FLANGE_HEIGHT, its transverse radius
   FLANGE_TIP_RADIUS; the floor is flat (no curvature).
Usage:
    /usr/bin/python3 examples/data/make_delijn_table.py build/raildyn
"""
import csv, os, subprocess, sys, tempfile

R0 = 0.34                 # new tram wheel [m]
FLANGE_HEIGHT = 0.020     # [m]
FLANGE_TIP_RADIUS = 0.008 # [m]
CLEARANCE = 0.002         # floor below the flange tip at the foot of the ramps [m]
LIFT = 0.001              # tread above the running level on the plateau [m]
UP = (-0.8, -0.5)         # x of the up-ramp (from the IP) [m]; the knuckle is at -0.216 m
DOWN = (0.7, 1.0)         # x of the down-ramp [m]; the nose reaches the running level at 0.372 m
STEP = 0.002              # [m]
X_START, X_END = -1.0, 1.5

CROSSING = f"""
title = "De Lijn crossing, tread part (examples/data/make_delijn_table.py)"
[crossing]
crossing_ratio = 6
flangeway = "36 mm"
head_width = "55 mm"
head_radius = "300 mm"
corner_radius = "13 mm"
wing_rise = "0 mm"
nose_tip_width = "12 mm"
nose_drop = "3 mm"
nose_ramp = "0.3 m"
rail_wear = "0 mm"
x_start = "{X_START} m"
x_end = "{X_END} m"
step = "{STEP * 1e3:g} mm"
[crossing.wheel]
radius = "{R0} m"
conicity = 0.025
"""


def floor_depth(x):
    """Wheel-centre depth with the flange on the groove floor, or None (no floor there)."""
    if x < UP[0] or x > DOWN[1]:
        return None
    if x < UP[1]:
        s = (x - UP[0]) / (UP[1] - UP[0])
    elif x <= DOWN[0]:
        s = 1.0
    else:
        s = (DOWN[1] - x) / (DOWN[1] - DOWN[0])
    return CLEARANCE - (CLEARANCE + LIFT) * s


here = os.path.dirname(os.path.abspath(__file__))
exe = sys.argv[1] if len(sys.argv) > 1 else "raildyn"
with tempfile.TemporaryDirectory() as tmp:
    case = os.path.join(tmp, "crossing.toml")
    with open(case, "w") as f:
        f.write(CROSSING)
    subprocess.run([exe, "crossing", case, "-o", os.path.join(tmp, "out"), "-q"], check=True)
    with open(os.path.join(tmp, "out", "contact_table.csv")) as f:
        rows = [r for r in csv.reader(l for l in f if not l.startswith("#"))]
header, rows = rows[0], rows[1:]
by_x = {}
for r in rows:
    by_x.setdefault(r[0], []).append(r)
out = os.path.join(here, "seed003_delijn_table.csv")
with open(out, "w", newline="") as f:
    f.write("# ASSUMED flange-bearing crossing (seed 003, De Lijn): raildyn crossing's tread table + the groove "
            "floor under the flange; made by examples/data/make_delijn_table.py\n")
    w = csv.writer(f, lineterminator="\n")
    w.writerow(header)
    for xs, group in by_x.items():
        for r in group:
            w.writerow([xs, r[1]] + [f"{float(v):.9g}" for v in r[2:]])
        d = floor_depth(float(xs))
        if d is not None:
            w.writerow([xs, "floor", f"{d:.9g}", f"{-FLANGE_HEIGHT - d:.9g}", "-0.01", f"{R0 + FLANGE_HEIGHT:.9g}",
                        f"{1 / FLANGE_TIP_RADIUS:.9g}", "0", "0"])
print(out)
