#!/usr/bin/env bash
# Installs the Debian 12 packages hexembed needs to build, test and check meshes, when missing.
# Idempotent: does nothing (and needs no root) when everything is present.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-ocaf-dev libocct-visualization-dev libocct-data-exchange-dev
  libembree-dev libexodusii-dev libeigen3-dev liblbfgspp-dev libtbb-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # the Python module (python/): pybind11 and Python's headers; numpy at run time
  pybind11-dev python3-pybind11 python3-dev python3-numpy
  # the HTML report inlines three.js and Chart.js from these (read when a report is written)
  libjs-three libjs-chart.js
  # the sanitizer tier and the fuzzing campaigns (scripts/test-sanitizers.sh, scripts/fuzz.sh)
  clang-14 libclang-rt-14-dev
  # test oracles (never linked): gmsh's Python module, numpy, scipy, netCDF4, meshio
  gmsh python3-gmsh python3-scipy python3-netcdf4 python3-meshio
  # real clients in the suite: CalculiX solves the INP decks, ParaView reads .exo/.vtu, Chromium opens the report
  calculix-ccx python3-paraview chromium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "hexembed: installing ${#missing[@]} missing Debian packages: ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "hexembed: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
