#!/usr/bin/env bash
# Checks C++ files against .clang-format (Debian 12's clang-format 14) without touching the rest of
# the tree: the code base predates the file and is not reformatted wholesale. Checked are
#   - the files listed in scripts/formatted-files.txt (one path a line, '#' comments), and
#   - C++ files added since BASE (default: main; set FORMAT_BASE or pass --base REF),
# or only the files given as arguments. Exits 1 listing the files that differ, with the command
# that fixes them.
#   scripts/check-format.sh                 # the list and new files (what CI runs)
#   scripts/check-format.sh --base origin/main
#   scripts/check-format.sh --fix           # rewrite those files in place
#   scripts/check-format.sh path/a.cpp ...  # just these
#   scripts/check-format.sh --all           # report on every tracked file (informative; the tree
#                                           # is not expected to pass)
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"

base="${FORMAT_BASE:-main}"
fix=0
all=0
files=()
while [ $# -gt 0 ]; do
  case "$1" in
    --fix) fix=1 ;;
    --all) all=1 ;;
    --base) base="$2"; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) files+=("$1") ;;
  esac
  shift
done

if ! command -v clang-format > /dev/null; then
  echo "check-format: clang-format not found (apt-get install clang-format, or scripts/install-deps.sh)" >&2
  exit 2
fi

is_cxx() { case "$1" in *.cpp|*.h|*.cu|*.cuh) return 0 ;; *) return 1 ;; esac; }

if [ ${#files[@]} -eq 0 ]; then
  if [ $all -eq 1 ]; then
    mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.cu' '*.cuh')
  else
    mapfile -t listed < <(sed -e 's/#.*//' -e 's/[[:space:]]*$//' scripts/formatted-files.txt | grep -v '^$' || true)
    added=()
    if git rev-parse --verify --quiet "$base" > /dev/null; then
      # Committed on this branch since it left BASE, staged, or untracked: all new to the tree.
      mapfile -t added < <({ git diff --name-only --diff-filter=A "$base"...HEAD
                             git diff --name-only --diff-filter=A --cached
                             git ls-files --others --exclude-standard; } | sort -u)
    else
      echo "check-format: base '$base' not found; checking the listed files only" >&2
    fi
    for f in "${listed[@]}" "${added[@]}"; do
      if is_cxx "$f" && [ -f "$f" ]; then files+=("$f"); fi
    done
    mapfile -t files < <(printf '%s\n' "${files[@]}" | sort -u | grep -v '^$' || true)
  fi
fi

if [ ${#files[@]} -eq 0 ]; then
  echo "check-format: no files to check"
  exit 0
fi

if [ $fix -eq 1 ]; then
  clang-format -i "${files[@]}"
  echo "check-format: formatted ${#files[@]} files"
  exit 0
fi

bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} of ${#files[@]} files differ from .clang-format:"
  printf '  %s\n' "${bad[@]}"
  echo "fix with: scripts/check-format.sh --fix ${bad[*]}"
  exit 1
fi
echo "check-format: ${#files[@]} files match .clang-format"
