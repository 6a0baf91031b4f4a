#!/usr/bin/env bash
# The study's lab tests at full size with its final calibrated properties
# (scans/study/calibrated_properties.json), each result printed beside the study's value with the
# wall time it took. A benchmark, not a test: at full size the box holds about 730 clumps and the
# cylinder about 2,800, so a run takes from minutes to hours on two cores.
# The tunnels are printed by their free fraction (full from 0.9, zero below 0.1) beside the
# study's words.
# Each row is printed as its experiment ends. With OUT=DIR in the environment each experiment's
# curves, snapshots and JSON are kept in DIR/NAME (a long run is not lost with the scratch folder).
# With ONLY="NAME ..." only those experiments run (fill, repose, wall-friction, compression,
# hopper, tunnel).
# Usage: bench/bench_experiments.sh [LIBRARY.json] [--particles N]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "${1:-}"
shift || true
out="$work"  # removed on exit; OUT is kept
if [ -n "${OUT:-}" ]; then mkdir -p "$OUT" && out="$(cd "$OUT" && pwd)"; fi
printf "%-14s %-28s %12s %12s %10s\n" experiment result rockclump study "wall s"
row() {  # experiment key study_value
  local j="$out/$1.json"
  local e=${1%%_*}
  if [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $e "* ]]; then return; fi
  [ -s "$j" ] || { printf "%-14s %-28s %12s %12s\n" "$1" "$2" failed "$3"; return; }
  python3 -c "import json,sys; d=json.load(open('$j')); print('%-14s %-28s %12.4g %12s %10.1f' % ('$1', '$2', d['$2'], '$3', d['wall_seconds']))"
}
extra=("$@")
run() {  # name experiment [--set ...]: its JSON into $out/NAME.json, its files into $out/NAME/
  local name=$1
  shift
  if [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $1 "* ]]; then return; fi
  "$exe" experiment "$@" --library "$lib" --props "$props" --json "${extra[@]}" \
    -o "$out/$name" >"$out/$name.json" || echo "$name failed (above)" >&2
}
run fill fill
row fill bulk_density_kg_m3 1311
row fill porosity 0.468
run repose repose
row repose angle_deg 35.6
run wall-friction wall-friction
row wall-friction friction_coefficient 0.85
run compression compression
row compression bulk_stiffness_full_size_N_m 1.56e6
run hopper hopper
row hopper discharge_rate_0.40_m_kg_s "(Fig. 11)"
row hopper residual_mass_0.15_m_kg "(build-up)"
# The tunnels (sec. 5.1): horizontal tubes withdrawn from full-size beds, one bed each (the
# study made five; bench/bench_tunnels.sh repeats them over seeds).
declare -A said=([real]="(mostly zero)" [layered]="(all full)" [scaled]="(partial/zero)")
declare -A fell=([real]="(some)" [layered]="(small ones)" [scaled]="(some)")
for t in real:15 layered:15 scaled:30; do
  bed=${t%%:*} d=${t##*:}
  run "tunnel_${bed}_$d" tunnel --set bed="$bed" --set diameter_mm="$d"
  row "tunnel_${bed}_$d" free_fraction "${said[$bed]}"
  row "tunnel_${bed}_$d" collapsed_clumps "${fell[$bed]}"
done
