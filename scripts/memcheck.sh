#!/usr/bin/env bash
# Runs the CLI of a normal (Release) build under valgrind memcheck on the
# examples below: any invalid read/write, use of uninitialised memory or
# definite/indirect leak fails the run (exit 1). Complements scripts/sanitize.sh
# (ASan/UBSan/LSan on the test suite), which cannot see uninitialised reads.
#   scripts/memcheck.sh [BUILD]        default BUILD=build (needs valgrind: apt-get install valgrind)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
BIN="$BUILD/raildyn"
[ -x "$BIN" ] || { echo "memcheck.sh: $BIN not found; build first" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "memcheck.sh: valgrind not installed" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
vg() {
  echo "== raildyn $*"
  valgrind -q --tool=memcheck --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
    --show-leak-kinds=definite,indirect "$BIN" "$@"
}
vg run examples/flagship_diff_dip.toml -o "$out/run" -q
vg run examples/seed002_wheelflat.toml -o "$out/flat" -q --set solver.distance="1 m"
vg run examples/smooth_track.toml -o "$out/modal" -q --set solver.scheme=modal --set solver.modal_cutoff="1 kHz" \
  --set solver.distance="0.5 m"
vg receptance examples/seed002_track_receptance.toml -o "$out/rec" -q --set receptance.count=40 --threads 2
vg modes examples/smooth_track.toml -o "$out/modes" -q --count 10
vg analyze "$out/run/timeseries.csv" --column F_w1_N -o "$out/analyze" -q --psd --octave --cwt --lowpass-max \
  --indicators
# Input errors (exit 2) must be clean too: an existing output folder, a bad value.
for args in "run examples/flagship_diff_dip.toml -o $out/run -q" \
            "run examples/flagship_diff_dip.toml -o $out/bad -q --set track.pad.stiffness=-1"; do
  set +e
  # shellcheck disable=SC2086
  vg $args 2>/dev/null
  code=$?
  set -e
  [ "$code" = 2 ] || { echo "memcheck.sh: expected exit 2, got $code: raildyn $args" >&2; exit 1; }
done
echo "memcheck.sh: clean"
