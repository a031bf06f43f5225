#!/usr/bin/env bash
# Installs every Debian package the bench needs. Idempotent and non-interactive:
# packages already present are left alone, so a second run costs one dpkg query.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev                       # tracker/grid, tracker/reconstruction
  googletest libgtest-dev libgmock-dev libbenchmark-dev   # tests and benchmarks
  libyaml-cpp-dev                     # scenario.yaml
  libpagmo-dev libboost-serialization-dev libtbb-dev   # pgt tune's search (pagmo2 2.18: CMA-ES, NSGA-II; pagmo needs Boost.Serialization and TBB)
  zlib1g-dev                          # the sensor cache's frames (evaluation/sensor_cache/sensor_cache.cpp)
  libssl-dev                          # SHA-256 of the sensor cache keys (libcrypto)
  nlohmann-json3-dev                  # every JSON read and write
  libexpat1-dev                       # the scenery's height attributes (sim/scenery.cpp)
  ccache                              # optional: faster rebuilds (CMake uses it when present)
  sumo sumo-tools                     # libsumo, netconvert, SUMO_HOME data
  libosmesa6-dev libgl-dev            # render/ (OSMesa, GL 4.5 on llvmpipe)
  libopencv-dev                       # tracker/stereo (SGBM), images; the only package with OpenCVConfig.cmake
  gnuplot-nox ffmpeg                  # report plots and the panel video
  python3                             # scripts/robustness_table.py, scripts/track_sweep_summary.py (and its test)
  slurm-wlm munge                     # pgt sweep on a Slurm job array (tests/evaluation/slurm_sweep_test.sh)
  clang libclang-rt-14-dev            # scripts/sanitize.sh, scripts/fuzz.sh: ASan + UBSan and libFuzzer builds
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[[ $(id -u) -eq 0 ]] || SUDO="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
