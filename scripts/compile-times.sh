#!/usr/bin/env bash
# Compile-time measurement (issue 13 item 4; a script, not a test). Times, with the build's own
# compiler and Release flags (-O3 -DNDEBUG -std=c++17):
#   (a) a TU that only drives a character (tests/package/common/drive_character.cpp: the engine's
#       tick over the Character facade, <puppetry/character.hpp>; or the TU given as $2) compiled
#       as a program linking puppetry::compiled sees it: PUPPETRY_COMPILED defined, so the facade
#       header only declares (detail/header_only.hpp) — target <= 3 s;
#       and the same TU header-only (without the compiled unit: the facade defined inline);
#   (b) the compiled unit itself: each src/*.cpp of puppetry::compiled (one TU per definitions
#       block, detail/header_only.hpp) — target <= 15 s each; their CPU sum; and
#   (c) the whole unit built as a build does, its TUs $(nproc) at a time: wall time.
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
total=0
for src in "$ROOT"/src/*.cpp; do
  measure "(b) compiled unit: src/$(basename "$src")" -c "$src" -o "$OUT/$(basename "$src").o"
  total=$(echo "$total + $LAST_CPU" | bc)
done
echo "(b) compiled unit, all src/*.cpp: cpu $total s"
t0=$(date +%s.%N)
ls "$ROOT"/src/*.cpp | xargs -P "$(nproc)" -I{} sh -c '"$0" "$@" -c {} -o "'"$OUT"'/$(basename {}).p.o"' "$CXX" "${FLAGS[@]}"
t1=$(date +%s.%N)
printf '(c) compiled unit, src/*.cpp %d at a time: wall %.1f s\n' "$(nproc)" "$(echo "$t1 - $t0" | bc)"
echo "load average after:  $(cut -d' ' -f1-3 /proc/loadavg)"
