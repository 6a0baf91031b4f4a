#!/usr/bin/env bash
# The study's packed-bed tunnels over several beds (sec. 5.1: five beds per tube): horizontal
# tubes withdrawn from the real, scaled and layered beds, and how often each tunnel is fully
# visible before and after the collapsed clumps are cleared, beside the study's findings. The
# beds are shortened along the tunnel (--particles, default 1: the shortest, about 200 mm with
# the default rocks), so they are easier to see through than the study's 300 mm. A benchmark,
# not a test: a real or layered bed takes 3 to 5 minutes on one core, a scaled one seconds.
# Usage: bench/bench_tunnels.sh [LIBRARY.json]   (SEEDS=5 BEDS="real scaled layered"
#        DIAMETERS="15 30 60" PARTICLES=1 TUBE_FRICTION=0 MIDDLE_LAYER_MM=100 in the
#        environment; MIDDLE_LAYER_MM is the layered bed's scaled layer, the study's 100 mm)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "${1:-}"
SEEDS="${SEEDS:-5}" BEDS="${BEDS:-real scaled layered}" DIAMETERS="${DIAMETERS:-15 30 60}"
PARTICLES="${PARTICLES:-1}" TUBE_FRICTION="${TUBE_FRICTION:-0}" MIDDLE_LAYER_MM="${MIDDLE_LAYER_MM:-100}"
declare -A study=([real]="mostly zero; some stable once cleared" [scaled]="partial, 1-2 full; zero for 30, 60"
  [layered]="15 mm all full; most full or partial")
printf "%-8s %4s %6s %9s %9s %9s %9s %9s %8s\n" bed mm seeds free full full_clr collapsed top_layer \
  "wall s"
for bed in $BEDS; do
  for d in $DIAMETERS; do
    start=$(date +%s)
    j="$work/$bed-$d.json"
    middle=()
    [ "$bed" = layered ] && middle=(--set middle_layer_mm="$MIDDLE_LAYER_MM")
    "$exe" experiment tunnel --library "$lib" --props "$props" --particles "$PARTICLES" \
      --seeds "$SEEDS" --set bed="$bed" --set diameter_mm="$d" \
      --set tube_friction="$TUBE_FRICTION" "${middle[@]}" --json >"$j" 2>/dev/null ||
      { echo "$bed $d failed" >&2; continue; }
    python3 - "$j" "$bed" "$d" "$SEEDS" "$(($(date +%s) - start))" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
top = "%.1f" % d["collapsed_top_layer"] if "collapsed_top_layer" in d else "-"
print("%-8s %4s %6s %5.2f+-%-4.2f %9.2f %9.2f %9.1f %9s %8s" % (sys.argv[2], sys.argv[3], sys.argv[4],
      d["free_fraction"], d.get("free_fraction_spread", 0), d["fully_visible"],
      d["fully_visible_cleared"], d["collapsed_clumps"], top, sys.argv[5]))
PY
  done
  echo "         study: ${study[$bed]}"
done
echo "free: mean free fraction +- spread over the seeds; full, full_clr: fraction of beds fully"
echo "visible before and after clearing; collapsed: mean clumps in the tunnel's space;"
echo "top_layer: of them from the layered bed's top layer."
