#!/usr/bin/env bash
# Installs every Debian 12 package that reconplan needs to build and test (the find_package list in
# cmake/ReconplanDependencies.cmake and core/reconplan/proxy). Idempotent: when everything is
# already installed it does nothing at all (no apt-get update). Uses sudo only when not root.
# The CUDA toolkit is optional (the cuda backend builds where nvcc is found) and never installed.
set -euo pipefail

packages=(
  cmake make g++ pkg-config        # toolchain
  libeigen3-dev                    # Eigen3: geometry
  libyaml-cpp-dev                  # yaml-cpp: configs
  libboost-dev                     # Boost.DLL (header-only): plugin loading
  libtbb-dev                       # TBB: parallel loops
  libcli11-dev                     # CLI11: command line
  libspdlog-dev                    # spdlog: logging
  nlohmann-json3-dev               # nlohmann_json: summary.json, statistics
  libembree-dev                    # embree 3: the cpu backend's ray casting
  libnlopt-cxx-dev                 # NLopt: optimizer plugins
  libompl-dev                      # OMPL: collision-free tour legs and trajectories
  # OMPL's CMake config links these Boost libraries by their unversioned .so, which libompl-dev
  # does not pull in under --no-install-recommends (a fresh machine fails at link time without).
  libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
  libcgal-dev                      # CGAL: proxy geometry
  libgdal-dev libgeographiclib-dev # GDAL, GeographicLib: rasters and geodetic mission export
  libproj-dev proj-data            # PROJ and its grids (EGM96 geoid): georeferenced missions
  proj-bin gdal-bin python3-pyproj python3-gdal  # the independent georeference checks of tests/mission
  libgtest-dev libgmock-dev        # GoogleTest: the test suite
  libjs-three                      # three.js, compiled into report.html (the plan report's 3D view)
  chromium python3                 # the bad-input catalogue (tests/catalogue); the report's browser test (tests/report)
  clang-format                     # scripts/check-format.sh (clang-format 14)
)
# For scripts/fuzz.sh (the libFuzzer targets; scripts/test.sh runs them briefly): `--fuzz` adds them.
if [ "${1:-}" = "--fuzz" ]; then packages+=(clang libclang-rt-14-dev); fi

is_installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"
}

missing=()
for package in "${packages[@]}"; do
  is_installed "$package" || missing+=("$package")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
  echo "install-deps: apt-get not found; this script targets Debian 12. Install these packages: ${missing[*]}" >&2
  exit 1
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "install-deps: not root and sudo is not installed; run as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  sudo_cmd=(sudo)
fi

echo "install-deps: installing ${missing[*]}"
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"

# Verify: a package that apt did not install (e.g. a name missing from the configured sources)
# must fail here, not later as a confusing CMake error.
still_missing=()
for package in "${missing[@]}"; do
  is_installed "$package" || still_missing+=("$package")
done
if [ ${#still_missing[@]} -ne 0 ]; then
  echo "install-deps: still missing after apt-get install: ${still_missing[*]}" >&2
  exit 1
fi
echo "install-deps: done"
