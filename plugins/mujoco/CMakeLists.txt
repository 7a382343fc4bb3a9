# MO-MuJoCo tasks (mo-hopper-2d-v4, mo-halfcheetah-v4) on Debian 12's MuJoCo 2.2.2, with their
# models compiled in. Builds inside libmofb (add_subdirectory(plugins/mujoco)) or on its own:
#   cmake -S plugins/mujoco -B /tmp/mj-build && cmake --build /tmp/mj-build -j2
#   ctest --test-dir /tmp/mj-build
cmake_minimum_required(VERSION 3.16)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  project(mofb_mujoco LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
endif()
# The same switches as the top-level project's (no-ops there, where they already exist).
option(MOFB_BUILD_TESTS "Build the test suites" ON)
option(MOFB_BUILD_BENCH "Build the benchmark programs" ON)

# Debian's libmujoco-dev. Its target names /usr/include/libqhull_r/ as an include directory,
# which only libqhull-dev provides: CMake refuses the target without it.
find_package(mujoco 2.2.2 REQUIRED)

# Embeds `xml` as the EmbeddedModel `symbol` (src/embedded_models.h) and adds the generated
# source to `target`. The source is regenerated at build time whenever the XML changes.
function(mofb_embed_model target xml symbol)
  get_filename_component(file_name "${xml}" NAME)
  get_filename_component(stem "${xml}" NAME_WE)
  set(output "${CMAKE_CURRENT_BINARY_DIR}/embedded/${stem}_model.cpp")
  set(script "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_model.cmake")
  add_custom_command(
    OUTPUT "${output}"
    COMMAND "${CMAKE_COMMAND}" "-DMODEL=${xml}" "-DFILE_NAME=${file_name}"
            "-DSYMBOL=${symbol}" "-DOUTPUT=${output}" -P "${script}"
    DEPENDS "${xml}" "${script}" "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embedded_model.cpp.in"
    COMMENT "Embedding ${file_name}"
    VERBATIM)
  target_sources(${target} PRIVATE "${output}")
endfunction()

# The tasks: static and position-independent, for the shared plugin that links them.
add_library(mofb_mujoco_tasks STATIC
  src/half_cheetah.cpp
  src/hopper.cpp
  src/model_loading.cpp
  src/simulation.cpp
  src/tasks.cpp)
mofb_embed_model(mofb_mujoco_tasks "${CMAKE_CURRENT_SOURCE_DIR}/models/hopper.xml" kHopper)
mofb_embed_model(mofb_mujoco_tasks "${CMAKE_CURRENT_SOURCE_DIR}/models/half_cheetah.xml"
                 kHalfCheetah)
set_target_properties(mofb_mujoco_tasks PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(mofb_mujoco_tasks PUBLIC cxx_std_17)
# src/ is public: mujoco_task.h is the interface, and the tests read the tasks' internals.
target_include_directories(mofb_mujoco_tasks PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(mofb_mujoco_tasks PUBLIC mujoco::mujoco)
target_compile_options(mofb_mujoco_tasks PRIVATE -Wall -Wextra)

# The plugin libmofb loads (mofb/sys/plugin.h): libmofb-mujoco.so, a client of the public C API
# only. Inside the libmofb build it goes to <build>/plugins (MOFB_PLUGIN_PATH for the tests) and
# installs to <libdir>/mofb/plugins, where an installed libmofb looks.
if(TARGET mofb)
  add_library(mofb_mujoco_plugin MODULE src/plugin.cpp)
  set_target_properties(mofb_mujoco_plugin PROPERTIES
    OUTPUT_NAME mofb-mujoco
    LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/plugins"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(mofb_mujoco_plugin PRIVATE mofb::mofb mofb_mujoco_tasks)
  target_compile_options(mofb_mujoco_plugin PRIVATE -Wall -Wextra)
  # Every symbol must resolve at link time, as for libmofb (not with sanitizers, whose runtime
  # clang leaves to the executable).
  if(NOT MOFB_SANITIZE)
    target_link_options(mofb_mujoco_plugin PRIVATE LINKER:--no-undefined)
  endif()
  install(TARGETS mofb_mujoco_plugin LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/mofb/plugins"
          COMPONENT mujoco)
endif()

if(MOFB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOFB_BUILD_BENCH)
  add_executable(mofb_bench_mujoco_task_speed bench/task_speed.cpp)
  target_link_libraries(mofb_bench_mujoco_task_speed PRIVATE mofb_mujoco_tasks)
  target_compile_options(mofb_bench_mujoco_task_speed PRIVATE -Wall -Wextra)
endif()
