#!/usr/bin/env bash
# Runs each libFuzzer target for a while from a fixed seed and prints executions, coverage and
# crashes per target. Needs the sanitizer build (scripts/test-sanitizers.sh asan makes it).
#   bench/fuzz.sh [seconds per target, default 300] [build dir, default build-asan]
# New inputs go to <build>/tests/fuzz/new-<target>; a crash is written to <build>/fuzz-crashes/
# and makes the script fail: turn it into a regression test by adding it to
# tests/fuzz/corpus/<target>/ once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
build=${2:-build-asan}
crashes=$build/fuzz-crashes
mkdir -p "$crashes"
status=0
printf '%-22s %8s %12s %10s %8s %8s %8s\n' target seconds executions "exec/s" cov ft crashes
for target in fuzz_checkpoint_load fuzz_c_api; do
  exe=$build/tests/fuzz/$target
  [ -x "$exe" ] || { echo "missing $exe: run scripts/test-sanitizers.sh asan first"; exit 1; }
  scratch=$build/tests/fuzz/new-$target
  mkdir -p "$scratch"
  log=$build/fuzz-$target.log
  set +e
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  LSAN_OPTIONS=suppressions=$PWD/tests/sanitizers/lsan.supp \
    "$exe" -seed=1 -max_total_time="$seconds" -max_len=32768 -print_final_stats=1 \
      -artifact_prefix="$crashes/$target-" "$scratch" "tests/fuzz/corpus/$target" > "$log" 2>&1
  rc=$?
  set -e
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "$last")
  found=$(ls "$crashes" | grep -c "^$target-" || true)
  printf '%-22s %8s %12s %10s %8s %8s %8s\n' "$target" "$seconds" "${execs:-?}" "${rate:-?}" \
    "${cov:-?}" "${ft:-?}" "$found"
  if [ "$rc" -ne 0 ]; then
    status=1
    grep -E "ERROR|SUMMARY|runtime error" "$log" | head -5
  fi
done
exit $status
