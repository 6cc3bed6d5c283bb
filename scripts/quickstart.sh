#!/usr/bin/env bash
# Installs the Debian 12 dependencies, builds reconplan and plans the built-in default scene
# (configs/default.yaml). The plan's outputs are printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/bin/reconplan plan -c configs/default.yaml
