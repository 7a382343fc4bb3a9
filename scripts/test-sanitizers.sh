#!/usr/bin/env bash
# The test suite under sanitizers, each in its own build directory:
#   build-asan  AddressSanitizer + UndefinedBehaviorSanitizer (leaks included): every ctest test
#               except those that check build artifacts rather than run code (the ABI gates
#               relink the objects, the install test installs them) and the Python suite (the
#               interpreter is not instrumented); plus the libFuzzer targets, their committed
#               corpora replayed and a short fuzzing run of each;
#   build-tsan  ThreadSanitizer, OpenMP through LLVM's libomp and its Archer tool (which tells
#               TSan about OpenMP's synchronisation), on the C tests of the thread rules:
#               concurrency, error state, agents, jobs, the misuse battery;
#   valgrind    memcheck on every C test of the normal build (scripts/build.sh first), but the
#               concurrency test (ThreadSanitizer covers it; valgrind serialises threads), as
#               many at once as there are CPUs.
# Every report fails the run. Usage: scripts/test-sanitizers.sh [asan] [tsan] [valgrind]
set -euo pipefail
cd "$(dirname "$0")/.."
stages=${*:-asan tsan valgrind}
jobs=$(nproc)
supp=$PWD/tests/sanitizers
# The long quality tests skip themselves (docs/hardening.md): instrumented, the longest would
# take over ten minutes, and shorter tests run the same code.
export MOFB_TEST_QUICK=1
# Tests run as many at once as there are CPUs: OpenMP threads wait passively instead of spinning
# on CPUs that other tests need (scripts/test.sh).
export OMP_WAIT_POLICY=passive

# Clang, at -O1: it compiles the Eigen-heavy core with sanitizers several times faster than
# GCC at -O2, and its libFuzzer runtime lets the same build hold the fuzz targets. Line tables
# only: the reports' stacks need functions, files and lines (inlined frames included), not the
# types and variables of full DWARF, which cost 13 % of fb_loss.cpp's compile time under ASan
# and make its object four times larger (so the two abidiff gates, which read those types, are
# not run on these builds; the normal build runs them). libFuzzer's coverage on the library
# alone (MOFB_BUILD_FUZZERS), for the same reason: compile time. (The core, its tests and the
# tools compile in unity batches here as in every build: MOFB_UNITY_BUILD, CMakeLists.txt.)
configure() {  # configure DIR ARGS...
  local dir=$1
  shift
  CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DMOFB_BUILD_BENCH=OFF -DMOFB_BUILD_PYTHON=OFF -DMOFB_BUILD_MPI=OFF \
    -DMOFB_TESTS_DEBUG_INFO=OFF "$@" > "$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log"; exit 1; }
}

