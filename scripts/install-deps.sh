#!/usr/bin/env bash
# Installs the Debian packages puppetry needs that are missing, and says which.
# Usage: scripts/install-deps.sh [build|test|demo|bench|fuzz]   (default: build)
set -euo pipefail
what="${1:-build}"
pkgs=(cmake make g++ pkg-config libeigen3-dev libflann-dev liblz4-dev nlohmann-json3-dev catch2 libbenchmark-dev)
case "$what" in
  test) pkgs+=(chromium clang libclang-rt-14-dev libopenni2-dev python3) ;;
  demo|bench) pkgs+=(python3) ;;
  fuzz) pkgs+=(clang libclang-rt-14-dev) ;;
esac
# glTF / VRM animation export (docs/gltf.md) wherever the puppet is built; the Khronos validator
# runs on node (its npm package is installed into the build folder by the test). npm only when
# missing: a NodeSource node already brings its own.
case "$what" in build|test|demo|bench) pkgs+=(libtinygltf-dev) ;; esac
if [ "$what" = test ]; then
  pkgs+=(nodejs)
  command -v npm >/dev/null 2>&1 || pkgs+=(npm)
fi
missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "puppetry: all Debian packages for '$what' are installed"
  exit 0
fi
echo "puppetry: installing missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
