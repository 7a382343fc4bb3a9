#!/usr/bin/env bash
# Goal reaching against pretraining steps, from the checkpoints of
#   mofb-reproduce discrete --dst-steps B1,B2,... --ftn-steps C1,C2,... --out OUT_DIR
# (OUT_DIR/{dst,ftn6}/seedN/stepsB/agent.mofb and the untrained control seedN/control.mofb):
# for every seed and budget, the goals z = B(goal) reaches by a shortest path (DST: 10
# treasures, Fruit Tree depth 6: 64 leaves) and the goals exact planning on the same B reaches,
# from build/bench/mofb_bench_fb_ground_truth. Prints one markdown table per environment.
#
# Usage: bench/goals_by_budget.sh OUT_DIR [BUILD_DIR=build]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: bench/goals_by_budget.sh OUT_DIR [BUILD_DIR]}
bench=${2:-build}/bench/mofb_bench_fb_ground_truth
[ -x "$bench" ] || { echo "goals_by_budget.sh: build $bench first (scripts/build.sh)" >&2; exit 1; }

# reached AGENT ENV: "shortest/total (planning)" of one checkpoint
reached() {
  "$bench" "$2" 0 0 agent="$1" 2>&1 |
    sed -n 's/^goals reached by their shortest path: \([0-9]*\/[0-9]*\) (exact planning on the implied reward: \([0-9]*\)\/.*/\1 (\2)/p'
}

for part in dst:dst-convex ftn6:ftn-6; do
  dir=$out/${part%%:*}
  env=${part#*:}
  [ -d "$dir" ] || continue
  mapfile -t budgets < <(find "$dir" -mindepth 2 -maxdepth 2 -type d -name 'steps*' -printf '%f\n' |
                         sed 's/^steps//' | sort -n -u)
  [ ${#budgets[@]} -gt 0 ] || continue
  echo
  echo "$env: goals z = B(goal) reaches by a shortest path (exact planning on the same B), per seed"
  echo
  header="| seed | control |"
  rule="|---|---|"
  for b in "${budgets[@]}"; do header+=" $b steps |"; rule+="---|"; done
  echo "$header"
  echo "$rule"
  for seed_dir in $(find "$dir" -mindepth 1 -maxdepth 1 -type d -name 'seed*' | sort -V); do
    row="| ${seed_dir##*/seed} | $(reached "$seed_dir/control.mofb" "$env") |"
    for b in "${budgets[@]}"; do
      agent=$seed_dir/steps$b/agent.mofb
      if [ -f "$agent" ]; then row+=" $(reached "$agent" "$env") |"; else row+=" — |"; fi
    done
    echo "$row"
  done
done
