#!/usr/bin/env bash
# Builds the libFuzzer targets of the readers (tests/fuzz/fuzz_*.cpp) with Debian's clang and
# ASan+UBSan, and runs each for a bounded time from a seed corpus of the repository's test data.
# Needs clang and libclang-rt-14-dev (bash scripts/install-deps.sh --fuzz); see docs/reliability.md.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET=60] [TARGET...]     e.g. scripts/fuzz.sh 3600 fuzz_mesh
#   scripts/fuzz.sh --build-only [TARGET...]                 (scripts/make-fuzz-bundle.sh uses it)
#
# The readers are compiled from whole core modules (FUZZ_MODULES below, the same folders CMake
# globs) into a static archive; each target links only the objects it needs from it, so a reader
# that gains a helper file needs no edit here. Work files go to build-fuzz/ (corpus/<target> grows
# over runs; crash-* files are findings: turn each into a regression test, see tests/fuzz/README.md).
# Prints each target's executions.
set -euo pipefail
cd "$(dirname "$0")/.."
build_only=0
if [ "${1:-}" = "--build-only" ]; then build_only=1; shift; seconds=0; else seconds="${1:-60}"; shift || true; fi
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then  # every target there is: tests/fuzz/fuzz_*.cpp
  for f in tests/fuzz/fuzz_*.cpp; do targets+=("$(basename "$f" .cpp)"); done
fi
CXX="${CXX_FUZZ:-clang++}"
out=build-fuzz
jobs="${FUZZ_BUILD_JOBS:-$(nproc)}"
launcher=()
command -v ccache >/dev/null && launcher=(ccache)

# The core modules that hold the readers and what they call (io/mesh_io and its formats, io/las_io and
# view_io, config, proxy/cityjson_reader, dsm_io and area_of_interest, scene/polygon_triangulation,
# mission/plan_files and the trajectory and PROJ frames it reads, report/plan_outputs and the page's
# data, benchmark/colmap_model, ...).
FUZZ_MODULES=(util config geometry camera scene io proxy airspace tour trajectory mission planning pipeline report benchmark)
flags=(-std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined
       -Icore -I"$out/generated" -isystem /usr/include/eigen3 -isystem /usr/include/gdal
       -DBOOST_DLL_USE_STD_FS -DSPDLOG_COMPILED_LIB -DSPDLOG_FMT_EXTERNAL -DSPDLOG_SHARED_LIB -DFMT_SHARED)
# --as-needed: a target records only the libraries its objects use (the bundle stays small).
libs=(-Wl,--as-needed -lyaml-cpp -lspdlog -lfmt -lproj -lgdal -lGeographicLib -ltbb)

# The embedded default config and version.h (core/CMakeLists.txt generates the same at build time).
mkdir -p "$out/generated/reconplan" "$out/obj"
python3 - "$out/generated/default_config_data.cpp" <<'PY'
import sys
data = open("configs/default.yaml", "rb").read() + b"\0"
text = ("namespace reconplan::detail {\nextern const unsigned char kEmbeddedDefaultConfig[];\n"
        "const unsigned char kEmbeddedDefaultConfig[] = {" + ",".join(str(b) for b in data) + "};\n}\n")
try:
    if open(sys.argv[1]).read() == text:
        sys.exit(0)  # unchanged: keeps its object up to date
except OSError:
    pass
open(sys.argv[1], "w").write(text)
PY
sed "s/@PROJECT_VERSION@/fuzz/g; s/@[A-Za-z_]*@//g" core/reconplan/version.h.in > "$out/generated/reconplan/version.h.new"
cmp -s "$out/generated/reconplan/version.h.new" "$out/generated/reconplan/version.h" ||
  mv "$out/generated/reconplan/version.h.new" "$out/generated/reconplan/version.h"

sources=("$out/generated/default_config_data.cpp")
for m in "${FUZZ_MODULES[@]}"; do
  for f in core/reconplan/"$m"/*.cpp; do [[ "$f" == *_test.cpp ]] || sources+=("$f"); done
done
echo "== compiling ${#sources[@]} reader sources ($jobs jobs)"
objects=()
for f in "${sources[@]}"; do objects+=("$out/obj/$(echo "${f%.cpp}" | tr / _).o"); done
# Objects get the sanitizer and coverage instrumentation but no libFuzzer main (fuzzer-no-link).
printf '%s\n' "${sources[@]}" | xargs -P "$jobs" -I{} bash -c '
  obj="$0/obj/$(echo "${1%.cpp}" | tr / _).o"; shift  # $0 = the output folder, $1 = the source, then the command
  "$@" -fsanitize=fuzzer-no-link -c "{}" -o "$obj" || { echo "failed: {}" >&2; exit 1; }' \
  "$out" "{}" "${launcher[@]}" "$CXX" "${flags[@]}" || { echo "fuzz.sh: some sources did not compile" >&2; exit 1; }
rm -f "$out/libreconplan_fuzz.a"
ar rcs "$out/libreconplan_fuzz.a" "${objects[@]}"

for t in "${targets[@]}"; do
  echo "== $t: linking"
  "$CXX" "${flags[@]}" -fsanitize=fuzzer "tests/fuzz/$t.cpp" "$out/libreconplan_fuzz.a" "${libs[@]}" -o "$out/$t"
done
[ "$build_only" = 1 ] && exit 0

python3 tests/fuzz/make_seeds.py . "$out/corpus"
# libFuzzer's -timeout is wall time: an input still running after it is reported as a hang. Real
# inputs take milliseconds; the margin keeps a loaded machine from reporting false hangs.
timeout_s="${FUZZ_TIMEOUT_S:-60}"
# As run-fuzz.sh: every sanitizer report aborts (libFuzzer records the input); an allocation that
# cannot be had returns null, as malloc does outside ASan (C++ new still reports it).
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# The targets run side by side, $jobs at a time (one process each), each for $seconds s.
fuzz_one() {
  local t=$1
  mkdir -p "$out/corpus/$t" "$out/findings/$t"
  local rc=0
  (cd "$out/findings/$t" && "../../$t" -max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb=2048 \
     -max_len=65536 -print_final_stats=1 "../../corpus/$t") >"$out/$t.log" 2>&1 || rc=$?
  echo "$rc" >"$out/$t.rc"
}
echo "== fuzzing ${targets[*]}: $seconds s each, $jobs at a time"
running=0
for t in "${targets[@]}"; do
  rm -f "$out/$t.rc"
  fuzz_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
done
wait
failed=()
for t in "${targets[@]}"; do
  rc=$(cat "$out/$t.rc" 2>/dev/null || echo "?")
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t.log" | grep -o '[0-9]*$' || echo "?")
  echo "   $t: exit $rc, $execs executions in $seconds s, corpus $(ls "$out/corpus/$t" | wc -l) files, findings: $(ls "$out/findings/$t" | wc -l)"
  [ "$rc" = 0 ] || failed+=("$t")
done
# A finding (crash, sanitizer report, leak, hang, out-of-memory) fails the run: CI runs this.
if [ ${#failed[@]} -gt 0 ]; then
  for t in "${failed[@]}"; do
    grep -m3 -E "ERROR|SUMMARY|runtime error" "$out/$t.log" | sed "s/^/   $t: /" >&2 || true
    echo "fuzz.sh: $t found an input that fails (log $out/$t.log); reproduce with $out/$t $out/findings/$t/<file> and turn it into a regression test (tests/fuzz/README.md)" >&2
  done
  exit 1
fi
