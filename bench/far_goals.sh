#!/usr/bin/env bash
# The far-goals experiment (docs/fb-training.md, "Far goals"): runs the ground-truth bench
# (build/bench/mofb_bench_fb_ground_truth) on a maze for each arm and seed, writes one log per
# run into OUT_DIR, then prints the table (bench/far_goals_table.py). Runs already logged are
# skipped, so an interrupted experiment resumes. Every run is one thread; JOBS run at once.
#
# Usage: bench/far_goals.sh [OUT_DIR] [MAZE] [SEEDS] [ARMS]
#   OUT_DIR default build/far-goals; MAZE default maze-16x16-k2-s1; SEEDS default "0 1 2";
#   ARMS a space-separated list of the names below (default: all). JOBS=N (default nproc).
# Budgets: online arms 100,000 env steps (48,000 updates of 128); offline arms 48,000 updates
# on 50 x (states x actions) transitions. Each run also prints the untrained control's line.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/far-goals}
maze=${2:-maze-16x16-k2-s1}
seeds=${3:-0 1 2}
bench=${MOFB_BUILD_DIR:-build}/bench/mofb_bench_fb_ground_truth
[ -x "$bench" ] || { echo "far_goals.sh: build $bench first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$out"

# name | steps | arguments after the seed
arms=(
  "online|100000|"
  "uniform|48000|dataset=uniform"
  "walks|48000|dataset=walks"
  "online-g0.98|100000|gamma=0.98"
  "uniform-g0.98|48000|dataset=uniform gamma=0.98"
  "walks-g0.98|48000|dataset=walks gamma=0.98"
  "walks-hindsight0.5|48000|dataset=walks hindsight_ratio=0.5"
  "walks-n4|48000|dataset=walks multistep=4"
  "walks-n8|48000|dataset=walks multistep=8"
  "uniform-d256|48000|dataset=uniform z_dim=256"
  "uniform-d1024|48000|dataset=uniform z_dim=1024"
  "uniform-f512|48000|dataset=uniform f_hidden=512"
  "uniform-constlr|48000|dataset=uniform learning_rate_half_life=0"
  "uniform-150k|150000|dataset=uniform"
  "walks-g0.98-hindsight0.5|48000|dataset=walks gamma=0.98 hindsight_ratio=0.5"
  "walks-n8-uncut|48000|dataset=walks multistep=8 multistep_cut=0"
  "walks-n8-anneal98|48000|dataset=walks multistep=8 gamma_anneal_updates=30000 gamma_final=0.98"
  "online-restart0.5|100000|restart_ratio=0.5"
  "online-restart0.5-n4|100000|restart_ratio=0.5 multistep=4"
  "online-restart0.5-f256|100000|restart_ratio=0.5 f_hidden=256"
  "online-restart0.5-f512|100000|restart_ratio=0.5 f_hidden=512"
  "uniform-slowb|48000|dataset=uniform learning_rate_b=0.00001"
  "online-restart0.5-slowb|100000|restart_ratio=0.5 learning_rate_b=0.00001"
  "online-restart0.5-disagree16|100000|restart_ratio=0.5 collection_disagreement=16"
)
wanted=${4:-}
jobs=()
for arm in "${arms[@]}"; do
  IFS='|' read -r name steps args <<< "$arm"
  if [ -n "$wanted" ] && [[ " $wanted " != *" $name "* ]]; then continue; fi
  for seed in $seeds; do
    jobs+=("$name|$steps|$seed|$args")
  done
done

run_one() {
  IFS='|' read -r name steps seed args <<< "$1"
  local log="$out/${maze}_${name}_s${seed}.txt"
  if [ -s "$log" ] && grep -q "goals reached" "$log"; then return 0; fi
  # shellcheck disable=SC2086
  "$bench" "$maze" "$steps" "$seed" encoding=one_hot threads=1 every="$steps" waypoints=6 \
    save="$out/${maze}_${name}_s${seed}.mofb" $args > "$log.tmp" 2>&1
  mv "$log.tmp" "$log"
}
export -f run_one
export out maze bench
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-$(nproc)}" -I{} bash -c 'run_one "$@"' _ {}
/usr/bin/python3 bench/far_goals_table.py "$out"/"${maze}"_*.txt
