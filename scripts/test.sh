#!/usr/bin/env bash
# Installs the Debian 12 dependencies, builds reconplan with its tests and runs the whole suite.
# Tests that need a GPU skip with a message where there is none.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/check-format.sh  # listed files and files new since main (docs/conventions.md)
python3 scripts/check-dependencies.py  # the module order of docs/architecture.md
# RECONPLAN_WERROR: a compiler warning in core/ fails the run (docs/conventions.md, "Warnings").
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRECONPLAN_BUILD_TESTS=ON -DRECONPLAN_WERROR=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600

# The short sanitizer stage (docs/reliability.md, "Sanitizers"): the core library with the tests
# of its readers (meshes, point clouds, LAS, view files, text files) and of the config parser and
# its limits, under AddressSanitizer + UndefinedBehaviorSanitizer; any report fails the run. The
# whole suite under them: cmake --preset asan-ubsan && cmake --build --preset asan-ubsan &&
# ctest --preset asan-ubsan (too long for CI on two cores).
cmake --preset asan-ubsan
cmake --build build-asan -j"$(nproc)" --target test_io test_config
ctest --preset asan-ubsan -R '^(io|config)\.' -j"$(nproc)" --timeout 600

# The short fuzz stage (docs/reliability.md, "Fuzzing"): every reader fuzzer, tests/fuzz/fuzz_*.cpp (clang,
# ASan+UBSan) each run 20 s (side by side) from the seed corpus of the test data; a crash, sanitizer report, leak
# or hang fails the run. Hours-long runs: scripts/make-fuzz-bundle.sh on a many-core machine.
bash scripts/install-deps.sh --fuzz
bash scripts/fuzz.sh 20
