#!/usr/bin/env bash
# The study's lab tests at full size with its final calibrated properties
# (scans/study/calibrated_properties.json), each result printed beside the study's value with the
# wall time it took. A benchmark, not a test: at full size the box holds about 730 clumps and the
# cylinder about 2,800, so a run takes from minutes to hours on two cores.
# Usage: bench/bench_experiments.sh [LIBRARY.json] [--particles N]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="$here/build/tools/rockclump"
[ -x "$exe" ] || { echo "build first: tools/bootstrap build"; exit 2; }
lib="${1:-}"
shift || true
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if [ -z "$lib" ]; then
  lib="$work/library.json"
  "$exe" library build "$here/scans/default" -n 10 -o "$lib" >/dev/null
fi
props="$here/scans/study/calibrated_properties.json"
printf "%-14s %-28s %12s %12s %10s\n" experiment result rockclump study "wall s"
row() {  # experiment key study_value
  local j="$work/$1.json"
  [ -s "$j" ] || { printf "%-14s %-28s %12s %12s\n" "$1" "$2" failed "$3"; return; }
  python3 -c "import json,sys; d=json.load(open('$j')); print('%-14s %-28s %12.4g %12s %10.0f' % ('$1', '$2', d['$2'], '$3', d['wall_seconds']))"
}
extra=("$@")
for e in fill repose compression wall-friction hopper; do
  "$exe" experiment "$e" --library "$lib" --props "$props" --json "${extra[@]}" >"$work/$e.json" ||
    echo "$e failed (above)" >&2
done
row fill bulk_density_kg_m3 1311
row fill porosity 0.468
row repose angle_deg 35.6
row compression bulk_stiffness_full_size_N_m 1.56e6
row wall-friction friction_coefficient 0.85
row hopper discharge_rate_0.40_m_kg_s "(Fig. 11)"
row hopper residual_mass_0.15_m_kg "(build-up)"
