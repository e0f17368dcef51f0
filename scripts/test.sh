#!/usr/bin/env bash
# Installs dependencies, checks the layering (scripts/check-layers.sh) and the
# format (scripts/check-format.sh), builds raildyn (Release, warnings as
# errors) and runs the whole test suite (the long example runs included),
# then a short fuzz run of the input readers (libFuzzer, clang, ASan + UBSan:
# 30 s per target on the stored corpus, which the suite also replays).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# The layering and the format are checked before anything is built.
bash scripts/check-layers.sh
bash scripts/check-format.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRAILDYN_WERROR=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The corpus stays as committed (MERGE=0); 10 s per input before an input
# counts as a hang, for a shared, noisy machine (scripts/fuzz.sh uses 1 s); a
# fixed seed, so that a failure can be reproduced.
MERGE=0 TIMEOUT=10 SEED=1 bash scripts/fuzz.sh 30
