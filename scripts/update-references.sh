#!/usr/bin/env bash
# Rewrites the regression references tests/reference/<name>.summary.json from
# a fresh run of every examples/<name>.toml (checked by tests/regression/test_examples_regression.cpp).
#
# WHEN TO RUN IT: only after an INTENDED change of results, i.e.
#   * a new example (it has no reference yet), or a changed example file;
#   * a deliberate change of the physics or numerics (model, element, contact,
#     time integration, ...) whose new results you have checked.
# Never run it just to make a failing test_examples pass: a failing comparison
# means the results moved, and that must be understood first.
# Review the diff of tests/reference/ and say in the commit message WHY the
# results changed (which change, and by how much, e.g. "w1 max 94.90 -> 95.12 kN
# because ...").
#
# Usage: scripts/update-references.sh            (from anywhere)
# Env:   BUILD_DIR  build folder (default: <repo>/build); configured as Release
#                   if it does not exist yet. The CLI is rebuilt if out of date.
# Needs: cmake, a C++ toolchain, python3 (standard library only).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
build="${BUILD_DIR:-$repo/build}"

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" --target raildyn -j"$(nproc 2>/dev/null || echo 2)"
cli="$build/raildyn"
[[ -x "$cli" ]] || { echo "update-references: $cli was not built" >&2; exit 1; }

shopt -s nullglob
examples=(examples/*.toml)
(( ${#examples[@]} > 0 )) || { echo "update-references: no examples/*.toml" >&2; exit 1; }

tmp="$(mktemp -d "${TMPDIR:-/tmp}/raildyn-references.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
mkdir -p tests/reference

for example in "${examples[@]}"; do
  name="$(basename "$example" .toml)"
  ref="tests/reference/$name.summary.json"
  # Only time-domain cases (with a [vehicle] table) have a run reference; the
  # others (e.g. receptance cases) are checked by their own tests.
  if ! grep -q '^\[vehicle\]' "$example"; then
    echo "skipped (no [vehicle] table): $example"
    continue
  fi
  # Relative case path, so that "case_file" in the reference is examples/<name>.toml.
  if ! "$cli" run "$example" -o "$tmp/$name" -q; then
    echo "update-references: $example failed; $ref left unchanged" >&2
    exit 1
  fi
  python3 - "$tmp/$name/summary.json" "$tmp/$name.summary.json" <<'PY'
import json, sys
src, dst = sys.argv[1], sys.argv[2]
with open(src) as f:
    s = json.load(f)
wheel_keys = ("static_contact_force_N", "max_contact_force_N", "min_contact_force_N",
              "impact_factor", "contact_loss_s")
ref = {
    "case_file": s["case_file"],
    "steps": s["steps"],
    "dt_s": s["dt_s"],
    "dofs": s["dofs"],
    "wheels": {w: {k: v[k] for k in wheel_keys} for w, v in s["wheels"].items()},
}
with open(dst, "w") as f:
    json.dump(ref, f, indent=2)  # floats as repr: they read back exactly
    f.write("\n")
PY
  if [[ ! -f "$ref" ]]; then
    state="new"
  elif cmp -s "$ref" "$tmp/$name.summary.json"; then
    state="unchanged"
  else
    state="CHANGED"
  fi
  mv "$tmp/$name.summary.json" "$ref"
  echo "$state: $ref"
done

# References whose example is gone.
for ref in tests/reference/*.summary.json; do
  name="$(basename "$ref" .summary.json)"
  if [[ ! -f "examples/$name.toml" ]]; then
    rm -f "$ref"
    echo "removed (no examples/$name.toml): $ref"
  fi
done
