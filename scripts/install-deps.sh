#!/usr/bin/env bash
# Installs rfcorr's build, test and benchmark dependencies from Debian 12's packages (with --cluster also
# Slurm's). Idempotent: packages already present are left alone, and nothing is fetched when everything is
# installed.
set -euo pipefail
packages=(
  build-essential cmake pkg-config xz-utils
  libeigen3-dev libspectra-dev libcgal-dev libboost-dev libgmp-dev libmpfr-dev
  libhdf5-dev nlohmann-json3-dev catch2 libmatio-dev
  libsuitesparse-dev libomp-dev libnanoflann-dev
  gnuplot-nox
  clang libclang-rt-14-dev  # libFuzzer and sanitizers: the fuzz targets ctest runs (fuzz/run-ci.sh)
  python3 python3-numpy python3-scipy python3-sklearn python3-h5py libopenblas0-pthread hyperfine
  snakemake time
  pybind11-dev python3-pybind11 python3-dev python3-pytest chromium
  python3-pip python3-venv python3-matplotlib  # pip install . (offline, in a venv) and rfcorr.plot_curves
)
# --cluster: also Slurm and munge, for bench/cluster/slurm_local.sh (a one-node Slurm on this machine).
[ "${1:-}" = "--cluster" ] && packages+=(slurm-wlm munge)
# npm fetches three.js for the viewer page (rfcorr-colorize --html); Debian's npm only where none is installed.
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present" >&2
else
  echo "install-deps: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# three.js, pinned, from the npm registry into the git-ignored .deps/npm; CMake copies its CommonJS build into
# the build folder and rfcorr-colorize --html inlines it into every page.
three_version=0.170.0
deps="$(cd "$(dirname "$0")/.." && pwd)/.deps/npm"
installed=$(sed -n 's/^  "version": "\(.*\)",$/\1/p' "$deps/node_modules/three/package.json" 2>/dev/null || true)
if [ "$installed" = "$three_version" ]; then
  echo "install-deps: three.js $three_version present" >&2
else
  echo "install-deps: fetching three.js $three_version (npm)" >&2
  mkdir -p "$deps"
  # Without the registry the rest still builds and tests: the viewer page is then unavailable (and its test
  # reports RFCORR-SKIP), so a failure here is a warning.
  npm install --prefix "$deps" --no-audit --no-fund --no-save --loglevel=error "three@$three_version" >&2 ||
    echo "install-deps: warning: could not fetch three.js: rfcorr-colorize --html will be unavailable" >&2
fi
