#!/usr/bin/env bash
# Placeholder demo until puppetry-puppet lands: inspects the skeleton the repo ships.
set -euo pipefail
BUILD="${1:-build}"
echo "puppetry demo: (placeholder) nothing to run yet"
