#!/usr/bin/env bash
# Compile-time measurement (issue 13 item 4; a script, not a test). Times, with the build's own
# compiler and Release flags (-O3 -DNDEBUG -std=c++17):
#   (a) a TU that only drives a character (tests/package/common/drive_character.cpp: the engine's
#       tick over the Character facade, <puppetry/character.hpp>; or the TU given as $2) compiled
#       as a program linking puppetry::compiled sees it: PUPPETRY_COMPILED defined, so the facade
#       header only declares (detail/header_only.hpp) — target <= 3 s;
#       and the same TU header-only (without the compiled unit: the facade defined inline);
#   (b) the compiled units themselves, each TU of src/compiled/ (puppetry::compiled, the runtime:
#       the facade, the default recognisers, the controller core, the model reader) and of
#       src/offline/ (puppetry::offline, the offline builders), their CPU sums; and
#   (c) each unit built as a build does, its TUs $(nproc) at a time: wall time — the runtime
#       unit's target <= 15 s; then both units together.
# Prints wall and CPU (user+sys) seconds and the load average before and after: on a shared
# machine the CPU time is the comparable figure. Usage: scripts/compile-times.sh [build-dir] [tu.cpp]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${1:-$ROOT/build}"
TU="${2:-$ROOT/tests/package/common/drive_character.cpp}"
CXX="${CXX:-c++}"
FLAGS=(-std=c++17 -O3 -DNDEBUG -I"$ROOT/include" -I"$ROOT/examples" -isystem /usr/include/eigen3)
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT

measure() {  # label, then the compiler arguments
  local label="$1"; shift
  local t0 t1 c
  t0=$(date +%s.%N)
  /usr/bin/time -f "%U %S %M" -o "$OUT/time" "$CXX" "${FLAGS[@]}" "$@"
  t1=$(date +%s.%N)
  read -r u s m < "$OUT/time"
  c=$(echo "$u + $s" | bc)
  printf '%-58s wall %6.1f s  cpu %6.1f s  max RSS %5d MB\n' "$label" "$(echo "$t1 - $t0" | bc)" "$c" "$((m / 1024))"
  LAST_CPU=$c
}

echo "compiler: $("$CXX" --version | head -1); $(nproc) cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
measure "(a) drive a character, linking puppetry::compiled" -DPUPPETRY_COMPILED=1 -c "$TU" -o "$OUT/a.o"
measure "    same TU without the compiled unit" -c "$TU" -o "$OUT/a0.o"
for unit in compiled offline; do
  total=0
  for src in "$ROOT"/src/$unit/*.cpp; do
    measure "(b) $unit unit: src/$unit/$(basename "$src")" -c "$src" -o "$OUT/$unit.$(basename "$src").o"
    total=$(echo "$total + $LAST_CPU" | bc)
  done
  echo "(b) $unit unit, all src/$unit/*.cpp: cpu $total s"
done
parallel_build() {  # label, then the sources
  local label="$1"; shift
  local t0 t1
  t0=$(date +%s.%N)
  printf '%s\n' "$@" | xargs -P "$(nproc)" -I{} sh -c '"$0" "$@" -c {} -o "'"$OUT"'/p.$(basename {}).o"' "$CXX" "${FLAGS[@]}"
  t1=$(date +%s.%N)
  printf '(c) %-55s wall %6.1f s\n' "$label, $(nproc) TUs at a time" "$(echo "$t1 - $t0" | bc)"
}
parallel_build "compiled unit (src/compiled)" "$ROOT"/src/compiled/*.cpp
parallel_build "offline unit (src/offline)" "$ROOT"/src/offline/*.cpp
parallel_build "both units" "$ROOT"/src/compiled/*.cpp "$ROOT"/src/offline/*.cpp
echo "load average after:  $(cut -d' ' -f1-3 /proc/loadavg)"
