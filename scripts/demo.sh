#!/usr/bin/env bash
# The main job: pretrain one reward-free FB agent on Deep Sea Treasure (the convex layout),
# then extract, zero-shot, the Pareto fronts of all three variants — convex, concave and the
# mirrored 11 x 20 layout — and print the recovery table, beside the same extraction from the
# untrained-network control (the same architecture and seed, no training).
#
# The candidates are the pool alone: B of up to 256 observations visited by 128 reward-free
# rollouts, no Gaussian latents. A large random candidate set lets even an untrained network's
# policies cover DST (docs/RESULTS.md, the budget curve), so only a small budget shows what
# pretraining buys. The agent uses the scaled observation encoding, so that one checkpoint serves
# the mirrored layout too (a one-hot agent only knows the 11 x 11 cells). Selection is Chebyshev
# with the automatic utopia reference, which reaches the concave front's unsupported points that
# a linear utility cannot select; 121 weights as in the paper. docs/extraction.md explains each
# choice. Environment overrides: STEPS (pretraining env steps, default 100000), SEED (default
# 0), THREADS (default 0 = one per CPU), OUT (default build/demo).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MOFB_BUILD_DIR:-build}
steps=${STEPS:-100000}
seed=${SEED:-0}
threads=${THREADS:-0}
out=${OUT:-$build_dir/demo}
scripts/build.sh > /dev/null
mofb="$build_dir/tools/mofb/mofb"
mkdir -p "$out"
"$mofb" version
echo
echo "== pretraining on dst-convex: $steps reward-free env steps, seed $seed =="
start=$(date +%s.%N)
"$mofb" pretrain --env dst-convex --steps "$steps" --seed "$seed" --threads "$threads" \
  --encoding scaled -o "$out/pretrained.mofb"
echo "pretraining wall time: $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
"$mofb" pretrain --env dst-convex --steps 0 --seed "$seed" --encoding scaled -o "$out/control.mofb"
echo
echo "== zero-shot extraction: 121 weights, Chebyshev utility, the pool alone (<= 256 candidates) =="
"$mofb" extract --agent "$out/pretrained.mofb,$out/control.mofb" --allow-untrained \
  --env dst-convex,dst-concave,dst-mirrored --weights 121 --utility chebyshev \
  --strategy pool_only --pool-episodes 128 --pool-size 256 --seed "$seed" \
  --threads "$threads" --json "$out/fronts.json"
echo
echo "recovered = reference Pareto points matched within 1e-4 (undiscounted returns);"
echo "control = the same architecture and seed with untrained networks, the same candidates and weights;"
echo "hypervolume at gamma 0.99 with reference point (0, -25); full results: $out/fronts.*.json"
