# Sourced by the bench scripts with the library argument (may be empty): sets `here` (the
# project), `exe` (the CLI, which must be built; EXE=PATH in the environment runs another copy,
# so that a long benchmark survives a rebuild), `work` (a scratch folder removed on exit),
# `lib` (the given library, or one built from the default rocks at 10 spheres) and `props`
# (the study's final calibrated properties).
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${EXE:-$here/build/tools/rockclump}"
[ -x "$exe" ] || { echo "build first: tools/bootstrap build"; exit 2; }
lib="${1:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if [ -z "$lib" ]; then
  lib="$work/library.json"
  "$exe" library build "$here/scans/default" -n 10 -o "$lib" >/dev/null
fi
props="$here/scans/study/calibrated_properties.json"
