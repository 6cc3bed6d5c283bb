#!/usr/bin/env bash
# The cuda backend's checks and figures on a GPU machine, from an unpacked GPU bundle
# (scripts/make-gpu-bundle.sh --with-checks, docs/gpu.md). Not a test: it prints and saves what it
# measures.
#
# Usage: share/reconplan/bench/device_run.sh BUNDLE_DIR OUT_DIR STEPS...
#   tests      the plugin's GoogleTest binary (bin/test_backend_cuda: CPU/GPU parity)
#   rays       reconplan_cuda_ray_bench: brute-force check, then rays/s on a ~1M-triangle city
#   engine     reconplan bench-engine on goth1-dense (~1M triangles) for cuda and for cpu
#   plan-cuda  reconplan plan -c configs/paper-goth1.yaml (the paper's goth1 setting) on the cuda
#              backend until converged (at most 60 s), sampling GPU utilisation every 0.2 s;
#              time per stage and the backend's counters (device memory peak) in summary.json
#   plan-keep  the same with optimizer.reevaluated_orientation=keep (and once more with time_kernels)
#   plan-profile the same with backend.time_kernels: GPU time per phase (CUDA events)
#   plan-nospec the same for 30 s without speculative simplex trials (docs/gpu.md), for comparison
#   plan-cpu   the paper-goth1 plan on the cpu backend (all CPU cores) for 120 s, as the reference
#   plan-converge paper-goth1 on cuda to convergence (<= 60 s): 15 m and 10 m spacing, no speculation
#              (at 25 m and 15 m)
#   plan-spacing paper-goth1 on cuda to convergence (<= 60 s): relaxed spacing 25, 20, 15, 12 m without
#              speculation, 15 m with it
#   plan-matrix 25-s paper-goth1 plans on cuda: exact vs relaxed independence, speculation on/off
#              (where the optimize stage's time goes: scheduler activities and device syncs)
#   contract   bin/test_backends: the backend contract suite over every backend found (cuda among them)
#   adapt      paper-goth1 on cuda to convergence with optimizer.adapt_view_count (target 98 % at
#              h_max) from initial networks of ~300, ~390 and 560 views, against the fixed 560 views
#   district   the district preset (docs/real-world-inputs.md) at 0.01 and 0.1 km² on cuda, 50
#              optimizer iterations (time and host/device memory per stage)
#   district-1km2 the same at 1 km² (16 GiB of host memory on the cpu backend; 10 minutes or less)
#   district-adapt 0.01 km² on cuda to convergence (<= 100 s), fixed and with adapt_view_count
#   cpu-2core  paper-goth1 on the cpu backend as on a 2-core machine: five variants at once, each
#              pinned to its own two cores (taskset, engine.threads=2), CPU_2CORE_FIRST (default 6)
#              the first core used, at most CPU_2CORE_BUDGET_S (default 480) s of optimization each;
#              runs in the background while the following steps run (wait with the step cpu-2core-wait)
#   nsys       a 15-s relaxed plan under Nsight Systems, kernel and API summaries (if nsys exists)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)  # summarize_plan.py lies beside this script
bundle=$1
out=$2
shift 2
export PATH="$bundle/bin:$PATH"
configs="$bundle/share/reconplan/configs"
mkdir -p "$out"
# Few files come back from a device call: logs stay in /tmp (their tails are printed), and what
# is kept goes to $out/run.log, $out/summaries.txt and the tests' log.
logs=/tmp/device_run_logs
mkdir -p "$logs"
run() {  # run NAME TIMEOUT_S CMD...: output to $logs/NAME.log, status and wall time to run.log
  local name=$1 limit=$2
  shift 2
  local t0=$(date +%s.%N)
  timeout "$limit" "$@" >"$logs/$name.log" 2>&1
  local rc=$?
  printf '%-12s rc=%-3s %7.1f s  %s\n' "$name" "$rc" "$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')" "$*" | tee -a "$out/run.log"
  [ "$rc" = 0 ] || tail -n 8 "$logs/$name.log"
}
{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader; echo "cpus: $(nproc)"; } |
  tee -a "$out/run.log"
