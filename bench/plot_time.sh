#!/usr/bin/env bash
# The time of `raildyn plot` on a run folder (issue 22 §1: target <= 2 s on a
# quiet machine): the guide's seed-001 run with indicators, PSD and the local
# wavelet spectrum (8 figures), plotted N times (default 5); prints each wall
# and CPU time (user + sys, children included) and the medians.
#
#   bench/plot_time.sh [build/raildyn] [N]
#
# Wall times depend on the load of the machine; CPU time less so. A plot
# script other than the build tree's: RAILDYN_PLOT_SCRIPT=... (docs/input.md §12).
set -euo pipefail
raildyn=${1:-build/raildyn}
n=${2:-5}
here=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$raildyn" run "$here/examples/seed001_singular_defect.toml" -o "$dir/run" -q \
  --set postprocess.indicators=true --set postprocess.wavelet=true --set postprocess.psd=true
walls=() cpus=()
for ((i = 0; i < n; i++)); do
  /usr/bin/time -f "%e %U %S" -o "$dir/time" "$raildyn" plot "$dir/run" -q
  read -r wall user sys < "$dir/time"
  cpu=$(echo "$user + $sys" | bc)
  echo "plot $((i + 1)): wall $wall s, cpu $cpu s"
  walls+=("$wall") cpus+=("$cpu")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
echo "median of $n: wall $(median "${walls[@]}") s, cpu $(median "${cpus[@]}") s ($(ls "$dir/run/figures" | grep -c '\.png$') figures, $(nproc) CPUs, load $(cut -d' ' -f1 /proc/loadavg))"
