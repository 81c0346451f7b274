#!/usr/bin/env bash
# Installs the Debian 12 packages anode-dem builds against. Idempotent and
# non-interactive: packages already present are skipped, so reruns are cheap.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libdeal.ii-dev          # deal.II 9.4 with Trilinos, p4est, MPI, HDF5, CGAL, Assimp
  libeigen3-dev           # dem/ linear algebra (header only)
  libhdf5-dev             # snapshots and restarts
  libvtk9-dev             # VTK XML reader used by the tests
  libgtest-dev libgmock-dev googletest
  libceres-dev            # least squares (rheology fits, close-the-loop)
  libcgal-dev libassimp-dev  # dem_geometry: grain meshes (Assimp I/O), clump fitting (CGAL)
  openmpi-bin libopenmpi-dev
  python3                 # plotting helpers fall back to gnuplot-free PNG writer
  python3-matplotlib      # PNG plots of `anode study` (scripts/plot_study.py) and `anode loop`
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
