#!/usr/bin/env bash
# Runs every benchmark of a Release build and prints one JSON line per
# benchmark, so that two versions can be compared with the same command:
#
#   {"name": ..., "wall_s": ..., "steps": ..., "dofs": ..., "steps_per_s": ...,
#    "yardstick_us": ..., "yardsticks": ...}
#
# wall_s is the median over 5 repetitions of the wall time of one iteration
# (a whole run for the case benchmarks, one step for *Step, one call for the
# kernels); steps is the number of time steps in it (1 for kernels and single
# steps), dofs the model's DOFs (null where there is no model), steps_per_s =
# steps / wall_s, yardstick_us the yardstick measured in the same process
# (bench/yardstick.hpp, docs/performance.md) and yardsticks = wall_s / yardstick.
# Google Benchmark programs are run with
# --benchmark_format=json and their median aggregates converted; bench_scaling
# prints the same lines itself (--json).
#
#   scripts/bench.sh [BUILD_DIR] [REGEX]    BUILD_DIR defaults to build/, REGEX
#                                           selects benchmark programs by name
#   e.g. scripts/bench.sh build 'flagship|diff_case' > before.jsonl
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
filter="${2:-.}"
bench_dir="$build/bench"
if [[ ! -d "$bench_dir" ]]; then
  echo "bench.sh: no $bench_dir (configure and build with -DCMAKE_BUILD_TYPE=Release first)" >&2
  exit 2
fi
if ! grep -q 'CMAKE_BUILD_TYPE:STRING=Release' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "bench.sh: warning: $build is not a Release build; the times mean little" >&2
fi

convert() {  # Google Benchmark JSON (stdin) -> one line per benchmark (median aggregate)
  python3 -c '
import json, sys
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
doc = json.load(sys.stdin)
for b in doc.get("benchmarks", []):
    if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
        continue
    if b.get("run_type") != "aggregate" and b.get("repetitions", 1) > 1:
        continue
    wall = b["real_time"] * scale[b["time_unit"]]
    steps = b.get("steps", 1)
    dofs = b.get("dofs")
    name = sys.argv[1] + "/" + b.get("run_name", b["name"])
    print(json.dumps({"name": name, "wall_s": float("%.6g" % wall), "steps": int(round(steps)),
                      "dofs": None if dofs is None else int(round(dofs)),
                      "steps_per_s": float("%.6g" % (steps / wall)),
                      "yardstick_us": b.get("yardstick_us"),
                      "yardsticks": None if b.get("yardsticks") is None else float("%.6g" % b["yardsticks"])}))
' "$1"
}

status=0
for exe in "$bench_dir"/bench_*; do
  [[ -x "$exe" && -f "$exe" ]] || continue
  name="$(basename "$exe")"
  [[ "$name" =~ $filter ]] || continue
  if [[ "$name" == bench_scaling ]]; then
    "$exe" --json || status=1
  else
    "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null |
      convert "${name#bench_}" || status=1
  fi
done
exit $status
