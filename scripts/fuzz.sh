#!/usr/bin/env bash
# Builds the libFuzzer targets of the readers (tests/fuzz/fuzz_*.cpp) with Debian's clang and
# ASan+UBSan, and runs each for a bounded time from a seed corpus of the repository's test data.
# Not part of the default build or CI (see docs/reliability.md); needs clang and libclang-rt-14-dev.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET=60] [TARGET...]     e.g. scripts/fuzz.sh 3600 fuzz_mesh
#
# Work files go to build-fuzz/ (corpus/<target> grows over runs; crash-* files are findings: turn
# each into a regression test, see tests/fuzz/README.md). Prints each target's executions.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"; shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_mesh fuzz_point_cloud fuzz_views fuzz_config fuzz_cityjson)
CXX="${CXX_FUZZ:-clang++}"
out=build-fuzz
mkdir -p "$out/obj" "$out/corpus"
python3 tests/fuzz/make_seeds.py . "$out/corpus"

flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -Icore -I"$out/generated" -I/usr/include/eigen3 -DBOOST_DLL_USE_STD_FS)
# The embedded default config (core/CMakeLists.txt generates the same at build time).
mkdir -p "$out/generated/reconplan"
python3 - "$out/generated/default_config_data.cpp" <<'PY'
import sys
data = open("configs/default.yaml", "rb").read() + b"\0"
open(sys.argv[1], "w").write("namespace reconplan::detail {\nextern const unsigned char kEmbeddedDefaultConfig[];\n"
    "const unsigned char kEmbeddedDefaultConfig[] = {" + ",".join(str(b) for b in data) + "};\n}\n")
PY
sed "s/@PROJECT_VERSION@/fuzz/g; s/@[A-Za-z_]*@//g" core/reconplan/version.h.in > "$out/generated/reconplan/version.h"

common=(core/reconplan/util/error.cpp core/reconplan/geometry/mesh.cpp)
declare -A sources=(
  [fuzz_mesh]="core/reconplan/geometry/mesh_io.cpp"
  [fuzz_point_cloud]="core/reconplan/geometry/mesh_io.cpp"
  [fuzz_views]="core/reconplan/io/view_io.cpp core/reconplan/camera/view_pose.cpp"
  [fuzz_config]="core/reconplan/config/config_node.cpp core/reconplan/config/scalar_parse.cpp
                 core/reconplan/config/source_location.cpp core/reconplan/config/parameters.cpp
                 $out/generated/default_config_data.cpp"
  [fuzz_cityjson]="core/reconplan/proxy/cityjson_reader.cpp core/reconplan/scene/polygon_triangulation.cpp
                   core/reconplan/proxy/georeference.cpp"
)
declare -A libs=([fuzz_config]="-lyaml-cpp" [fuzz_cityjson]="-lspdlog -lfmt -lproj")

for t in "${targets[@]}"; do
  echo "== $t: building"
  # shellcheck disable=SC2086
  "$CXX" "${flags[@]}" "tests/fuzz/$t.cpp" "${common[@]}" ${sources[$t]} ${libs[$t]:-} -o "$out/$t"
done
for t in "${targets[@]}"; do
  echo "== $t: fuzzing for $seconds s"
  mkdir -p "$out/corpus/$t" "$out/findings/$t"
  log="$out/$t.log"
  set +e
  (cd "$out/findings/$t" && "../../$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
     -max_len=65536 -print_final_stats=1 "../../corpus/$t") >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "   $t: exit $rc, $execs executions in $seconds s, corpus $(ls "$out/corpus/$t" | wc -l) files, findings: $(ls "$out/findings/$t" | wc -l)"
done
