cmake_minimum_required(VERSION 3.16)

# The project version is the single source of truth for every version number: the generated
# <mofb/version.h>, the shared library's file name, pkg-config and the CMake package.
project(mofb VERSION 1.2.0 DESCRIPTION "Zero-shot multi-objective RL with Forward-Backward agents"
        LANGUAGES C CXX)

# The ABI number (libmofb.so.N). Bumped only on an incompatible ABI change; see
# docs/api-stability.md.
set(MOFB_SOVERSION 1)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Optimised and with debug info: the ABI tools need DWARF.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MOFB_BUILD_TESTS "Build the test suites" ON)
option(MOFB_BUILD_TOOLS "Build the mofb command-line tool" ON)
option(MOFB_BUILD_EXAMPLES "Build the examples" ON)
option(MOFB_BUILD_BENCH "Build the benchmark programs" ON)
option(MOFB_BUILD_PYTHON "Build the Python bindings (SWIG, numpy)" ON)
set(MOFB_BUILD_MPI AUTO CACHE STRING
    "Build the MPI driver mofb-mpi: AUTO (when MPI is found), ON (MPI required) or OFF")
# Debug information for the programs no package ships (tests, examples, benchmarks): about half
# of their compile time is the DWARF of Eigen's templates (a core test file: 28 s with -g, 14 s
# without). The library, the tools and the bindings keep it whatever this says: the ABI gate
# reads the library's DWARF, sanitizer and valgrind reports need its lines, and the package
# build (which ships the DWARF in -dbgsym packages) then takes every object it compiles from
# scripts/test.sh's build through ccache. scripts/test.sh turns it off.
option(MOFB_TESTS_DEBUG_INFO "Compile the tests, examples and benchmarks with debug information" ON)
# Unity batches (CMake's UNITY_BUILD) for the targets whose files share heavy headers: Eigen in
# the core and its tests, CLI11 and nlohmann-json in the tools. A batch parses those headers, and
# compiles the template code they instantiate, once instead of once per file: measured on
# 2 cores, scripts/test.sh's build without ccache took 295 s instead of 513 s (591 s of
# compiler time instead of 1,032 s; docs/hardening.md, "CI's time").
# Every build of the project uses it (scripts/, the sanitizer and the package builds), so that
# ccache gives the package build the objects of the test build. The C layer (src/capi) is never
# batched: tests/abi recompiles its files one by one. OFF rebuilds one edited file alone, for
# quicker edit-compile cycles. CI does not build OFF (a TSan build without batches took 141 s
# instead of 86-95 s), so a file that no longer compiles on its own, for want of an #include
# that its batch supplies, shows first in an OFF build.
option(MOFB_UNITY_BUILD "Compile the core, its tests and the tools in unity batches" ON)
function(mofb_unity_batches)
  if(MOFB_UNITY_BUILD)
    set_target_properties(${ARGN} PROPERTIES UNITY_BUILD ON)
  endif()
endfunction()
option(MOFB_BUILD_FUZZERS "Build the libFuzzer targets, and the library with their coverage (clang, with MOFB_SANITIZE)" OFF)
set(MOFB_SANITIZE "" CACHE STRING
    "Sanitizers for every target, e.g. address,undefined or thread (scripts/test-sanitizers.sh)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# compile_commands.json: tests/abi relinks the library from its objects to break it on purpose.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)

if(MOFB_SANITIZE)
  # Every report is an error: no recovery, so a test fails at the first one.
  add_compile_options(-fsanitize=${MOFB_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MOFB_SANITIZE})
  if(CMAKE_C_COMPILER_ID MATCHES "Clang")
    # C programs linking the C++ library need the C++ parts of the sanitizer runtimes too.
    add_link_options($<$<LINK_LANGUAGE:C>:-fsanitize-link-c++-runtime> $<$<LINK_LANGUAGE:C>:-lstdc++>)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
# The GEMM backend of training and inference (src/core/nn/gemm.h): oneDNN picks AVX-512 or AVX2
# kernels by the CPU at run time and was measured about twice as fast as OpenBLAS's AVX2 kernels
# at the update's shapes (bench/README.md); "openblas" builds the 1.x path alone.
set(MOFB_GEMM_BACKEND "onednn" CACHE STRING "GEMM backend: onednn or openblas")
set_property(CACHE MOFB_GEMM_BACKEND PROPERTY STRINGS onednn openblas)
if(MOFB_GEMM_BACKEND STREQUAL "onednn")
  # Debian's libdnnl-dev. Found by hand: its CMake package insists on OpenCL's headers, which
  # the CPU GEMM this library calls does not use.
  find_path(MOFB_DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.h REQUIRED)
  find_library(MOFB_DNNL_LIBRARY NAMES dnnl REQUIRED)
  add_library(mofb_dnnl INTERFACE IMPORTED)
  set_target_properties(mofb_dnnl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${MOFB_DNNL_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${MOFB_DNNL_LIBRARY}")
elseif(NOT MOFB_GEMM_BACKEND STREQUAL "openblas")
  message(FATAL_ERROR "MOFB_GEMM_BACKEND is '${MOFB_GEMM_BACKEND}': expected onednn or openblas")
endif()
option(MOFB_USE_OPENMP "Run training's chunked products on OpenMP threads" ON)
if(MOFB_USE_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()
find_package(ZLIB REQUIRED)                 # CRC-32 of checkpoint data
find_package(nlohmann_json 3.2 REQUIRED)    # checkpoint headers and the CLI's JSON

add_subdirectory(src)
include(cmake/install.cmake)
# The MO-MuJoCo environments (plugins/mujoco): their own plugin library on Debian's MuJoCo 2.2.2,
# so that libmofb itself never depends on MuJoCo.
set(MOFB_BUILD_MUJOCO AUTO CACHE STRING
    "Build the MuJoCo environment plugin: AUTO (when libmujoco-dev is found), ON or OFF")
if(MOFB_BUILD_MUJOCO STREQUAL "AUTO")
  find_package(mujoco 2.2.2 QUIET)
  if(mujoco_FOUND)
    add_subdirectory(plugins/mujoco)
  else()
    message(STATUS "MuJoCo plugin not built: libmujoco-dev (and libqhull-dev) not found")
  endif()
elseif(MOFB_BUILD_MUJOCO)
  add_subdirectory(plugins/mujoco)
endif()
if(MOFB_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(MOFB_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(NOT MOFB_TESTS_DEBUG_INFO)
  # Directories added from here on; the shipped targets above keep -g.
  add_compile_options(-g0)
endif()
if(MOFB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MOFB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MOFB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
