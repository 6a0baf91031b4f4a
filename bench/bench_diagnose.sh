#!/usr/bin/env bash
# The hidden-effect diagnosis at a larger size than the tests (tests/dem/test_calibration.cpp):
# for each hidden change the virtual lab measures a truth (the baseline model plus that change),
# diagnose names a cause without being told, and the line says whether it found the change.
# Then the study's own data. A benchmark, not a test: at 150 clumps a diagnosis takes about an
# hour on two cores.
# Usage: bench/bench_diagnose.sh [--particles N] [--seeds K]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="$here/build/tools/rockclump"
[ -x "$exe" ] || { echo "build first: tools/bootstrap build"; exit 2; }
particles=150
seeds=3
while [ $# -gt 0 ]; do
  case "$1" in
    --particles) particles="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    *) echo "unknown option $1"; exit 2 ;;
  esac
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
lib="$work/library.json"
"$exe" library build "$here/scans/default" -n 10 -o "$lib" >/dev/null
truth() {  # name mass_model normal_json rolling_json
  cat >"$work/$1.json" <<JSON
{"particle_density_kg_m3": 2610, "mass_model": "$2", "spheres_per_clump": 10,
 "contact": {$3, "friction": 0.7, "damping_ratio": 0.05, "rolling": $4},
 "wall": {"friction": 0.6}}
JSON
}
truth none uncorrected '"normal": "linear", "kn_N_m": 1e6, "ks_N_m": 1e6' '{"model": "none"}'
truth overlap_mass mesh '"normal": "linear", "kn_N_m": 1e6, "ks_N_m": 1e6' '{"model": "none"}'
truth hertz_mindlin uncorrected '"normal": "hertz_mindlin", "youngs_modulus_Pa": 6e9, "poisson_ratio": 0.25' '{"model": "none"}'
truth rolling_resistance uncorrected '"normal": "linear", "kn_N_m": 1e6, "ks_N_m": 1e6' '{"model": "epsd2", "coefficient": 0.45}'
printf "%-20s %-20s %10s %8s\n" hidden found "gain" "wall s"
for h in none overlap_mass hertz_mindlin rolling_resistance; do
  start=$(date +%s)
  "$exe" measure --library "$lib" --props "$work/$h.json" --particles "$particles" --seeds "$seeds" \
    -o "$work/$h.measured.json" >/dev/null 2>&1
  "$exe" diagnose --measured "$work/$h.measured.json" --library "$lib" --json >"$work/$h.out" 2>/dev/null ||
    { echo "$h: diagnose failed"; continue; }
  python3 -c "import json; d=json.load(open('$work/$h.out')); print('%-20s %-20s %10.1f %8d' % ('$h', d['cause'], d['gain']['score'], $(date +%s) - $start))"
done
echo "the study's data (scans/study/measured.json) at $particles clumps:"
"$exe" diagnose --measured "$here/scans/study/measured.json" --library "$lib" --particles "$particles"
