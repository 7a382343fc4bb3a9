#!/usr/bin/env bash
# The FB speed benchmark of bench/README.md: the FP32 limit (register-only FMA loops), libmofb updates/s at (a) and (b) and
# whole-loop env steps/s, the same computation in PyTorch, and one table with the ratios.
#
# Usage: bench/run_fb_speed.sh [name=value ...]
#   name=value pairs are passed to both mofb_bench_fb_updates and torch_fb_update.py
#   (e.g. seconds=5 reps=3 loop_steps=4000, or whole-loop overrides such as z_dim=64).
# Environment:
#   BUILD_DIR=/tmp/bench-build   where the portable build lives (configured and built here
#                                unless SKIP_BUILD=1; RelWithDebInfo, no -march flags)
#   ONLY=a,b,loop                which parts to run
#   SKIP_TORCH=1                 libmofb only
#   LOG_DIR=<dir>                keep the raw outputs there (default: a temp dir, printed)
#
# The PyTorch side runs with Debian's /usr/bin/python3 and python3-torch, libblas.so.3 pointing
# at OpenBLAS (update-alternatives), glibc malloc tuned for large allocations and
# OMP_WAIT_POLICY=PASSIVE, 2 threads: the fair setup of bench/README.md, "The PyTorch anchor".
# This script never sets OPENBLAS_CORETYPE or OPENBLAS_L2_SIZE: OpenBLAS picks its kernels as it
# would for a user (both values are printed if the caller's environment has them).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-/tmp/bench-build}"
ONLY="${ONLY:-a,b,loop}"
LOG_DIR="${LOG_DIR:-$(mktemp -d /tmp/fb_speed.XXXXXX)}"
mkdir -p "$LOG_DIR"
PY=/usr/bin/python3

if [[ "${SKIP_BUILD:-0}" != 1 ]]; then
  cmake -S "$repo" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  make -C "$BUILD_DIR" -j2 mofb_bench_gemm_peak mofb_bench_fb_updates >/dev/null
fi
gemm="$BUILD_DIR/bench/mofb_bench_gemm_peak"
fbu="$BUILD_DIR/bench/mofb_bench_fb_updates"

load() { uptime | sed 's/.*load average: //'; }
busy_jiffies() { awk '/^cpu /{print $2 + $3 + $4 + $7 + $8 + $9}' /proc/stat; }

# measure NAME LOG CMD...: runs CMD with its output shown and kept in LOG, then appends to
# $LOG_DIR/others.txt how many CPUs OTHER processes kept busy meanwhile (all CPU time the
# machine spent, from /proc/stat, minus CMD's own user + system time, over the wall time):
# the load average cannot tell, since it counts the benchmark's own threads.
measure() {
  local name="$1" log="$2"
  shift 2
  local b0 b1 t
  b0="$(busy_jiffies)"
  /usr/bin/time -f "%e %U %S" -o "$LOG_DIR/time.$name" "$@" | tee "$log"
  b1="$(busy_jiffies)"
  read -r -a t <"$LOG_DIR/time.$name"
  awk -v n="$name" -v b="$((b1 - b0))" -v hz="$(getconf CLK_TCK)" -v e="${t[0]}" -v u="${t[1]}" -v s="${t[2]}" \
    'BEGIN { o = (b / hz - u - s) / e; if (o < 0) o = 0; printf "OTHERS %s cpus=%.2f wall=%.1f own_cpu=%.1f\n", n, o, e, u + s }' |
    tee -a "$LOG_DIR/others.txt"
}

echo "=== machine ==="
echo "cpu:      $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) logical CPUs, $(lscpu | sed -n 's/^Core(s) per socket: *//p') cores/socket, $(lscpu | sed -n 's/^Thread(s) per core: *//p') thread(s)/core"
echo "isa:      $(grep -o -w -E 'avx2|fma|avx512f' /proc/cpuinfo | sort -u | tr '\n' ' ')"
echo "kernel:   $(uname -r)"
build_type="$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$BUILD_DIR/CMakeCache.txt")"
flags_var="CMAKE_CXX_FLAGS_$(echo "$build_type" | tr '[:lower:]' '[:upper:]')"
cxx_flags="$(sed -n 's/^CMAKE_CXX_FLAGS:STRING=//p' "$BUILD_DIR/CMakeCache.txt") $(sed -n "s/^$flags_var:STRING=//p" "$BUILD_DIR/CMakeCache.txt")"
echo "build:    $BUILD_DIR, CMAKE_BUILD_TYPE=$build_type, CXX flags: $cxx_flags"
portable="portable, no -march"
if echo "$cxx_flags" | grep -q -- '-march'; then
  portable="NOT the portable build (-march)"
  echo "WARNING:  the build has -march flags: not the portable build"
