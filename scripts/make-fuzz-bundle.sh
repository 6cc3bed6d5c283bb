#!/usr/bin/env bash
# Packs the reader fuzz targets (every tests/fuzz/fuzz_*.cpp) (scripts/fuzz.sh, libFuzzer + ASan + UBSan, statically linked
# sanitizer runtimes) for a long run on another x86-64 Linux machine that has no compiler and no
# libraries installed (docs/reliability.md, "Fuzzing for hours"):
#
#   DIR/bin/fuzz_*   (every reader: mesh, point_cloud, views, config, cityjson, geofence, plan_files, dsm,
#                    report, area_of_interest, colmap_images)
#   DIR/lib/         every shared library they need (ldd) except glibc's own
#   DIR/corpus/<t>/  the seed corpora (tests/fuzz/make_seeds.py, plus build-fuzz/corpus where it grew)
#   DIR/run-fuzz.sh  the runner: run-fuzz.sh SECONDS JOBS [TARGET...] (see its header)
#   DIR.tar.xz
#
# Only glibc stays with the target system (the loader is part of it); the binaries need the glibc
# version printed at the end or newer. The packed bundle must stay small enough to copy (<= 60 MB;
# a device call carries at most 64 MiB): the targets lose their DWARF line tables (strip
# --strip-debug keeps the symbol table, so sanitizer and libFuzzer stack traces still name the
# functions; reproduce a finding with build-fuzz/<target> for file:line), and most of what is left is
# GDAL's and PROJ's libraries (about 150 MB unpacked since the DSM, plan-file and report targets).
#
# Usage: scripts/make-fuzz-bundle.sh [DIR=dist/reconplan-fuzz]
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
dest=${1:-dist/reconplan-fuzz}
case "$dest" in /*) ;; *) dest=$root/$dest ;; esac
targets=()
for f in tests/fuzz/fuzz_*.cpp; do targets+=("$(basename "$f" .cpp)"); done
max_mb=60

bash scripts/fuzz.sh --build-only "${targets[@]}"

rm -rf "$dest" "$dest.tar.xz"
mkdir -p "$dest/bin" "$dest/lib" "$dest/corpus"
# glibc's libraries come from the target system: they must match its loader.
is_glibc() {
  case "$(basename "$1")" in
    ld-linux*|libc.so*|libm.so*|libdl.so*|libpthread.so*|librt.so*|libresolv.so*|libutil.so*|libanl.so*) return 0 ;;
  esac
  return 1
}
for t in "${targets[@]}"; do
  strip --strip-debug -o "$dest/bin/$t" "build-fuzz/$t"
  while read -r lib; do
    is_glibc "$lib" || cp -L -n "$lib" "$dest/lib/"
  done < <(ldd "build-fuzz/$t" | awk '/=> \// {print $3}')
done
# Check: with only the bundle's lib/ every library resolves inside the tree or to glibc.
bad=$(for t in "${targets[@]}"; do
        env -i LD_LIBRARY_PATH="$dest/lib" ldd "$dest/bin/$t" | awk -v t="$t" -v d="$dest/lib/" '
          /not found/ {print t ": " $0; next}
          /=> \// && index($3, d) != 1 && $3 !~ /\/(ld-linux|libc|libm|libdl|libpthread|librt|libresolv|libutil|libanl)[.-]/ {print t ": " $0}'
      done)
[ -z "$bad" ] || { echo "make-fuzz-bundle: libraries outside the bundle:"; echo "$bad"; exit 1; } >&2

python3 tests/fuzz/make_seeds.py . "$dest/corpus"
# A corpus that grew in local runs starts the long run further on.
for t in "${targets[@]}"; do
  [ -d "build-fuzz/corpus/$t" ] && cp -n build-fuzz/corpus/"$t"/* "$dest/corpus/$t/" 2>/dev/null || true
done
cp tests/fuzz/run-fuzz.sh "$dest/run-fuzz.sh"
chmod +x "$dest/run-fuzz.sh"
# The newest glibc symbol version the binaries use: the target needs that glibc or newer.
glibc=$(for t in "${targets[@]}"; do objdump -T "$dest/bin/$t"; done | grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -1)
echo "${glibc#GLIBC_}" > "$dest/GLIBC_REQUIRED"

size_mb=$(du -sm "$dest" | cut -f1)
tar -C "$(dirname "$dest")" -cf - "$(basename "$dest")" | xz -T0 -6 >"$dest.tar.xz"
packed_mb=$(( $(stat -c %s "$dest.tar.xz") / 1000000 ))
[ "$packed_mb" -le "$max_mb" ] || { echo "make-fuzz-bundle: $dest.tar.xz is $packed_mb MB, over $max_mb MB" >&2; exit 1; }
echo "fuzz bundle: $dest ($size_mb MB; $(du -sh "$dest.tar.xz" | cut -f1) as $dest.tar.xz)"
echo "  libraries: $(ls "$dest/lib" | tr '\n' ' ')"
echo "  needs glibc ${glibc#GLIBC_} or newer on the target; run: $(basename "$dest")/run-fuzz.sh SECONDS JOBS"
