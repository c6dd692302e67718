#!/usr/bin/env bash
# The README's demo: puppetry-puppet plays the scripted performer the repository ships
# (data/demo/performer.jsonl, made by puppetry-author) through the recogniser and the Controller
# and writes build/demo/{index.html,timeline.json,character.bvh,summary.json}.
# Database: the real CMU clips when they are present ($PUPPETRY_DATA/cmu/INDEX.tsv, default
# ../shared/data/cmu) and no database was given; otherwise the shipped data/demo/INDEX.tsv. The
# performer's teach take (data/demo/mimicry.jsonl, in-place mimicry) is added to the training set
# either way.
# Usage: scripts/run-demo.sh [build-dir] [--database INDEX.tsv]   (needs no ../shared data)
set -euo pipefail
BUILD="${1:-build}"
shift || true
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
PUPPET="$BUILD/examples/puppet/puppetry-puppet"
if [ ! -x "$PUPPET" ]; then
  echo "puppetry demo: $PUPPET not built (cmake --build $BUILD --target puppetry-puppet)" >&2
  exit 1
fi
DATABASE=""
if [ "${1:-}" = "--database" ] && [ -n "${2:-}" ]; then DATABASE="$2"; fi
if [ -z "$DATABASE" ]; then
  DATA="${PUPPETRY_DATA:-$ROOT/../shared/data}"
  if [ -f "$DATA/cmu/INDEX.tsv" ]; then DATABASE="$DATA/cmu/INDEX.tsv"; else DATABASE="$ROOT/data/demo/INDEX.tsv"; fi
fi
OUT="$BUILD/demo"
echo "puppetry demo: database $DATABASE"
"$PUPPET" --recording "$ROOT/data/demo/performer.jsonl" --database "$DATABASE" \
  --mimicry "$ROOT/data/demo/mimicry.jsonl" --out "$OUT"
echo "puppetry demo: open file://$OUT/index.html in a browser (drag to orbit, wheel to zoom, click the timeline to scrub)"
