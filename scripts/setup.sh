#!/usr/bin/env bash
# Installs the Debian 12 packages plantrec needs (only the missing ones) and builds it.
# Idempotent: a second run installs nothing and rebuilds only what changed.
#   scripts/setup.sh            install + configure + build (Release, -j2)
#   SKIP_BUILD=1 scripts/setup.sh   install only
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake
  libeigen3-dev        # Eigen 3.4
  libpcl-dev           # PCL 1.13 (pulls VTK, Boost, FLANN, qhull)
  libflann-dev         # FLANN 1.9, its kd-tree searched directly (capture/kd_tree_search.cpp)
  libvtk9-dev          # VTK 9.1, used directly for mesh decimation (fuse/mesh_decimation.cpp)
  libqhull-dev         # qhull 2020, PCL's convex hull (traits/: the plant's hull volume)
  libopencv-dev        # OpenCV 4.6 (image filters; its imgcodecs in the tests only)
  libpng-dev libjpeg-dev       # PNG and JPEG I/O, libpng 1.6 and libjpeg-turbo 2.1 (capture/image_codecs.hpp)
  libembree-dev        # Embree 3.13 (ray casting for sim/)
  libceres-dev         # Ceres 2.1 (pose graph in fuse/)
  libtinygltf-dev libstb-dev   # glTF 2.0 I/O (tinygltf needs stb_image headers)
  nlohmann-json3-dev   # JSON
  libcli11-dev         # command line
  libgtest-dev libgmock-dev    # tests
  snakemake            # Snakemake 7.21: the batch workflow (workflow/Snakefile) and its tests
  slurm-wlm munge      # Slurm 22.05 (slurmctld, slurmd, sbatch): the workflow's cluster test starts a local one
  chromium python3     # the report's test opens report.html in headless chromium (tests/report/); tests/layout/ checks includes
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "[setup] all Debian packages present"
fi

if [ "${SKIP_BUILD:-0}" = "1" ]; then exit 0; fi
BUILD_DIR="${BUILD_DIR:-build}"
JOBS="${JOBS:-2}"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j"$JOBS"