fi
echo "compiler: $(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt") $(c++ -dumpfullversion 2>/dev/null || true)"
echo "openblas: $(dpkg-query -W -f='${Version}' libopenblas0-pthread 2>/dev/null || echo '?') (libopenblas0-pthread);" \
  "OPENBLAS_CORETYPE=${OPENBLAS_CORETYPE:-(unset)} OPENBLAS_L2_SIZE=${OPENBLAS_L2_SIZE:-(unset)} OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-(unset)} (inherited, not changed here)"
echo "torch:    $(dpkg-query -W -f='${Version}' python3-torch 2>/dev/null || echo 'not installed') (python3-torch), libblas.so.3 -> $(readlink -f /lib/x86_64-linux-gnu/libblas.so.3)"
echo "logs:     $LOG_DIR"
echo "load average at start: $(load)"
: >"$LOG_DIR/others.txt"
: >"$LOG_DIR/libmofb.txt"
: >"$LOG_DIR/torch.txt"

if [[ "${SKIP_TORCH:-0}" != 1 ]]; then
  blas="$(readlink -f /lib/x86_64-linux-gnu/libblas.so.3)"
  if [[ "$blas" != *openblas* ]]; then
    echo "libblas.so.3 is $blas, not OpenBLAS: select it first (bench/README.md), e.g." >&2
    echo "  update-alternatives --set libblas.so.3-x86_64-linux-gnu /usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3" >&2
    exit 1
  fi
fi

echo
echo "=== the limit (register-only FMA loops) and the GEMM seam === load average $(load)"
measure gemm "$LOG_DIR/gemm_peak.txt" "$gemm"
peak1="$(sed -n 's/^peak threads=1 gflops=\([0-9.]*\).*/\1/p' "$LOG_DIR/gemm_peak.txt")"
peak2="$(sed -n 's/^peak threads=2 gflops=\([0-9.]*\).*/\1/p' "$LOG_DIR/gemm_peak.txt")"

