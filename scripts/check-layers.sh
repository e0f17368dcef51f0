#!/usr/bin/env bash
# Fails when a file includes a header of a layer it must not depend on
# (docs/architecture.md, "Layers"). The layers and what each may include:
#
#   core                                   (nothing of raildyn)
#   track, vehicle, contact, excitation,   core
#   analysis
#   solver                                 track vehicle contact excitation analysis core
#   simulation                             solver and below
#   io                                     simulation and below
#   commands                               io and below
#   app/, python/, bench/, fuzz/           commands and below
#
# Checked: src/raildyn/<layer>/ and tests/<layer>/ (a layer's tests link only
# that layer's library, tests/CMakeLists.txt); tests/{cli,examples,integration,
# reliability,seed002} are whole-program tests and may include anything.
# tests/support/*.hpp headers are checked against the lowest test folder that
# includes them. Usage: scripts/check-layers.sh (exit 1 on a violation).
set -euo pipefail
cd "$(dirname "$0")/.."

declare -A allowed=(
  [core]="core"
  [track]="track core"
  [vehicle]="vehicle core"
  [contact]="contact core"
  [excitation]="excitation core"
  [analysis]="analysis core"
  [solver]="solver track vehicle contact excitation analysis core"
  [simulation]="simulation solver track vehicle contact excitation analysis core"
  [io]="io simulation solver track vehicle contact excitation analysis core"
  [commands]="commands io simulation solver track vehicle contact excitation analysis core"
)
allowed[app]="${allowed[commands]}"

bad=0
# check FILE LAYER: every "raildyn/<x>/..." include of FILE must be allowed for LAYER.
check() {
  local file=$1 layer=$2 inc
  while IFS= read -r inc; do
    local dep=${inc#raildyn/}
    dep=${dep%%/*}
    if [[ " ${allowed[$layer]} " != *" $dep "* ]]; then
      echo "check-layers: $file ($layer) includes raildyn/$dep/ (allowed: ${allowed[$layer]})"
      bad=1
    fi
  done < <(grep -hoE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"raildyn/[a-z_]+/' "$file" | grep -oE 'raildyn/[a-z_]+/' || true)
}

# check_support FILE LAYER: the test-support headers FILE includes ("../support/x.hpp"),
# recursively, must also be allowed for LAYER.
check_support() {
  local file=$1 layer=$2 h
  while IFS= read -r h; do
    local path="tests/support/$h"
    [[ -f $path ]] || continue
    check "$path" "$layer"
    check_support "$path" "$layer"
  done < <(grep -hoE '#include "(\.\./support/)?[a-z0-9_]+\.hpp"' "$file" | sed -E 's#^[^"]*"(\.\./support/)?##; s#"$##' || true)
}

for layer in "${!allowed[@]}"; do
  [[ $layer == app ]] && continue
  for dir in "src/raildyn/$layer" "tests/$layer"; do
    [[ -d $dir ]] || continue
    while IFS= read -r -d '' f; do
      check "$f" "$layer"
      [[ $dir == tests/* ]] && check_support "$f" "$layer"
    done < <(find "$dir" -type f \( -name '*.cpp' -o -name '*.hpp' \) -print0)
  done
done
for dir in app python bench fuzz; do
  [[ -d $dir ]] || continue
  while IFS= read -r -d '' f; do check "$f" app; done < <(find "$dir" -type f \( -name '*.cpp' -o -name '*.hpp' \) -print0)
done

if [[ $bad -ne 0 ]]; then
  echo "check-layers: FAILED (move the file to a layer that may depend on what it includes, or the code to a lower layer)"
  exit 1
fi
echo "check-layers: every include respects the layers"
