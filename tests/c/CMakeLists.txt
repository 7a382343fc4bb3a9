# cmocka suite for the public C ABI. The tests are plain C99, include only <mofb.h> and link
# only the shared library (mofb::mofb) and cmocka: they see exactly what a C user sees.

find_package(cmocka CONFIG QUIET)
if(cmocka_FOUND AND CMOCKA_LIBRARIES)
  set(MOFB_CMOCKA_INCLUDE_DIRS ${CMOCKA_INCLUDE_DIR})
  set(MOFB_CMOCKA_LIBRARIES ${CMOCKA_LIBRARIES})
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CMOCKA REQUIRED cmocka)
  set(MOFB_CMOCKA_INCLUDE_DIRS ${CMOCKA_INCLUDE_DIRS})
  set(MOFB_CMOCKA_LIBRARIES ${CMOCKA_LINK_LIBRARIES})
endif()

find_package(Threads REQUIRED)

# The C standard library's math part (sqrt, floor, ...) is a separate libm on most Unix
# systems; it is not a dependency of its own.
find_library(MOFB_LIBM m)
if(NOT MOFB_LIBM)
  set(MOFB_LIBM "")
endif()

# mofb_add_c_test(<name> [SOURCES <files>...] [ARGS <arguments>...] [LIBS <libraries>...])
# Builds tests/c/<name>.c (or the SOURCES given) as a C99 executable and registers it as the
# test c_<name>, run with ARGS. It links only the shared library and cmocka (plus libm and the
# LIBS given), so it sees exactly what a C user of <mofb.h> sees.
function(mofb_add_c_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;ARGS;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    set(ARG_SOURCES ${name}.c)
  endif()
  list(TRANSFORM ARG_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  add_executable(c_${name} ${ARG_SOURCES})
  set_target_properties(c_${name} PROPERTIES
    C_STANDARD 99
    C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF
    OUTPUT_NAME ${name})
  target_compile_options(c_${name} PRIVATE -Wall -Wextra -pedantic)
  target_include_directories(c_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                ${MOFB_CMOCKA_INCLUDE_DIRS})
  target_link_libraries(c_${name} PRIVATE mofb::mofb ${MOFB_CMOCKA_LIBRARIES} ${ARG_LIBS}
                        ${MOFB_LIBM})
  # The agents its fixtures cache (agent_fixture.h): emptied whenever the test is linked again,
  # which it is whenever the library changed, since a changed library would train them otherwise.
  set(agent_dir ${CMAKE_CURRENT_BINARY_DIR}/agents/${name})
  target_compile_definitions(c_${name} PRIVATE MOFB_TEST_AGENT_DIR="${agent_dir}")
  add_custom_command(TARGET c_${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${agent_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${agent_dir}
    VERBATIM)
  add_test(NAME c_${name} COMMAND c_${name} ${ARG_ARGS})
  set_tests_properties(c_${name} PROPERTIES ENVIRONMENT "MALLOC_CHECK_=3")
endfunction()

mofb_add_c_test(test_errors LIBS Threads::Threads)
mofb_add_c_test(test_env_api)
mofb_add_c_test(test_custom_env)
mofb_add_c_test(test_custom_env_bounds)
mofb_add_c_test(test_custom_env_batch)
mofb_add_c_test(test_continuous_env)
mofb_add_c_test(test_continuous_agent)

# Plugins for the registry test (mofb/sys/plugin.h), in a directory of their own that the test
# names in MOFB_PLUGIN_PATH: one that registers an environment, one whose entry point fails, and
# one whose dependency is nowhere on the loader's path (as the MuJoCo plugin without libmujoco).
set(MOFB_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/test-plugins)
add_library(mofb_test_missing_dependency SHARED plugins/missing_dependency.c)
set_target_properties(mofb_test_missing_dependency PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test-plugin-deps)
foreach(plugin walk failing missing)
  add_library(mofb_test_plugin_${plugin} MODULE plugins/${plugin}_plugin.c)
  set_target_properties(mofb_test_plugin_${plugin} PROPERTIES
    OUTPUT_NAME mofb-${plugin} PREFIX lib LIBRARY_OUTPUT_DIRECTORY ${MOFB_TEST_PLUGIN_DIR}
    C_VISIBILITY_PRESET hidden SKIP_BUILD_RPATH ON)
  target_link_libraries(mofb_test_plugin_${plugin} PRIVATE mofb::mofb)
endforeach()
target_link_libraries(mofb_test_plugin_missing PRIVATE mofb_test_missing_dependency)
mofb_add_c_test(test_env_registry ARGS ${MOFB_TEST_PLUGIN_DIR})
add_dependencies(c_test_env_registry mofb_test_plugin_walk mofb_test_plugin_failing
                 mofb_test_plugin_missing)
mofb_add_c_test(test_pareto_api)
mofb_add_c_test(test_agent_api)
mofb_add_c_test(test_extract_api)
mofb_add_c_test(test_crash_safety)
mofb_add_c_test(test_resource_limits)
mofb_add_c_test(test_shard_api)
mofb_add_c_test(test_concurrency LIBS Threads::Threads)

# The misuse battery: one executable, one file per public header (tests/c/misuse/). It reads
# the linker version script to fail when an exported function has no misuse case.
mofb_add_c_test(test_misuse
  SOURCES misuse/misuse_main.c misuse/misuse_fixtures.c misuse/misuse_errors.c
          misuse/misuse_env.c misuse/misuse_pareto.c misuse/misuse_agent.c misuse/misuse_job.c
  ARGS ${PROJECT_SOURCE_DIR}/src/libmofb.map)

# The two long C tests start first under `ctest --parallel` (seconds on a loaded 2-core VM;
# tests/cpp/CMakeLists.txt says why).
set_tests_properties(c_test_extract_api PROPERTIES COST 225)
set_tests_properties(c_test_crash_safety PROPERTIES COST 130)
