#!/usr/bin/env bash
# Installs dependencies, builds raildyn (Release) and runs the whole test suite,
# then a short fuzz run of the input readers (libFuzzer, clang, ASan + UBSan:
# 30 s per target on the stored corpus, which the suite also replays).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The corpus stays as committed (MERGE=0); 10 s per input before an input
# counts as a hang, for a shared, noisy machine (scripts/fuzz.sh uses 1 s); a
# fixed seed, so that a failure can be reproduced.
MERGE=0 TIMEOUT=10 SEED=1 bash scripts/fuzz.sh 30
