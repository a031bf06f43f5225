#!/usr/bin/env bash
# Installs what is missing, then configures and builds the bench in build/ (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# ccache (when installed) shares objects between checkouts: paths below the checkout hash as relative.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
