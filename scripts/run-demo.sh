#!/usr/bin/env bash
# The README's demo: plays the material the repository ships (data/demo/, made by
# puppetry-author) and writes a self-contained viewer page. Until puppetry-puppet (recogniser +
# controller) lands, puppetry-demo-preview drives the character from the ground-truth timeline.
# Usage: scripts/run-demo.sh [build-dir]   (needs no ../shared data)
set -euo pipefail
BUILD="${1:-build}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
PREVIEW="$BUILD/examples/viewer/puppetry-demo-preview"
if [ ! -x "$PREVIEW" ]; then
  echo "puppetry demo: $PREVIEW not built (cmake --build $BUILD --target puppetry-demo-preview)" >&2
  exit 1
fi
OUT="$BUILD/demo/index.html"
"$PREVIEW" --data "$ROOT/data/demo" --out "$OUT"
echo "puppetry demo: open file://$OUT in a browser (drag to orbit, wheel to zoom, click the timeline to scrub)"
