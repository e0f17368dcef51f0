#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang + ASan + UBSan in build-fuzz/
# and runs each for SECONDS seconds (default 60) on its corpus.
#   scripts/fuzz.sh [SECONDS] [TARGET...]       TARGET: fuzz_case, fuzz_csv (default: both)
# Environment: BUILD (default build-fuzz), JOBS (build jobs, default nproc),
# MERGE (default 1; 0: leave fuzz/corpus unchanged, as in CI), TIMEOUT (seconds
# per input counted as a hang, default 1), SEED (libFuzzer -seed, default 0 =
# random; CI uses 1).
# The corpus under fuzz/corpus/<case|csv> is the seed (examples/*.toml,
# examples/data/*.csv and a few hand-written CSVs) plus inputs that reached new
# code; new inputs go to $BUILD/corpus-<target>, and it is merged back into
# fuzz/corpus with -merge=1 (only inputs that add coverage) at the end.
# A crash, hang (> 1 s per input), leak, ASan/UBSan report or a non-InputError
# exception escaping the loader stops the run and leaves crash-*/timeout-*
# files in $BUILD; reproduce with $BUILD/fuzz/<target> <file>.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-60}
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(fuzz_case fuzz_csv)
BUILD=${BUILD:-build-fuzz}
JOBS=${JOBS:-$(nproc)}
MERGE=${MERGE:-1}
TIMEOUT=${TIMEOUT:-1}
SEED=${SEED:-0}   # libFuzzer's -seed (0: a new random seed each run)
LAUNCHER=()
command -v ccache >/dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DRAILDYN_FUZZ=ON \
  -DRAILDYN_BUILD_TESTS=OFF -DRAILDYN_BUILD_BENCH=OFF "${LAUNCHER[@]}" >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target "${TARGETS[@]}"
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for t in "${TARGETS[@]}"; do
  seed=fuzz/corpus/${t#fuzz_}
  work=$BUILD/corpus-$t
  mkdir -p "$work"
  echo "== $t: ${SECONDS_PER_TARGET} s on $seed"
  (cd "$BUILD" && ./fuzz/"$t" -max_total_time="$SECONDS_PER_TARGET" -timeout="$TIMEOUT" -seed="$SEED" -rss_limit_mb=2048 \
     -max_len=65536 -print_final_stats=1 "corpus-$t" "../$seed")
  # Keep the seed corpus small: add only the inputs that bring new coverage.
  [ "$MERGE" = 1 ] || continue
  "$BUILD/fuzz/$t" -merge=1 -max_len=65536 "$seed" "$work" >/dev/null 2>&1 || true
done
