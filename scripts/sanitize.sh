#!/usr/bin/env bash
# Builds the test suite and the CLI with g++ -fsanitize=address,undefined
# (LeakSanitizer included) in build-asan/ and runs it; any ASan/UBSan/LSan
# report fails the run (halt_on_error). Then runs the CLI on the examples
# listed in EXAMPLES below under the same sanitizers (LeakSanitizer checks the
# whole program at exit).
#   scripts/sanitize.sh [CTEST_ARGS...]     e.g. scripts/sanitize.sh -R Study
# Environment: BUILD (default build-asan), JOBS (default nproc).
# The MPI study tests run without LeakSanitizer (see below).
# Skipped (10x slower under ASan, several minutes each; the same code paths
# are covered by the faster tests): see EXCLUDE below.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-asan}
JOBS=${JOBS:-$(nproc)}
EXCLUDE=${EXCLUDE:-'Examples\.|Seed001Wps|Seed001Receptance'}
# The Python module is not built: an ASan-instrumented extension cannot be
# loaded by an uninstrumented python3 (its tests run in the normal build).
LAUNCHER=()
command -v ccache >/dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=g++ -DRAILDYN_BUILD_BENCH=OFF -DRAILDYN_BUILD_PYTHON=OFF "${LAUNCHER[@]}" \
  -DCMAKE_CXX_FLAGS="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$BUILD" -j"$JOBS"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" --timeout 600 -E "$EXCLUDE|StudyMpi" "$@"
# The MPI study tests (mpirun raildyn) with ASan and UBSan but without
# LeakSanitizer: Open MPI 4.1 keeps ≈ 116 kB of its start-up allocations until
# exit, in its libraries and dlopen'ed components, whose stacks LeakSanitizer
# cannot unwind (no frame pointers), so they cannot be told apart by suppressions.
ASAN_OPTIONS=${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0} \
  ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" --timeout 600 -R StudyMpi
# The CLI on short examples (LeakSanitizer at exit): run, receptance, modes.
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$BUILD/raildyn" run examples/smooth_track.toml -o "$out/run" -q
"$BUILD/raildyn" run examples/seed002_wheelflat.toml -o "$out/flat" -q --set solver.distance="1 m"
"$BUILD/raildyn" receptance examples/seed002_track_receptance.toml -o "$out/rec" -q --threads 2
"$BUILD/raildyn" modes examples/smooth_track.toml -o "$out/modes" -q --count 20
echo "sanitize.sh: clean"
