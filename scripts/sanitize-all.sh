#!/usr/bin/env bash
# The whole test suite and the bad-input catalogue under AddressSanitizer, UndefinedBehaviorSanitizer
# and LeakSanitizer: the nightly-length run of docs/reliability.md ("Sanitizers"). CI runs only the
# short stage at the end of scripts/test.sh; run this before a release or after a change to memory
# handling.
#
#   scripts/sanitize-all.sh [CTEST_ARGS...]      e.g. scripts/sanitize-all.sh -R '^cli\.'
#
# Builds the asan-ubsan preset (CMakePresets.json: build-asan/, -O1 -g, CUDA off; through ccache
# when it is installed), runs every CTest test with the preset's sanitizer options (any report
# aborts the process, so the test fails) and a default timeout of 1200 s (tests run 2-10 times
# slower under the sanitizers). The catalogue's groups are CTest tests (catalogue.*) that run
# build-asan/bin/reconplan, so they run here too. Afterwards the test output is searched for
# sanitizer reports that a test may have let pass (a child process whose failure was expected),
# and the build time, the test time and the catalogue's counts are printed.
# Jobs: SANITIZE_JOBS (default: the number of cores).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${SANITIZE_JOBS:-$(nproc)}"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

cmake --preset asan-ubsan "${launcher[@]}"
start=$(date +%s)
cmake --build build-asan -j"$jobs"
built=$(date +%s)
status=0
ctest --preset asan-ubsan -j"$jobs" --timeout 1200 "$@" || status=$?
tested=$(date +%s)

log=build-asan/Testing/Temporary/LastTest.log
# The reports' first lines, also where a test quotes a child's stderr (the catalogue does).
reports=$(grep -cE '==[0-9]+==ERROR: (Address|Leak)Sanitizer|[a-z]:[0-9]+:[0-9]+: runtime error: ' "$log" || true)
echo
echo "sanitize-all: build $((built - start)) s, tests $((tested - built)) s ($jobs jobs)"
echo "sanitize-all: $(grep -cE '^[0-9]+/[0-9]+ Test: ' "$log") tests run, $reports sanitizer reports in their output"
echo "sanitize-all: catalogue under the sanitizers:"
grep -E '^[0-9]+ of [0-9]+ cases passed|^FAIL ' "$log" | sed 's/^/  /' || echo "  (no catalogue group ran)"
if [ "$reports" -ne 0 ]; then
  echo "sanitize-all: sanitizer reports found; see $log" >&2
  [ "$status" -ne 0 ] || status=1
fi
exit "$status"
