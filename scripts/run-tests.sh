#!/usr/bin/env bash
# Runs the whole suite in build dir $1; the output ends with ctest's summary line.
set -euo pipefail
BUILD="${1:-build}"
cd "$BUILD"
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)"
