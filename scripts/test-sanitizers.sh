#!/usr/bin/env bash
# The test suite under sanitizers, each in its own build directory:
#   build-asan  AddressSanitizer + UndefinedBehaviorSanitizer (leaks included): every ctest test
#               except those that check build artifacts rather than run code (the ABI gates
#               relink the objects, the install test installs them) and the Python suite (the
#               interpreter is not instrumented); plus the libFuzzer targets, their committed
#               corpora replayed and a short fuzzing run of each;
#   build-tsan  ThreadSanitizer (OpenMP off: libgomp is not instrumented and its barriers look
#               like races) on the concurrency, error-state, extraction and agent tests;
#   valgrind    memcheck on the C tests in the normal build (scripts/build.sh first), but the
#               concurrency test (ThreadSanitizer covers it; valgrind serialises threads).
# Every report fails the run. Usage: scripts/test-sanitizers.sh [asan] [tsan] [valgrind]
set -euo pipefail
cd "$(dirname "$0")/.."
stages=${*:-asan tsan valgrind}
jobs=$(nproc)
supp=$PWD/tests/sanitizers
# The two long quality tests (20,000 and 10,000 training steps) skip themselves: instrumented,
# each would take over ten minutes, and shorter tests run the same code.
export MOFB_TEST_QUICK=1

# Clang, at -O1: it compiles the Eigen-heavy core with sanitizers several times faster than
# GCC at -O2, and its libFuzzer runtime lets the same build hold the fuzz targets.
configure() {  # configure DIR ARGS...
  local dir=$1
  shift
  CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DMOFB_BUILD_BENCH=OFF -DMOFB_BUILD_PYTHON=OFF "$@" > "$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log"; exit 1; }
}

for stage in $stages; do
  case $stage in
    asan)
      echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
      configure build-asan -DMOFB_SANITIZE=address,undefined,fuzzer-no-link -DMOFB_BUILD_FUZZERS=ON
      cmake --build build-asan --parallel "$jobs"
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
      LSAN_OPTIONS=suppressions=$supp/lsan.supp:print_suppressions=0 \
      UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
        ctest --test-dir build-asan --output-on-failure --parallel "$jobs" \
          -E '^(abi_gate_catches_breaks|abi_abidiff_baseline|install_prefix_c_and_python)$'
      ;;
    tsan)
      echo "== ThreadSanitizer (build-tsan)"
      configure build-tsan -DMOFB_SANITIZE=thread -DMOFB_USE_OPENMP=OFF -DMOFB_BUILD_TOOLS=OFF \
        -DMOFB_BUILD_EXAMPLES=OFF
      cmake --build build-tsan --parallel "$jobs" --target c_test_concurrency c_test_errors \
        c_test_extract_api c_test_agent_api mofb_core_tests
      TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp \
        ctest --test-dir build-tsan --output-on-failure --parallel "$jobs" \
          -R '^(c_test_concurrency|c_test_errors|c_test_extract_api|c_test_agent_api|core\.(ExtractionJob|FbDeterminism|AtomicFile)\..*)$'
      ;;
    valgrind)
      echo "== valgrind memcheck on the C tests (build)"
      [ -x build/tests/c/test_errors ] || scripts/build.sh > /dev/null
      # (test_concurrency runs under ThreadSanitizer instead: valgrind serialises its threads.)
      for t in test_errors test_env_api test_custom_env test_pareto_api test_agent_api \
               test_resource_limits test_extract_api test_crash_safety; do
        log=build/valgrind-$t.log
        if valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
             --show-leak-kinds=definite,indirect --track-origins=yes --quiet \
             --log-file="$log" "build/tests/c/$t" > /dev/null 2>&1; then
          echo "valgrind $t: 0 errors"
        else
          echo "valgrind $t: FAILED"; cat "$log"; exit 1
        fi
      done
      ;;
    *) echo "unknown stage $stage"; exit 2 ;;
  esac
done
echo "sanitizers: no reports"
