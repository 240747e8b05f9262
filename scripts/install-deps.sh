#!/usr/bin/env bash
# Installs the Debian 12 packages ocelot needs (idempotent; run as root).
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libyaml-cpp-dev libboost-dev
  coinor-libipopt-dev libnlopt-dev libnlopt-cxx-dev libsundials-dev
  liburdfdom-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  gnuplot-nox
  libopenblas0-serial
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