# Each part runs in libmofb and then at once in PyTorch, so both see the same machine.
for part in ${ONLY//,/ }; do
  echo
  echo "=== ($part) libmofb === load average $(load)"
  measure "libmofb_$part" "$LOG_DIR/libmofb_$part.txt" "$fbu" "peak1=$peak1" "peak2=$peak2" "only=$part" "$@"
  cat "$LOG_DIR/libmofb_$part.txt" >>"$LOG_DIR/libmofb.txt"
  if [[ "${SKIP_TORCH:-0}" != 1 ]]; then
    echo
    echo "=== ($part) PyTorch === load average $(load)"
    measure "torch_$part" "$LOG_DIR/torch_$part.txt" env MALLOC_MMAP_THRESHOLD_=33554432 \
      MALLOC_TRIM_THRESHOLD_=4294967296 MALLOC_TOP_PAD_=268435456 OMP_WAIT_POLICY=PASSIVE \
      "$PY" "$here/torch_fb_update.py" threads=2 "only=$part" "$@"
    cat "$LOG_DIR/torch_$part.txt" >>"$LOG_DIR/torch.txt"
  fi
done

echo
echo "=== summary ==="
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores ($(grep -o -w -m1 avx512f /proc/cpuinfo || echo no-avx512)), OpenBLAS core ${OPENBLAS_CORETYPE:-auto}; build $build_type, $portable (CXX flags:$cxx_flags); $(date -u '+%Y-%m-%d %H:%M UTC')"
awk -v peak1="$peak1" -v peak2="$peak2" '
  function field(line, key,   n, parts, i, kv) {
    n = split(line, parts, " ")
    for (i = 1; i <= n; ++i) { split(parts[i], kv, "="); if (kv[1] == key) return kv[2] }
    return ""
  }
  /^OTHERS / { others[$2] = field($0, "cpus"); next }
  /^RESULT / {
    impl = (FILENAME ~ /torch/) ? "torch" : "libmofb"
    part = field($0, "part"); th = field($0, "threads")
    if (part == "loop") { loop[impl] = field($0, "env_steps_per_s"); loopw[impl] = field($0, "with_warmup_env_steps_per_s") }
    else if (part == "matmul1024") { mm = field($0, "gflops"); if (mm > torch_mm + 0) torch_mm = mm }
    else { ups[impl, part, th] = field($0, "updates_per_s"); g = field($0, "gflop_per_update"); if (g != "") gf[part] = g }
  }
  function r(x, y) { return (x != "" && y != "" && y > 0) ? sprintf("%.2fx", x / y) : "-" }
  function v(x, fmt) { return x == "" ? "-" : sprintf(fmt, x) }
  function o(name) { return (name in others) ? sprintf("%.2f", others[name]) : "-" }
  END {
    printf "FP32 limit (widest FMA unit, register-only loops): %.1f GFLOP/s 1 thread, %.1f GFLOP/s 2 threads (others busy %s CPUs); torch 1024^2 matmul %s GFLOP/s (best of its runs)\n\n", peak1, peak2, o("gemm"), v(torch_mm, "%.1f")
    fmt = "%-36s %12s %12s %12s %10s %10s %14s\n"
    printf fmt, "figure", "libmofb 1thr", "libmofb 2thr", "PyTorch 2thr", "ratio 1thr", "ratio 2thr", "others busy*"
    n = split("a b", parts, " ")
    for (i = 1; i <= n; ++i) {
      p = parts[i]
      if (ups["libmofb", p, 1] == "" && ups["torch", p, 2] == "") continue
      l1 = ups["libmofb", p, 1]; l2 = ups["libmofb", p, 2]; t2 = ups["torch", p, 2]
      label = (p == "a") ? "(a) H256 Hb256 d32 N256: updates/s" : "(b) H1024 Hb526 d50 N1024: updates/s"
      printf fmt, label, v(l1, "%.2f"), v(l2, "%.2f"), v(t2, "%.2f"), r(l1, t2), r(l2, t2), o("libmofb_" p) " / " o("torch_" p)
      printf fmt, sprintf("    GFLOP/s (%.3f GFLOP/update)", gf[p]), v(l1 == "" ? "" : l1 * gf[p], "%.1f"), v(l2 == "" ? "" : l2 * gf[p], "%.1f"), v(t2 == "" ? "" : t2 * gf[p], "%.1f"), "", "", ""
      printf fmt, "    share of the 1-thread limit", v(l1 == "" ? "" : 100 * l1 * gf[p] / peak1, "%.0f%%"), "", "", "", "", ""
      printf fmt, "    share of the 2-thread limit", v(l1 == "" ? "" : 100 * l1 * gf[p] / peak2, "%.0f%%"), v(l2 == "" ? "" : 100 * l2 * gf[p] / peak2, "%.0f%%"), v(t2 == "" ? "" : 100 * t2 * gf[p] / peak2, "%.0f%%"), "", "", ""
    }
    if (loop["libmofb"] != "" || loop["torch"] != "") {
      printf fmt, "whole loop env steps/s (learning)", v(loop["libmofb"], "%.1f"), "", v(loop["torch"], "%.1f"), r(loop["libmofb"], loop["torch"]), "", o("libmofb_loop") " / " o("torch_loop")
      printf fmt, "    incl. the random warm-up steps", v(loopw["libmofb"], "%.1f"), "", v(loopw["torch"], "%.1f"), r(loopw["libmofb"], loopw["torch"]), "", ""
    }
    printf "\n* CPUs kept busy by OTHER processes during the libmofb / PyTorch run (0 = quiet machine, 2 = both cores taken).\n"
    printf "targets: (a) >= 3x PyTorch with AVX-512 kernels; (b) >= 1.3x PyTorch and >= 75%% of the FP32 limit.\n"
    printf "libmofb's 1thr / 2thr columns are the agent's own thread count (mofb_agent_options.num_threads) over a\n"
    printf "single-threaded OpenBLAS; both give bit-identical results (src/core/util/parallel.h). The whole loop runs 2.\n"
  }' "$LOG_DIR/others.txt" "$LOG_DIR/libmofb.txt" "$LOG_DIR/torch.txt"
