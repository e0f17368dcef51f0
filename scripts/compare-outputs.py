#!/usr/bin/env python3
"""Runs every example through two raildyn executables and compares the outputs.

A refactoring must not change results: every file written by `run`,
`receptance`, `modes`, `freq` and `study` on every examples/*.toml must be
byte-identical between the executable before (BASE) and after (NEW) the change,
except for

  * wall-clock times (JSON keys containing "wall"; the study.csv column "wall_s"),
  * names renamed on purpose, given as --rename OLD=NEW (applied to BASE's text
    before the comparison; list them in the closing note and docs/input.md),
  * examples of a feature BASE does not have: BASE exits 2 with "unknown key"
    where NEW succeeds (listed as skipped, not compared).

Usage:
  scripts/compare-outputs.py --base OLD/raildyn --new build/raildyn [--out DIR]
                             [--only NAME ...] [--quick] [--rename OLD=NEW ...]

--quick skips the studies (the slowest part); the default compares everything
(a few minutes on two cores).
Exit 0 if everything matched, 1 if anything differed (each difference printed).
Needs python3 (standard library only).
"""

import argparse
import filecmp
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def commands_for(path):
    """The raildyn commands that apply to an example file, from its tables."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    tables = set(re.findall(r"^\[([a-z_.]+)\]", text, flags=re.M))
    cmds = []
    if "study" in tables:
        return ["study"]
    if "vehicle" in tables:
        cmds.append("run")
    if "freq" in tables:
        cmds.append("freq")
    if "receptance" in tables:
        cmds.append("receptance")
    if "track" in tables:
        cmds.append("modes")
    return cmds


def strip_wall(obj):
    if isinstance(obj, dict):
        return {k: strip_wall(v) for k, v in obj.items() if "wall" not in k}
    if isinstance(obj, list):
        return [strip_wall(v) for v in obj]
    return obj


def strip_wall_csv(text):
    lines = text.splitlines()
    if not lines:
        return text
    head = lines[0].split(",")
    if "wall_s" not in head:
        return text
    k = head.index("wall_s")
    out = []
    for line in lines:
        cells = line.split(",")
        if len(cells) == len(head):
            del cells[k]
        out.append(",".join(cells))
    return "\n".join(out)


def normalise(path, text, renames):
    for old, new in renames:
        text = text.replace(old, new)
    if path.endswith(".json"):
        try:
            return json.dumps(strip_wall(json.loads(text)), sort_keys=True, indent=1)
        except json.JSONDecodeError:
            return text
    if path.endswith("study.csv"):
        return strip_wall_csv(text)
    return text


def compare_trees(a, b, renames, label):
    problems = []
    files_a, files_b = set(), set()
    for root, sub, files in os.walk(a):
        for f in files:
            files_a.add(os.path.relpath(os.path.join(root, f), a))
    for root, sub, files in os.walk(b):
        for f in files:
            files_b.add(os.path.relpath(os.path.join(root, f), b))
    marker = {".raildyn-output"}  # written by NEW only (the --force marker)
    for f in sorted(f for f in files_a ^ files_b if os.path.basename(f) not in marker):  # also cases/NNN/, figures/
        problems.append(f"{label}: {f} only in {'base' if f in files_a else 'new'}")
    for f in sorted(files_a & files_b):
        pa, pb = os.path.join(a, f), os.path.join(b, f)
        if filecmp.cmp(pa, pb, shallow=False):
            continue
        if f.endswith((".json", ".csv", ".txt")):
            with open(pa, encoding="utf-8") as fa, open(pb, encoding="utf-8") as fb:
                ta, tb = normalise(f, fa.read(), renames), normalise(f, fb.read(), [])
            if ta == tb:
                continue
            la, lb = ta.splitlines(), tb.splitlines()
            where = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
            problems.append(f"{label}: {f} differs at line {where + 1}:\n"
                            f"    base: {la[where] if where < len(la) else '<end>'}\n"
                            f"    new:  {lb[where] if where < len(lb) else '<end>'}")
        elif f.endswith(".h5"):
            problems.append(f"{label}: {f} differs (binary)")
        else:
            problems.append(f"{label}: {f} differs (binary)")
    return problems


def run(exe, cmd, example, out):
    args = [exe, cmd, example, "-o", out, "-q"]
    if cmd in ("receptance", "freq", "study"):
        args += ["--threads", "2"]
    p = subprocess.run(args, cwd=REPO, capture_output=True, text=True)
    return p.returncode, p.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--base", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--out")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--quick", action="store_true", help="skip the studies")
    ap.add_argument("--rename", nargs="*", default=[])
    a = ap.parse_args()
    renames = [tuple(r.split("=", 1)) for r in a.rename]
    out = a.out or tempfile.mkdtemp(prefix="raildyn-compare-")
    examples = sorted(f for f in os.listdir(os.path.join(REPO, "examples")) if f.endswith(".toml"))
    if a.only:
        examples = [e for e in examples if os.path.splitext(e)[0] in a.only or e in a.only]
    problems, new_feature, compared = [], [], 0
    for e in examples:
        name = os.path.splitext(e)[0]
        for cmd in commands_for(os.path.join(REPO, "examples", e)):
            if a.quick and cmd == "study":
                continue
            label = f"{cmd} {e}"
            outs = []
            for tag, exe in (("base", a.base), ("new", a.new)):
                d = os.path.join(out, tag, f"{name}.{cmd}")
                if os.path.exists(d):
                    shutil.rmtree(d)
                rc, err = run(os.path.abspath(exe), cmd, os.path.join("examples", e), d)
                outs.append((rc, err, d))
            (rca, ea, da), (rcb, eb, db) = outs
            if rca == 2 and rcb == 0 and "unknown key" in ea:
                # An example of a feature the base does not have (a key it does not know): nothing to compare.
                new_feature.append(f"{label}: the base does not know a key of it ({ea.strip()})")
                continue
            if rca != rcb:
                problems.append(f"{label}: exit {rca} (base) vs {rcb} (new)\n    base: {ea.strip()}\n    new:  {eb.strip()}")
                continue
            if ea != eb:
                for old, new in renames:
                    ea = ea.replace(old, new)
                if ea != eb:
                    problems.append(f"{label}: stderr differs\n    base: {ea.strip()}\n    new:  {eb.strip()}")
            if os.path.isdir(da) or os.path.isdir(db):
                problems += compare_trees(da, db, renames, label)
            compared += 1
            print(f"compared {label}: {'ok' if not any(p.startswith(label + ':') for p in problems) else 'DIFFERS'}",
                  flush=True)
    for p in new_feature:
        print(f"skipped {p}")
    for p in problems:
        print(p)
    print(f"{compared} command runs compared, {len(problems)} differences (outputs in {out})")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
