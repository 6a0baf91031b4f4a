#!/usr/bin/env bash
# The soak benchmark (bench/soak.cpp): a rotating drum of clumps run for SOAK_CPU_S seconds of
# CPU on one thread (default one hour), printing memory and energy as it goes and judging at the
# end that memory stayed flat and energy bounded (exit 1 otherwise).
#   bench/soak.sh [LIBRARY.json]      env: SOAK_CPU_S (3600), CLUMPS (70), REPORT_S (120)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
soak="$here/build/bench/soak"
[ -x "$soak" ] || { echo "build first: tools/bootstrap build"; exit 2; }
cd "$work"
"$soak" "$lib" "${SOAK_CPU_S:-3600}" "${CLUMPS:-70}" "${REPORT_S:-120}"
