#!/usr/bin/env bash
# The DEM speed benchmark: our solver and LIGGGHTS (Debian package `liggghts`) side by side on the
# anchor scenarios of ../shared/anchors/dem, on the same cores in one run, for 1 and 2 threads
# (LIGGGHTS: 1 and 2 MPI ranks; its multisphere clumps run serially only).
# Usage: [REPEATS=K] bench/dem_vs_liggghts.sh [STEP_FRACTION]
#   (1 = the anchors' step counts; default 0.1). The machine's speed moves by tens of per cent
#   within minutes, so each row runs the two engines K times in turn (default 3: ours, theirs,
#   ours, ...) and prints the median of each, the ratio of the medians and the range of the K
#   paired ratios; per scenario, what the second core gave each engine; and, before and after,
#   how two independent one-thread runs side by side fare against one alone (on this kind of
#   machine the two cores slow each other by up to half in some minutes, and every two-thread
#   figure with them) and how long a cache line takes between the two cores and back
#   (core_round_trip: about 100 ns in some minutes, 300 to 400 in others; our threads share
#   memory, LIGGGHTS's ranks do not).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
anchors="$here/../shared/anchors/dem"
ours="$here/build/bench/bench_dem"
trip="$here/build/bench/core_round_trip"
frac="${1:-0.1}"
repeats="${REPEATS:-3}"
[[ "$repeats" =~ ^[1-9][0-9]*$ ]] || { echo "error: REPEATS=$repeats: not a whole number (e.g. REPEATS=3)"; exit 2; }
[ -x "$ours" ] && [ -x "$trip" ] || { echo "build first: tools/bootstrap build"; exit 2; }
for p in liggghts openmpi-bin; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
    echo "installing $p"; apt-get install -y -q "$p" >/dev/null; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$anchors/liggghts" "$anchors/init" "$work/"

liggghts_rate() {  # deck steps ranks -> sphere-steps/s from the timed loop of the last run
  local deck=$1 steps=$2 ranks=$3 log="$work/log.$1.$3"
  (cd "$work/liggghts" && if [ "$ranks" = 1 ]; then
      liggghts -in "$deck" -var nsteps "$steps" -var init ../init -log "$log" >/dev/null
    else
      mpirun --allow-run-as-root --oversubscribe -np "$ranks" liggghts -in "$deck" -var nsteps "$steps" \
        -var init ../init -var px "$ranks" -log "$log" >/dev/null
    fi)
  # "Loop time of T on P procs for S steps with A atoms": the last one is the timed run.
  awk '/^Loop time of/ {t=$4; s=$9; a=$12} END {if (t > 0) printf "%.3g", a * s / t}' "$log"
}

side_by_side() {  # the dense bed's first 500 steps: two one-thread runs at once, against one alone
  local alone both
  alone=$("$ours" dense 500 1 | sed -E 's/.* ([0-9.e+]+) sphere-steps\/s.*/\1/')
  both=$( ("$ours" dense 500 1 & "$ours" dense 500 1; wait) | sed -E 's/.* ([0-9.e+]+) sphere-steps\/s.*/\1/' | awk '{s += $1} END {printf "%.3g", s / NR}')
  awk -v a="$alone" -v b="$both" 'BEGIN {printf "two one-thread runs side by side: each at %.2f of one alone'"'"'s speed\n", b / a}'
  echo "a cache line from one core to the other and back: $("$trip") ns"
}
median() { tr ' ' '\n' | grep . | sort -g | awk '{v[NR] = $1} END {if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
side_by_side
printf "%-8s %-7s %14s %14s %8s %14s\n" scenario threads rockclump liggghts ratio "paired ratios"
for sc in spheres:in.spheres:20000 dense:in.dense:5000 clumps:in.clumps:20000; do
  IFS=: read -r name deck full <<<"$sc"
  steps=$(awk -v f="$frac" -v n="$full" 'BEGIN {s = int(f * n); if (s < 100) s = 100; print s}')
  declare -A om=() lm=()
  for t in 1 2; do
    os="" ls="" rs=""
    for ((k = 0; k < repeats; ++k)); do
      o=$("$ours" "$name" "$steps" "$t" | sed -E 's/.* ([0-9.e+]+) sphere-steps\/s.*/\1/')
      os="$os $o"
      if [ "$name" = clumps ] && [ "$t" = 2 ]; then
        continue  # LIGGGHTS-PUBLIC multisphere is serial only
      fi
      l=$(liggghts_rate "$deck" "$steps" "$t")
      ls="$ls $l"
      rs="$rs $(awk -v a="$o" -v b="$l" 'BEGIN {if (b + 0 > 0) printf "%.3f", a / b}')"
    done
    o=$(echo "$os" | median)
    om[$t]=$o
    if [ -z "$ls" ]; then
      printf "%-8s %-7s %14.3g %14s %8s %14s\n" "$name" "$t" "$o" n/a - -
      continue
    fi
    l=$(echo "$ls" | median)
    lm[$t]=$l
    ratio=$(awk -v a="$o" -v b="$l" 'BEGIN {if (b + 0 > 0) printf "%.2f", a / b; else print "-"}')
    range=$(echo "$rs" | tr ' ' '\n' | grep . | sort -g | awk 'NR == 1 {lo = $1} {hi = $1} END {printf "%.2f to %.2f", lo, hi}')
    printf "%-8s %-7s %14.3g %14.3g %8s %14s\n" "$name" "$t" "$o" "$l" "$ratio" "$range"
  done
  awk -v o1="${om[1]}" -v o2="${om[2]}" -v l1="${lm[1]:-}" -v l2="${lm[2]:-}" -v trip="$("$trip")" 'BEGIN {
    printf "  the second core: rockclump x%.2f", o2 / o1
    if (l1 + 0 > 0 && l2 + 0 > 0) printf ", liggghts x%.2f", l2 / l1
    printf " (a cache line between the cores and back: %s ns)\n", trip }'
  unset om lm
done
side_by_side
echo "(sphere-steps per second, the median of $repeats runs each; ratio > 1: rockclump is faster)"
