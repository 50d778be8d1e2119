#!/usr/bin/env bash
# Installs every Debian package springs needs to build, test, render and plot.
# Idempotent: when everything is already installed it only checks (no apt-get update).
# Works as root or through sudo.  Usage: tools/install-deps.sh [--minimal]
#   --minimal  only what the library, apps and tests need (compiler, CMake, Eigen, Catch2,
#              CLI11, toml++, nlohmann-json); no OSMesa, libpng, ffmpeg, matplotlib or clang.
set -euo pipefail

core=(build-essential cmake ninja-build pkg-config libeigen3-dev catch2 libcli11-dev
      libtomlplusplus-dev nlohmann-json3-dev)
extra=(libosmesa6-dev libpng-dev libdeflate-dev ffmpeg python3-matplotlib python3-numpy libboost-dev
       clang libclang-rt-14-dev)  # clang + its runtime: the libFuzzer targets (fuzz/) in CI

packages=("${core[@]}")
if [[ "${1:-}" != "--minimal" ]]; then
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