summarize() {  # summarize NAME: the optimize stage of /tmp/NAME/summary.json
  if command -v python3 >/dev/null; then
    python3 "$here/summarize_plan.py" "/tmp/$1/summary.json" "$1" | tee -a "$out/summaries.txt"
  fi
}
plan() {  # plan NAME MAX_TIME_S [--set ...]: the paper-goth1 plan on cuda
  local name=$1 budget=$2
  shift 2
  run "$name" $((budget + 90)) reconplan plan -q -c "$configs/paper-goth1.yaml" --set backend.plugin=cuda \
    --set optimizer.max_time_s="$budget" "$@" -o "/tmp/$name"
  summarize "$name"
}
gtest() {  # gtest NAME BINARY: a GoogleTest binary of the bundle (--with-checks); its log to $out
  local name=$1 binary=$bundle/bin/$2
  if [ ! -x "$binary" ]; then
    echo "$name: $binary is missing: make the bundle with --with-checks" | tee -a "$out/run.log"
    return
  fi
  run "$name" 240 "$binary" --gtest_color=no
  cp "$logs/$name.log" "$out/$name.log"
  grep -E "^\[  (PASSED|FAILED|SKIPPED) |^O: |^candidates: " "$logs/$name.log"
  grep -B2 -A12 "Failure" "$logs/$name.log" | grep -v "^\[20" | head -120
}
for step in "$@"; do
  case "$step" in
    tests) gtest tests test_backend_cuda ;;
    rays) run rays 240 reconplan_cuda_ray_bench --triangles 1000000 --reps 5 ;;
    engine)
      run engine_cuda 240 reconplan bench-engine --scene goth1-dense --backend cuda --batch 512 --moves 20 \
        --repetitions 3 -o "$out/engine_cuda.json"
      run engine_cpu 300 reconplan bench-engine --scene goth1-dense --backend cpu --batch 512 --moves 4 \
        --repetitions 1 -o "$out/engine_cpu.json" ;;
    plan-cuda)
      nvidia-smi --query-gpu=timestamp,utilization.gpu,memory.used --format=csv,noheader -lms 200 >"$logs/gpu_util.csv" &
      smi=$!
      plan plan_cuda 60
      kill "$smi" 2>/dev/null
      awk -F', ' '{ gsub(/ %/, "", $2); gsub(/ MiB/, "", $3); if ($2 + 0 > 0) { n++; u += $2 }; if ($3 + 0 > m) m = $3 + 0 }
        END { printf "  GPU utilisation while busy: mean %.0f %% over %d samples (0.2 s); memory used peak %d MiB\n", n ? u / n : 0, n, m }' \
        "$logs/gpu_util.csv" | tee -a "$out/summaries.txt" ;;
    plan-keep)  # the default plan with re-evaluated vertices keeping their orientation
      plan plan_keep 60 --set optimizer.reevaluated_orientation=keep
      plan plan_keep_profile 60 --set optimizer.reevaluated_orientation=keep --set backend.time_kernels=true ;;
    plan-profile)  # the default plan with the GPU time of every phase (backend.time_kernels)
      plan plan_profile 60 --set backend.time_kernels=true ;;
    plan-nospec)
      plan plan_nospec 30 --set optimizer.speculative_trials=off ;;
    plan-converge)  # to convergence (at most 60 s each): the settings around the default
      plan conv_spacing15 60 --set optimizer.relaxed_spacing_m=15
      plan conv_spacing10 60 --set optimizer.relaxed_spacing_m=10
      plan conv_nospec 60 --set optimizer.speculative_trials=off
      plan conv_nospec15 60 --set optimizer.speculative_trials=off --set optimizer.relaxed_spacing_m=15 ;;
    plan-spacing)  # to convergence (<= 60 s each), no speculation: the relaxed spacing
      for m in 25 20 15 12; do plan "space${m}_nospec" 60 --set optimizer.speculative_trials=off \
        --set optimizer.relaxed_spacing_m=$m; done
      plan space15_spec 60 --set optimizer.speculative_trials=on --set optimizer.relaxed_spacing_m=15 ;;
    plan-matrix)
      plan exact_spec 25 --set optimizer.independence=exact --set optimizer.speculative_trials=on
      plan relaxed_spec 25 --set optimizer.independence=relaxed --set optimizer.speculative_trials=on
      plan relaxed_nospec 25 --set optimizer.independence=relaxed --set optimizer.speculative_trials=off
      plan relaxed25_nospec 25 --set optimizer.independence=relaxed --set optimizer.relaxed_spacing_m=25 \
        --set optimizer.speculative_trials=off ;;
    nsys)
      nsys_bin=$(command -v nsys || ls /usr/local/cuda*/bin/nsys /opt/nvidia/nsight-systems*/bin/nsys 2>/dev/null | head -n 1)
      if [ -z "$nsys_bin" ]; then echo "nsys: not found on this machine" | tee -a "$out/run.log"; continue; fi
      run nsys 200 "$nsys_bin" profile -t cuda -o /tmp/rp_prof --force-overwrite true --stats=false \
        reconplan plan -q -c "$configs/paper-goth1.yaml" --set backend.plugin=cuda --set optimizer.max_time_s=15 \
        --set optimizer.independence=relaxed -o /tmp/nsys_plan
      "$nsys_bin" stats -r cuda_gpu_kern_sum,cuda_api_sum -f csv -o "$out/nsys" /tmp/rp_prof.nsys-rep >/dev/null 2>&1
      for f in "$out"/nsys*.csv; do echo "== $f"; head -n 16 "$f" | cut -c1-220; done ;;
    contract) gtest contract test_backends ;;
    adapt)  # the adaptive view count against the fixed network (both converged)
      adapt="--set optimizer.adapt_view_count=true --set optimizer.target_fraction=0.98"
      plan adapt_fixed560 90
      # shellcheck disable=SC2086
      plan adapt_from560 90 $adapt --set optimizer.removal_threshold=20 --set optimizer.max_views=560
      # shellcheck disable=SC2086
      plan adapt_from390 90 $adapt --set initial_views.forward_overlap=0.6 --set initial_views.side_overlap=0.655 \
        --set optimizer.max_views=392
      # shellcheck disable=SC2086
      plan adapt_from300 90 $adapt --set initial_views.forward_overlap=0.6 --set initial_views.side_overlap=0.55 \
        --set optimizer.max_views=392 ;;
    district|district-1km2)
      areas="0.01 0.1"
      [ "$step" = district-1km2 ] && areas=1
      for a in $areas; do
        run "district_$a" 560 reconplan plan -q --set scene.preset=district --set scene.area_km2="$a" \
          --set backend.plugin=cuda --set optimizer.max_iterations=50 --set flights.max_flight_time_s=1200 \
          -o "/tmp/district_$a"
        summarize "district_$a"
        cp "/tmp/district_$a/summary.json" "$out/district_$a.summary.json" 2>/dev/null
      done ;;
    district-adapt)  # 0.01 km² to convergence (at most 100 s): the fixed network and the adaptive count
      for v in fixed adapt; do
        extra=""
        [ "$v" = adapt ] && extra="--set optimizer.adapt_view_count=true --set optimizer.target_fraction=0.98 \
          --set initial_views.forward_overlap=0.6 --set initial_views.side_overlap=0.6"
        # shellcheck disable=SC2086
        run "district_conv_$v" 200 reconplan plan -q --set scene.preset=district --set scene.area_km2=0.01 \
          --set backend.plugin=cuda --set optimizer.max_time_s=100 $extra -o "/tmp/district_conv_$v"
        summarize "district_conv_$v"
      done ;;
    cpu-2core)  # five cpu schedules of paper-goth1 at once, each on two cores of its own
      first=${CPU_2CORE_FIRST:-6}
      budget=${CPU_2CORE_BUDGET_S:-480}
      k=0
      cpu2_pids=""
      for variant in exact_search:exact:search exact_keep:exact:keep relaxed_search:relaxed:search \
        relaxed_keep:relaxed:keep exact_search_2steps:exact:search:2; do
        IFS=: read -r name independence orientation steps <<<"$variant"
        cores="$((first + 2 * k)),$((first + 2 * k + 1))"
        run "cpu2_$name" $((budget + 120)) taskset -c "$cores" reconplan plan -q -c "$configs/paper-goth1.yaml" \
          --set backend.plugin=cpu --set engine.threads=2 --set optimizer.max_time_s="$budget" \
          --set optimizer.independence="$independence" --set optimizer.reevaluated_orientation="$orientation" \
          --set optimizer.steps_per_round="${steps:-1}" -o "/tmp/cpu2_$name" &
        cpu2_pids="$cpu2_pids $!"
        k=$((k + 1))
      done ;;
    cpu-2core-wait)  # waits for the cpu-2core runs and summarizes them
      # shellcheck disable=SC2086
      [ -n "${cpu2_pids:-}" ] && wait $cpu2_pids
      for d in /tmp/cpu2_*/; do [ -f "$d/summary.json" ] && summarize "$(basename "$d")"; done ;;
    plan-cpu)
      run plan_cpu 200 reconplan plan -q -c "$configs/paper-goth1.yaml" --set backend.plugin=cpu \
        --set optimizer.max_time_s=120 -o /tmp/plan_cpu
      summarize plan_cpu ;;
    *) echo "device_run: unknown step '$step'" | tee -a "$out/run.log" ;;
  esac
done
