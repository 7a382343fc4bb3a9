#!/usr/bin/env bash
# The main job: builds libmofb and shows what it knows about its benchmark environments —
# the built-in environments and their reference Pareto fronts, with hypervolume ceilings.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MOFB_BUILD_DIR:-build}
scripts/build.sh > /dev/null
mofb="$build_dir/tools/mofb/mofb"
"$mofb" version
echo
"$mofb" envs
for env in dst-convex dst-concave dst-mirrored; do
  echo
  "$mofb" front "$env" --gamma 0.99 --ref 0,-50
done
echo
"$mofb" front ftn-6 --objectives 2,3
echo
ftn6=$("$mofb" front ftn-6 --gamma 0.99 --ref -1,-1,-1,-1,-1,-1)
echo "$ftn6" | head -4
echo "  ... (64 leaves in all)"
echo "$ftn6" | tail -1
