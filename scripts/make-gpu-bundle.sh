#!/usr/bin/env bash
# Builds reconplan with the CUDA backend and packs a self-contained install tree for x86-64 Linux
# machines that have only the NVIDIA driver (docs/gpu.md):
#
#   dist/reconplan-<version>-linux-x86_64/          bin/ lib/ lib/reconplan/plugins/ share/reconplan/configs/
#   dist/reconplan-<version>-linux-x86_64.tar.xz
#
# lib/ holds the core and module libraries and every non-system shared library that the
# executables and plugins need (Embree, TBB, yaml-cpp, spdlog, fmt, OMPL, NLopt, Boost, GDAL and
# their dependencies, libstdc++), found with ldd. Only glibc and the NVIDIA driver stay with the
# target system. Every ELF file gets a relative run path ($ORIGIN), so the tree runs from anywhere.
#
# Usage: scripts/make-gpu-bundle.sh [--build-dir DIR] [--dist-dir DIR] [--jobs N] [--no-build] [--with-checks]
#   --build-dir    build tree to configure and build (default: build-gpu-bundle)
#   --dist-dir     where the tree and the tarball go (default: dist)
#   --jobs         parallel build jobs (default: nproc)
#   --no-build     package an existing build tree as it is
#   --with-checks  also bundle the GPU checks: bin/test_backend_cuda (CPU/GPU parity),
#                  bin/test_backends (the backend contract suite) and
#                  share/reconplan/bench/device_run.sh with its summary script (builds the tests)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build_dir=build-gpu-bundle
dist_dir=dist
jobs=$(nproc)
do_build=1
with_checks=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --dist-dir) dist_dir=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --with-checks) with_checks=1; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "make-gpu-bundle: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

need() {
  command -v "$1" >/dev/null 2>&1 || { echo "make-gpu-bundle: '$1' is missing: $2" >&2; exit 1; }
}
need cmake "run scripts/install-deps.sh"
need patchelf "install it with 'apt-get install patchelf'"
need ldd "it comes with glibc (libc-bin)"
need tar "install tar and xz-utils"
need xz "install xz-utils"
nvcc=${CUDACXX:-}
[ -z "$nvcc" ] && nvcc=$(command -v nvcc || true)
[ -z "$nvcc" ] && [ -x /usr/local/cuda/bin/nvcc ] && nvcc=/usr/local/cuda/bin/nvcc
[ -n "$nvcc" ] || { echo "make-gpu-bundle: nvcc not found (install the CUDA toolkit or set CUDACXX)" >&2; exit 1; }

if [ "$do_build" = 1 ]; then
  tests=OFF
  [ "$with_checks" = 1 ] && tests=ON
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DRECONPLAN_BUILD_TESTS=$tests \
        -DCMAKE_CUDA_COMPILER="$nvcc" "-DCMAKE_CUDA_ARCHITECTURES=90-real;75-virtual"
  cmake --build "$build_dir" -j"$jobs"
fi
grep -q '^RECONPLAN_HAVE_CUDA:INTERNAL=ON' "$build_dir/CMakeCache.txt" 2>/dev/null ||
  ls "$build_dir"/lib/reconplan/plugins/reconplan_backend_cuda.so >/dev/null 2>&1 ||
  { echo "make-gpu-bundle: $build_dir has no cuda backend (was nvcc found when it was configured?)" >&2; exit 1; }

version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build_dir/CMakeCache.txt")
[ -n "$version" ] || version=$(sed -n 's/.*project(reconplan VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
name=reconplan-$version-linux-x86_64
tree=$root/$dist_dir/$name
rm -rf "$tree" "$tree.tar.xz"
cmake --install "$build_dir" --prefix "$tree" >/dev/null

# The install tree must hold the cuda plugin: it is the point of this bundle.
[ -f "$tree/lib/reconplan/plugins/reconplan_backend_cuda.so" ] ||
  { echo "make-gpu-bundle: the install tree has no lib/reconplan/plugins/reconplan_backend_cuda.so" >&2; exit 1; }

# The GPU checks: the parity tests find the cpu and smith2018 plugins from bin/ as reconplan does.
if [ "$with_checks" = 1 ]; then
  [ -x "$build_dir/bin/test_backend_cuda" ] ||
    { echo "make-gpu-bundle: --with-checks needs $build_dir/bin/test_backend_cuda (configure with RECONPLAN_BUILD_TESTS=ON, or drop --no-build)" >&2; exit 1; }
  cp "$build_dir/bin/test_backend_cuda" "$tree/bin/"
  # The backend contract suite runs every test against every backend it finds, cuda included.
  [ -x "$build_dir/bin/test_backends" ] && cp "$build_dir/bin/test_backends" "$tree/bin/"
  mkdir -p "$tree/share/reconplan/bench"
  cp bench/cuda/device_run.sh bench/cuda/summarize_plan.py "$tree/share/reconplan/bench/"
fi

# Libraries that stay with the target system: glibc's and the NVIDIA driver's.
is_system() {
  case "$(basename "$1")" in
    ld-linux*|libc.so*|libm.so*|libdl.so*|libpthread.so*|librt.so*|libresolv.so*|libutil.so*|libanl.so*) return 0 ;;
    libcuda.so*|libnvidia-*|libnvcuvid.so*) return 0 ;;
    linux-vdso.so*) return 0 ;;
  esac
  return 1
}

