# Canaries: tiny programs with one deliberate bug each. Each sanitizer build runs the ones its
# sanitizers must catch, as tests that pass only when the report appears; the valgrind stage of
# scripts/test-sanitizers.sh runs canary_heap_overflow from the normal build. A stage whose
# canary is not reported is not checking anything, whatever its other tests say.
foreach(canary heap_overflow signed_overflow leak data_race)
  add_executable(canary_${canary} canaries/${canary}.c)
  set_target_properties(canary_${canary} PROPERTIES C_STANDARD 99)
endforeach()
find_package(Threads REQUIRED)
target_link_libraries(canary_data_race PRIVATE Threads::Threads)

function(mofb_add_canary_test canary report)
  add_test(NAME sanitizer_canary_${canary} COMMAND canary_${canary})
  # The exit status is ignored: the test passes when (and only when) the report is printed.
  # The runtimes exit with an error instead of aborting (ctest fails any test a signal ends).
  set_tests_properties(sanitizer_canary_${canary} PROPERTIES
    PASS_REGULAR_EXPRESSION "${report}"
    ENVIRONMENT "ASAN_OPTIONS=abort_on_error=0:detect_leaks=1;UBSAN_OPTIONS=halt_on_error=1:abort_on_error=0;TSAN_OPTIONS=halt_on_error=1:abort_on_error=0")
endfunction()

if(MOFB_SANITIZE MATCHES "address")
  mofb_add_canary_test(heap_overflow "AddressSanitizer: heap-buffer-overflow")
  mofb_add_canary_test(leak "LeakSanitizer: detected memory leaks")
endif()
if(MOFB_SANITIZE MATCHES "undefined")
  mofb_add_canary_test(signed_overflow "runtime error: signed integer overflow")
endif()
if(MOFB_SANITIZE MATCHES "thread")
  mofb_add_canary_test(data_race "ThreadSanitizer: data race")
endif()
