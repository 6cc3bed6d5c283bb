#!/usr/bin/env bash
# Installs the Debian 12 dependencies, builds reconplan and plans the built-in default scene
# (configs/default.yaml). The plan's outputs are printed at the end, last the path of its
# report.html (open it in a browser).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# The test suite is scripts/test.sh's job: not building it here saves a newcomer minutes.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRECONPLAN_BUILD_TESTS=OFF
cmake --build build -j"$(nproc)"
./build/bin/reconplan plan -c configs/default.yaml
