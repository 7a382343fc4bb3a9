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
# choice.
#
# Then far goals (docs/extraction.md, "Waypoints"): a 16 x 16 maze whose treasures lie up to 28
# steps from the start, where a goal latent's policy reaches only the nearest ones. One agent
# pretrained for MAZE_STEPS reward-free steps with Go-Explore restarts, and the same control;
# the candidates are the pool of 512 rollouts (with restarts) alone, then the pool plus
# composite candidates that chain goal policies through pool observations (hops <= 4 steps as
# the learned measure estimates them, checked by rollouts). The 5-seed table is in
# docs/RESULTS.md; this is one seed.
#
# Environment overrides: STEPS (DST pretraining env steps, default 100000), MAZE_STEPS (default
# 50000), SEED (default 0), THREADS (default 0 = one per CPU), OUT (default build/demo).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MOFB_BUILD_DIR:-build}
steps=${STEPS:-100000}
maze_steps=${MAZE_STEPS:-50000}
seed=${SEED:-0}
threads=${THREADS:-0}
out=${OUT:-$build_dir/demo}
# The command-line tool and the library it links: no test, example or binding (scripts/test.sh
# builds those).
MOFB_BUILD_TARGETS=mofb_cli scripts/build.sh > /dev/null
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

maze=maze-16x16-k2-s1
echo
echo "== far goals: $maze, $maze_steps reward-free env steps with restarts, seed $seed =="
start=$(date +%s.%N)
"$mofb" pretrain --env "$maze" --steps "$maze_steps" --seed "$seed" --threads "$threads" \
  --encoding one_hot --set restart_ratio=0.5 -o "$out/maze-pretrained.mofb"
echo "pretraining wall time: $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
"$mofb" pretrain --env "$maze" --steps 0 --seed "$seed" --encoding one_hot -o "$out/maze-control.mofb"
maze_extract() {
  "$mofb" extract --agent "$out/maze-pretrained.mofb,$out/maze-control.mofb" --allow-untrained \
    --env "$maze" --weights 121 --utility chebyshev --strategy pool_only --pool-episodes 512 \
    --pool-restarts 0.8 --seed "$seed" --threads "$threads" "$@"
}
echo
echo "== the pool alone (512 reward-free rollouts with restarts) =="
maze_extract --json "$out/maze-pool.json"
echo
echo "== the pool and composite candidates through waypoints (hops <= 4 estimated steps) =="
maze_extract --waypoint-hop 4 --json "$out/maze-waypoints.json"
echo
exact_hv=$("$mofb" front "$maze" --gamma 0.99 --ref 0,-64 | sed -n 's/^hypervolume: //p')
echo "the exact front: 9 points, hypervolume $exact_hv (gamma 0.99, reference point (0, -64));"
echo "a hypervolume above divided by it is the fraction of the exact front's that extraction reached"