for stage in $stages; do
  case $stage in
    asan)
      echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
      configure build-asan -DMOFB_SANITIZE=address,undefined -DMOFB_BUILD_FUZZERS=ON
      cmake --build build-asan --parallel "$jobs"
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
      LSAN_OPTIONS=suppressions=$supp/lsan.supp:print_suppressions=0 \
      UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
        ctest --test-dir build-asan --output-on-failure --parallel "$jobs" \
          -E '^(abi_gate_catches_breaks|abi_abidiff_baseline(_1_1)?|install_prefix_c_and_python)$'
      ;;
    tsan)
      echo "== ThreadSanitizer (build-tsan)"
      # The library and the C tests of its thread rules: concurrency (shared agent, cancel
      # races, re-entrant callbacks), errors (per-thread messages), agents and jobs (their own
      # threads), the misuse battery (a held background run).
      tsan_tests=(c_test_concurrency c_test_errors c_test_agent_api c_test_extract_api c_test_misuse)
      configure build-tsan -DMOFB_SANITIZE=thread -DMOFB_BUILD_TOOLS=OFF -DMOFB_BUILD_EXAMPLES=OFF
      cmake --build build-tsan --parallel "$jobs" --target "${tsan_tests[@]}" canary_data_race
      # The rollouts' and products' OpenMP threads are LLVM's libomp, whose synchronisation
      # ThreadSanitizer learns from Archer, the OMPT tool next to it (libomp-14-dev).
      libomp=$(sed -n 's/^OpenMP_omp_LIBRARY:FILEPATH=//p' build-tsan/CMakeCache.txt)
      archer=$(dirname "$libomp")/libarcher.so
      [ -f "$archer" ] || { echo "tsan: no Archer next to $libomp (libomp-14-dev)"; exit 1; }
      OMP_TOOL_LIBRARIES=$archer \
      TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1:suppressions=$supp/tsan.supp \
        ctest --test-dir build-tsan --output-on-failure --parallel "$jobs" \
          -R "^($(IFS='|'; echo "${tsan_tests[*]}")|sanitizer_canary_data_race)\$"
      ;;
    valgrind)
      echo "== valgrind memcheck on the C tests (build)"
      [ -x build/tests/c/test_errors ] || scripts/build.sh > /dev/null
      # Every C test of the normal build, with its arguments as ctest runs it, but the
      # concurrency test (ThreadSanitizer covers it; valgrind serialises its threads).
      mapfile -t commands < <(ctest --test-dir build -N -V -R '^c_test_' -E '^c_test_concurrency$' |
                              sed -n 's/^[0-9]*: Test command: //p')
      [ ${#commands[@]} -gt 0 ] || { echo "valgrind: no C test found in build/"; exit 1; }
      # The longest under memcheck first (measured, docs/hardening.md "CI's time"), so that no
      # long test starts last while the other CPU idles; the rest keep ctest's order.
      slow_first=(test_agent_api test_extract_api test_continuous_agent test_crash_safety
                  test_shard_api test_custom_env_batch test_custom_env_bounds test_misuse)
      ordered=()
      for name in "${slow_first[@]}"; do
        for c in "${commands[@]}"; do [ "$(basename "${c%% *}")" != "$name" ] || ordered+=("$c"); done
      done
      for c in "${commands[@]}"; do
        [[ " ${slow_first[*]} " == *" $(basename "${c%% *}") "* ]] || ordered+=("$c")
      done
      commands=("${ordered[@]}")
      memcheck() {  # memcheck COMMAND...: one test under valgrind; its log is build/valgrind-NAME.log
        local name log start
        name=$(basename "$1")
        log=build/valgrind-$name.log
        start=$SECONDS
        # shellcheck disable=SC2054 # the commas are in the options' values
        local vg=(valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect
                  --show-leak-kinds=definite,indirect --quiet --log-file="$log")
        # Without --track-origins: memcheck reports every use of an uninitialised value either
        # way; the option only adds where each value came from (measured: 3 % of
        # test_custom_env_batch's time under memcheck, 13 % of test_shard_api's). A failing
        # test runs again with it, so that its report says.
        if "${vg[@]}" "$@" > "$log.out" 2>&1; then
          echo "valgrind $name: 0 errors ($((SECONDS - start)) s)"
        else
          echo "valgrind $name: FAILED; again with --track-origins=yes:"
          "${vg[@]}" --track-origins=yes "$@" > "$log.out" 2>&1
          cat "$log" "$log.out"; return 1
        fi
      }
      # The canary first: valgrind must report its invalid read, or this stage checks nothing.
      canary_status=0
      valgrind --error-exitcode=99 --quiet build/tests/sanitizers/canary_heap_overflow \
        > build/valgrind-canary.log 2>&1 || canary_status=$?
      if [ "$canary_status" -ne 99 ] || ! grep -q "Invalid read" build/valgrind-canary.log; then
        echo "valgrind: the canary's invalid read was not reported"; cat build/valgrind-canary.log
        exit 1
      fi
      echo "valgrind canary_heap_overflow: its invalid read reported, as it must be"
      export -f memcheck
      printf '%s\n' "${commands[@]}" | xargs -P "$jobs" -I{} bash -c 'memcheck {}' ||
        { echo "valgrind: reports above"; exit 1; }
      ;;
    *) echo "unknown stage $stage"; exit 2 ;;
  esac
done
echo "sanitizers: no reports"
