#!/usr/bin/env bash
# Installs the Debian 12 dependencies, builds reconplan with its tests and runs the whole suite.
# Tests that need a GPU skip with a message where there is none.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/check-format.sh  # listed files and files new since main (docs/conventions.md)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRECONPLAN_BUILD_TESTS=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
