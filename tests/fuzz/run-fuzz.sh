#!/bin/sh
# The runner of the fuzz bundle (scripts/make-fuzz-bundle.sh puts it next to bin/, lib/, corpus/).
# POSIX sh: the machine it runs on may have nothing but a base system.
#
#   run-fuzz.sh SECONDS JOBS [TARGET...]      e.g. OUT=/results ./run-fuzz.sh 3600 16
#
# Runs each target (default: every one in bin/, one after the other) for SECONDS with libFuzzer's fork mode
# on JOBS processes (-fork=JOBS; crashes are recorded and fuzzing goes on: -ignore_crashes=1),
# from the bundle's seed corpus. Writes into $OUT (default ./fuzz-out):
#   $OUT/<target>/fuzz.log     libFuzzer's output
#   $OUT/<target>/corpus/      the corpus it grew (new inputs only; seeds stay in corpus/<target>)
#   $OUT/<target>/crashes/     crash-*, timeout-*, oom-* inputs: each is a finding
#   $OUT/summary.txt           one line per target: seconds, executions, findings
# Reproduce a finding: LD_LIBRARY_PATH=lib bin/<target> FILE.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 2 ]; then
  sed -n '4,15p' "$0" >&2
  exit 2
fi
seconds=$1
jobs=$2
shift 2
targets=${*:-$(cd "$here/bin" && ls fuzz_* | tr '\n' ' ')}
out=${OUT:-$PWD/fuzz-out}
mkdir -p "$out"
out=$(cd "$out" && pwd)

LD_LIBRARY_PATH="$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export LD_LIBRARY_PATH
# Every sanitizer report is a finding: abort (libFuzzer records the input), no leak noise from the
# libraries' own caches at exit.
ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1}"
UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export ASAN_OPTIONS UBSAN_OPTIONS

# The binaries run on this machine's glibc: say so plainly where it is too old.
need=$(cat "$here/GLIBC_REQUIRED" 2>/dev/null || echo 0)
have=$(getconf GNU_LIBC_VERSION 2>/dev/null | awk '{print $2}')
if [ -n "$have" ] && [ "$(printf '%s\n%s\n' "$need" "$have" | sort -t. -k1,1n -k2,2n | head -1)" != "$need" ]; then
  echo "run-fuzz: this machine has glibc $have; the fuzzers need $need or newer" >&2
  exit 1
fi

summary="$out/summary.txt"
: >"$summary"
for t in $targets; do
  [ -x "$here/bin/$t" ] || { echo "run-fuzz: no target $t in $here/bin" >&2; exit 2; }
  dir="$out/$t"
  mkdir -p "$dir/corpus" "$dir/crashes"
  echo "== $t: $seconds s on $jobs jobs"
  status=0
  (cd "$dir" && "$here/bin/$t" -fork="$jobs" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
     -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
     -artifact_prefix="$dir/crashes/" "$dir/corpus" "$here/corpus/$t") >"$dir/fuzz.log" 2>&1 || status=$?
  # Fork mode's status lines: "#<executions>: cov: ... corp: ... time: <s>s job: ..." (the last
  # one is the total); a run without fork prints stat::number_of_executed_units.
  execs=$(grep -o '^#[0-9]*' "$dir/fuzz.log" | tail -1 | tr -d '#')
  [ -n "$execs" ] || execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/fuzz.log" | grep -o '[0-9]*$' | tail -1)
  findings=$(find "$dir/crashes" -type f | wc -l | tr -d ' ')
  line="$t: exit $status, ${execs:-?} executions in $seconds s on $jobs jobs, corpus $(ls "$dir/corpus" | wc -l | tr -d ' ') new files, findings $findings"
  echo "   $line"
  echo "$line" >>"$summary"
done
echo "summary: $summary"
