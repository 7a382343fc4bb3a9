#!/usr/bin/env bash
# One measurement window for bench/README.md ("Training at the machine's limit"): the machine's
# limit, then libmofb's updates/s at (a) and (b) (FP32 and BF16 products), the whole pretraining
# loop, and the PyTorch anchor with OpenBLAS's AVX-512 kernels, one after another, so that the
# ratios come from the same minutes of a shared VM whose speed drifts. With a second build
# directory (a checkout of an older commit, built with scripts/build.sh or cmake + make
# mofb_bench_fb_updates), its figures are measured in the same window for a before/after.
#
# Usage: bench/speed_window.sh [BUILD_DIR=build] [BEFORE_BUILD_DIR]
# The PyTorch lines need Debian's python3-torch (apt-get install -y python3-torch); the
# environment's OPENBLAS_* settings are left alone except for PyTorch's own process, which is
# given OPENBLAS_CORETYPE=SkylakeX (the AVX-512 kernels) as the issue's anchor was.
set -u
cd "$(dirname "$0")/.."
after=${1:-build}/bench
before=${2:+$2/bench}
limit() { "$after/mofb_bench_gemm_peak" 0.3 3 | grep -E "^(limit|peak)"; }
updates() {  # BIN_DIR [key=value...]
  local dir=$1
  shift
  "$dir/mofb_bench_fb_updates" only=a,b seconds=4 reps=3 threads=1,2 "$@" | grep RESULT
}
loop() {  # BIN_DIR [key=value...]
  local dir=$1
  shift
  "$dir/mofb_bench_fb_updates" only=loop loop_steps=4000 loop_reps=3 "$@" | grep RESULT
}
torch() { OPENBLAS_CORETYPE=SkylakeX /usr/bin/python3 bench/torch_fb_update.py "$@" | grep RESULT; }

echo "== $(date -u +%FT%TZ) $(uptime)"
echo "== limit (start)"
limit
if [ -n "$before" ]; then
  echo "== before: (a), (b)"
  updates "$before"
fi
echo "== (a), (b), FP32 products"
updates "$after"
echo "== (a), (b), BF16 products"
updates "$after" bf16_products=1
if /usr/bin/python3 -c 'import torch' 2>/dev/null; then
  echo "== PyTorch, AVX-512 kernels: (a), (b)"
  torch only=a,b seconds=4 reps=3
fi
echo "== limit (middle)"
limit | grep ^peak
if [ -n "$before" ]; then
  echo "== before: whole loop, 2 threads"
  loop "$before"
fi
echo "== whole loop, 2 threads"
loop "$after"
echo "== whole loop, 1 thread"
loop "$after" loop_threads=1
echo "== whole loop, 1 thread, BF16 products"
loop "$after" loop_threads=1 bf16_products=1
if /usr/bin/python3 -c 'import torch' 2>/dev/null; then
  echo "== PyTorch, AVX-512 kernels: whole loop"
  torch only=loop loop_steps=4000 loop_reps=3
fi
echo "== limit (end)"
limit | grep ^peak
echo "== $(date -u +%FT%TZ)"
