#!/usr/bin/env bash
# Installs the Debian 12 packages ocelot needs (idempotent; run as root).
set -euo pipefail
packages=(
  build-essential cmake pkg-config git clang-format
  libeigen3-dev libyaml-cpp-dev libboost-dev
  coinor-libipopt-dev libnlopt-dev libnlopt-cxx-dev libsundials-dev
  liburdfdom-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev nlohmann-json3-dev
  libtbb-dev
  gnuplot-nox
  chromium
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

# Node.js and npm (the machine's own if it has them): the viewer's npm packages, three.js for
# `ocelot view` and playwright-core + pngjs for its browser test, pinned by viewer/package-lock.json.
if ! command -v npm > /dev/null 2>&1; then
  echo "installing: nodejs npm"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends nodejs npm
fi
viewer="$(cd "$(dirname "$0")/.." && pwd)/viewer"
stamp="$viewer/node_modules/.ocelot-package-lock.json"
if ! cmp -s "$viewer/package-lock.json" "$stamp"; then
  echo "installing the viewer's npm packages (npm ci in $viewer)"
  (cd "$viewer" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
  cp "$viewer/package-lock.json" "$stamp"
fi
