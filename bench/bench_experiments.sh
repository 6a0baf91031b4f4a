#!/usr/bin/env bash
# The study's lab tests at full size with its final calibrated properties
# (scans/study/calibrated_properties.json), each result printed beside the study's value with the
# wall time it took. A benchmark, not a test: at full size the box holds about 730 clumps and the
# cylinder about 2,800, so a run takes from minutes to hours on two cores.
# The tunnels are printed by their free fraction (full from 0.9, zero below 0.1) beside the
# study's words.
# Usage: bench/bench_experiments.sh [LIBRARY.json] [--particles N]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "${1:-}"
shift || true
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
# The tunnels (sec. 5.1): horizontal tubes withdrawn from full-size beds, one bed each (the
# study made five; bench/bench_tunnels.sh repeats them over seeds).
for t in real:15 layered:15 scaled:30; do
  bed=${t%%:*} d=${t##*:}
  "$exe" experiment tunnel --set bed="$bed" --set diameter_mm="$d" --library "$lib" \
    --props "$props" --json "${extra[@]}" >"$work/tunnel_${bed}_$d.json" ||
    echo "tunnel $bed $d failed (above)" >&2
done
row tunnel_real_15 free_fraction "(mostly zero)"
row tunnel_layered_15 free_fraction "(all full)"
row tunnel_scaled_30 free_fraction "(partial/zero)"
row tunnel_real_15 collapsed_clumps "(some)"
row tunnel_layered_15 collapsed_clumps "(small ones)"
