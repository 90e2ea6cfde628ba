#!/usr/bin/env bash
# Install the Debian (bookworm) packages that algvor needs to build, test and run its
# experiments. Idempotent: when everything is installed already it exits without apt.
set -euo pipefail

export DEBIAN_FRONTEND=noninteractive

packages=(
    build-essential
    cmake
    git
    ca-certificates
    libgmp-dev
    libmpfr-dev
    libflint-dev
    libflint-arb-dev
    libboost-dev
    nlohmann-json3-dev
    catch2
    libbenchmark-dev
    libcgal-dev
    libjemalloc-dev
    librsvg2-bin
    python3-matplotlib
)

missing=()
for pkg in "${packages[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
    if [[ "$status" != "install ok installed" ]]; then
        missing+=("$pkg")
    fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
    echo "install-deps: all ${#packages[@]} packages are installed already"
    exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
    as_root=()
elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo --preserve-env=DEBIAN_FRONTEND)
else
    echo "install-deps: missing ${missing[*]}; need root or sudo to install them" >&2
    exit 1
fi

echo "install-deps: installing ${missing[*]}"
"${as_root[@]}" apt-get update
"${as_root[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