elf_files() { find "$tree/bin" "$tree/lib" -type f \( -name '*.so*' -o -perm -u+x \) -print0 |
              xargs -0 -r file -L | grep -E 'ELF (64|32)-bit' | cut -d: -f1; }

# Copy the closure of dependencies into lib/ (repeat until nothing new: copied libraries have
# dependencies of their own).
copied=0
while :; do
  new=0
  while IFS= read -r elf; do
    while IFS= read -r dep; do
      [ -n "$dep" ] || continue
      is_system "$dep" && continue
      base=$(basename "$dep")
      [ -e "$tree/lib/$base" ] && continue
      [ -e "$tree/lib/reconplan/plugins/$base" ] && continue
      cp -L "$dep" "$tree/lib/$base"
      chmod u+w "$tree/lib/$base"
      new=$((new + 1))
    done < <(LD_LIBRARY_PATH="$tree/lib" ldd "$elf" 2>/dev/null | awk '/=> \// {print $3}')
  done < <(elf_files)
  copied=$((copied + new))
  [ "$new" = 0 ] && break
done
missing=$(for elf in $(elf_files); do LD_LIBRARY_PATH="$tree/lib" ldd "$elf" 2>/dev/null | grep 'not found' || true; done | sort -u)
[ -z "$missing" ] || { echo "make-gpu-bundle: unresolved libraries:" >&2; echo "$missing" >&2; exit 1; }

# Relative run paths: executables look in ../lib, libraries beside themselves, plugins two up.
for f in "$tree"/bin/*; do file -L "$f" | grep -q ELF && patchelf --set-rpath '$ORIGIN/../lib' "$f"; done
for f in "$tree"/lib/*.so*; do [ -L "$f" ] || patchelf --set-rpath '$ORIGIN' "$f"; done
for f in "$tree"/lib/reconplan/plugins/*.so; do patchelf --set-rpath '$ORIGIN/../..' "$f"; done

# Check: with an empty environment every ELF resolves inside the tree (or to glibc / the driver).
bad=""
for elf in $(elf_files); do
  while IFS= read -r line; do
    path=$(echo "$line" | awk '{print $3}')
    case "$line" in *"not found"*) bad="$bad\n$elf: $line"; continue ;; esac
    [ -n "$path" ] || continue
    case "$path" in "$tree"/*) ;; *) is_system "$path" || bad="$bad\n$elf: $line" ;; esac
  done < <(env -i ldd "$elf" 2>/dev/null | grep '=>')
done
[ -z "$bad" ] || { echo -e "make-gpu-bundle: libraries resolved outside the tree:$bad" >&2; exit 1; }

cat > "$tree/README-GPU.txt" <<EOF
reconplan $version for x86-64 Linux with an NVIDIA GPU (see docs/gpu.md in the source tree).
Needs only the NVIDIA driver (CUDA 13 or newer, e.g. driver 580+) and glibc $(ldd --version | head -1 | awk '{print $NF}') or newer.
  bin/reconplan plugins                       lists the plugins (cuda among them)
  bin/reconplan plan --set backend.plugin=cuda   plans the default scene on the GPU
EOF

tar -C "$root/$dist_dir" -cJf "$tree.tar.xz" "$name"
echo "make-gpu-bundle: $copied libraries bundled"
echo "make-gpu-bundle: tree    $tree"
echo "make-gpu-bundle: tarball $tree.tar.xz ($(du -h "$tree.tar.xz" | cut -f1))"
