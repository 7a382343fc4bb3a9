# libFuzzer targets (clang; the library built with -fsanitize=fuzzer-no-link, its coverage for
# libFuzzer, src/CMakeLists.txt; see scripts/test-sanitizers.sh). ctest replays each committed corpus, then fuzzes each target for
# a short time from a fixed seed; bench/fuzz.sh runs them for minutes.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MOFB_BUILD_FUZZERS needs clang (CC=clang CXX=clang++)")
endif()
set(MOFB_FUZZ_SECONDS 15 CACHE STRING "How long ctest fuzzes each target")
foreach(target fuzz_checkpoint_load fuzz_c_api)
  add_executable(${target} ${target}.c)
  target_link_libraries(${target} PRIVATE mofb::mofb)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  add_test(NAME ${target}_corpus COMMAND ${target} -runs=0 ${corpus})
  # New inputs go to a scratch directory: the committed corpus only changes on purpose.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/new-${target})
  add_test(NAME ${target}_fuzz
    COMMAND ${target} -seed=1 -max_total_time=${MOFB_FUZZ_SECONDS} -max_len=32768 -print_final_stats=1
            ${CMAKE_CURRENT_BINARY_DIR}/new-${target} ${corpus})
endforeach()
