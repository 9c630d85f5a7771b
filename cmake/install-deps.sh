#!/usr/bin/env bash
# Installs the Debian 12 packages facade needs to build, test and benchmark, only those not yet installed.
# Runs as root (or through sudo when it is there). Nothing is downloaded other than Debian packages.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libpcl-dev libopencv-dev libeigen3-dev libflann-dev libpng-dev zlib1g-dev
  libboost-program-options-dev libboost-graph-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  clang
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
echo "install-deps: installing ${missing[*]}" >&2
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
