#!/usr/bin/env bash
# Assembles README.md from the fragments in docs/readme/ (in name order).
set -euo pipefail
cd "$(dirname "$0")/.."
{
  for f in docs/readme/*.md; do cat "$f"; echo; done
} > README.md
echo "README.md assembled from $(ls docs/readme/*.md | wc -l) fragments"
