# The version header is generated from project(VERSION).
configure_file(${PROJECT_SOURCE_DIR}/include/mofb/version.h.in
               ${PROJECT_BINARY_DIR}/include/mofb/version.h @ONLY)

set(MOFB_PUBLIC_INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)

# --- The C++ core: knows nothing of the C ABI. Tests link these objects directly. ----------
# The front explorer's page, script and style, compiled into the library (core/extract/explorer.h).
set(MOFB_EXPLORER_ASSETS ${PROJECT_SOURCE_DIR}/web/explorer/explorer.html
    ${PROJECT_SOURCE_DIR}/web/explorer/explorer.js ${PROJECT_SOURCE_DIR}/web/explorer/explorer.css)
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/generated/explorer_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${PROJECT_BINARY_DIR}/generated/explorer_assets.cpp
          -DNAMESPACE=mofb::core::explorer_assets -DNAMES=page|script|style
          -DFILES=${PROJECT_SOURCE_DIR}/web/explorer/explorer.html|${PROJECT_SOURCE_DIR}/web/explorer/explorer.js|${PROJECT_SOURCE_DIR}/web/explorer/explorer.css
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  VERBATIM
  DEPENDS ${MOFB_EXPLORER_ASSETS} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the front explorer's page")

add_library(mofb_core OBJECT
  core/env/batch.cpp
  core/env/environment.cpp
  core/env/deep_sea_treasure.cpp
  core/env/fruit_tree.cpp
  core/env/fruit_tree_leaves.cpp
  core/env/four_room.cpp
  core/env/grid_front.cpp
  core/env/grid_world.cpp
  core/env/maze.cpp
  core/env/minecart.cpp
  core/env/mountain_car.cpp
  core/env/mountain_car_continuous.cpp
  core/env/resource_gathering.cpp
  core/env/registry.cpp
  core/env/reference_front.cpp
  core/pareto/dominance.cpp
  core/pareto/hypervolume.cpp
  core/pareto/indicators.cpp
  core/pareto/weights.cpp
  core/nn/gemm.cpp
  core/nn/kernels.cpp
  core/nn/kernels_baseline.cpp
  core/nn/kernels_avx2.cpp
  core/nn/kernels_avx512.cpp
  core/nn/mlp.cpp
  core/nn/mlp_forward.cpp
  core/nn/mlp_backward.cpp
  core/nn/adam.cpp
  core/nn/orthogonal.cpp
  core/fb/config.cpp
  core/fb/hyperparameters.cpp
  core/fb/encoder.cpp
  core/fb/fb_networks.cpp
  core/fb/fb_loss.cpp
  core/fb/replay_buffer.cpp
  core/fb/fb_agent.cpp
  core/fb/fb_agent_inputs.cpp
  core/fb/fb_collection.cpp
  core/fb/fb_batch.cpp
  core/fb/exploration_paths.cpp
  core/fb/goal_reaching.cpp
  core/fb/checkpoint.cpp
  core/actor/actor_config.cpp
  core/actor/actor_hyperparameters.cpp
  core/actor/actor_checkpoint.cpp
  core/actor/actor_networks.cpp
  core/actor/running_normalizer.cpp
  core/actor/transition_store.cpp
  core/actor/actor_agent.cpp
  core/actor/actor_update.cpp
  core/actor/actor_collection.cpp
  core/analysis/tabular_model.cpp
  core/analysis/fb_ground_truth.cpp
  core/analysis/waypoints.cpp
  core/util/blas_threads.cpp
  core/util/float32.cpp
  core/util/parallel.cpp
  core/extract/utility.cpp
  core/extract/candidates.cpp
  core/extract/latent_policies.cpp
  core/extract/rollouts.cpp
  core/extract/rollout_chunk.cpp
  core/extract/job_config.cpp
  core/extract/protocols.cpp
  core/extract/preferences.cpp
  core/extract/candidate_cache.cpp
  core/extract/selection.cpp
  core/extract/pipeline.cpp
  core/extract/pipeline_candidates.cpp
  core/extract/pipeline_estimate.cpp
  core/extract/pipeline_results.cpp
  core/extract/adaptive_search.cpp
  core/extract/waypoint_candidates.cpp
  core/extract/job.cpp
  core/extract/job_shard.cpp
  core/extract/names.cpp
  core/extract/report.cpp
  core/extract/explorer.cpp
  ${PROJECT_BINARY_DIR}/generated/explorer_assets.cpp
  core/extract/waypoints.cpp
  core/io/atomic_file.cpp
  core/io/safetensors.cpp
  core/io/safetensors_header.cpp
  core/io/safetensors_encode.cpp
  core/io/safetensors_decode.cpp
)
target_include_directories(mofb_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
# The element-wise kernels, once per instruction set (core/nn/kernels.h): vectorised at -O3,
# with no contraction into FMAs (so every ISA gives the same bits) and sqrt without errno.
set(MOFB_KERNEL_FLAGS -O3 -ffp-contract=off -fno-math-errno)
set_source_files_properties(core/nn/kernels_baseline.cpp PROPERTIES
  COMPILE_OPTIONS "${MOFB_KERNEL_FLAGS}")
set_source_files_properties(core/nn/kernels_avx2.cpp PROPERTIES
  COMPILE_OPTIONS "${MOFB_KERNEL_FLAGS};-mavx2")
set_source_files_properties(core/nn/kernels_avx512.cpp PROPERTIES
  COMPILE_OPTIONS "${MOFB_KERNEL_FLAGS};-mavx512f;-mavx512bw;-mavx512dq;-mavx512vl;-mprefer-vector-width=512")
# Eigen routes its large matrix products to OpenBLAS, which picks its kernels for the CPU at
# run time (Debian builds it with DYNAMIC_ARCH): the packaged library is fast on any x86-64
# without -march=native. Defined PUBLIC: every translation unit must agree (ODR).
target_link_libraries(mofb_core PUBLIC Eigen3::Eigen ${BLAS_LIBRARIES} ZLIB::ZLIB nlohmann_json::nlohmann_json)
target_compile_definitions(mofb_core PUBLIC EIGEN_USE_BLAS)
if(MOFB_GEMM_BACKEND STREQUAL "onednn")
  target_link_libraries(mofb_core PUBLIC mofb_dnnl)
  target_compile_definitions(mofb_core PRIVATE MOFB_WITH_ONEDNN)
endif()
# Training's chunked products run on OpenMP threads (util/parallel.h); without OpenMP the same
# chunks run one after another, with the same results.
if(MOFB_USE_OPENMP)
  target_link_libraries(mofb_core PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(mofb_core PRIVATE MOFB_USE_OPENMP)
endif()
target_compile_options(mofb_core PRIVATE -Wall -Wextra)
set_target_properties(mofb_core PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
mofb_unity_batches(mofb_core)  # MOFB_UNITY_BUILD, CMakeLists.txt
# libFuzzer's guidance (tests/fuzz/): coverage of the library's own code, which the fuzz targets
# drive. Only the library: the tests, tools and examples of the same build do without it (it
# made the core's compile under ASan 24 % longer, and every instrumented comparison slower).
if(MOFB_BUILD_FUZZERS)
  target_compile_options(mofb_core PRIVATE -fsanitize=fuzzer-no-link)
endif()

# --- The shared library: the C shims plus the core objects. ---------------------------------
set(MOFB_VERSION_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/libmofb.map)
add_library(mofb SHARED
  capi/status.cpp
  capi/version.cpp
  capi/env_api.cpp
  capi/callback_env.cpp
  capi/env_registry.cpp
  capi/pareto_api.cpp
  capi/agent_api.cpp
  capi/agent_params_api.cpp
  capi/agent_train_api.cpp
  capi/agent_query_api.cpp
  capi/agent_checkpoint_api.cpp
  capi/actor_agent_api.cpp
  capi/extract_api.cpp
  capi/extract_results_api.cpp
  capi/names_api.cpp
  capi/job_presets_api.cpp
  capi/shard_api.cpp
  $<TARGET_OBJECTS:mofb_core>
)
add_library(mofb::mofb ALIAS mofb)
target_include_directories(mofb
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mofb PRIVATE Eigen3::Eigen ${BLAS_LIBRARIES} ZLIB::ZLIB nlohmann_json::nlohmann_json)
if(MOFB_USE_OPENMP)
  target_link_libraries(mofb PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_definitions(mofb PRIVATE EIGEN_USE_BLAS)
if(MOFB_GEMM_BACKEND STREQUAL "onednn")
  target_link_libraries(mofb PRIVATE mofb_dnnl)
endif()
if(MOFB_BUILD_FUZZERS)
  target_compile_options(mofb PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(mofb PRIVATE -fsanitize=fuzzer-no-link)
endif()
target_compile_definitions(mofb PRIVATE MOFB_BUILDING_LIBRARY
  MOFB_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/mofb/plugins")
target_link_libraries(mofb PRIVATE ${CMAKE_DL_LIBS})  # the plugin loader's dlopen
target_compile_options(mofb PRIVATE -Wall -Wextra)
target_link_options(mofb PRIVATE
  LINKER:--version-script=${MOFB_VERSION_SCRIPT})
# Every symbol the library needs must resolve at link time. (Not with sanitizers: clang leaves
# their runtime to the executable, so a sanitized shared library has undefined __asan_* names.)
if(NOT MOFB_SANITIZE)
  target_link_options(mofb PRIVATE LINKER:--no-undefined)
endif()
set_target_properties(mofb PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${MOFB_SOVERSION}
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LINK_DEPENDS ${MOFB_VERSION_SCRIPT})
