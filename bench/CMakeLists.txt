# Benchmarks: programs that print figures (not tests). Clients of the public API.
add_executable(mofb_bench_hypervolume hypervolume.c)
target_link_libraries(mofb_bench_hypervolume PRIVATE mofb::mofb m)
target_compile_options(mofb_bench_hypervolume PRIVATE -Wall -Wextra)

# Speed of FB training (bench/README.md): the sgemm peak through Eigen + OpenBLAS, and
# updates/s, GFLOP/s and whole-loop env steps/s of the FB agent. Both link the core so they
# use the library's own product path (EIGEN_USE_BLAS).
add_executable(mofb_bench_gemm_peak gemm_peak.cpp)
target_link_libraries(mofb_bench_gemm_peak PRIVATE mofb_core)
target_compile_options(mofb_bench_gemm_peak PRIVATE -Wall -Wextra)
add_executable(mofb_bench_fb_updates fb_updates.cpp)
target_link_libraries(mofb_bench_fb_updates PRIVATE mofb_core)
target_compile_options(mofb_bench_fb_updates PRIVATE -Wall -Wextra)

# The cost of the alternative: one tabular Q-learning policy per weight (docs/RESULTS.md).
add_executable(mofb_bench_scalarised_baseline scalarised_baseline.c)
target_link_libraries(mofb_bench_scalarised_baseline PRIVATE mofb::mofb m)
target_compile_options(mofb_bench_scalarised_baseline PRIVATE -Wall -Wextra)

# The learner against the exact answer on small deterministic environments: goal reaching,
# exact planning on the implied reward, and the learned against the exact successor measure
# per goal and per distance, and coverage (docs/fb-training.md). Links the core directly: it
# reads the replay buffer and the networks, which the public API does not expose.
add_executable(mofb_bench_fb_ground_truth fb_ground_truth.cpp)
target_link_libraries(mofb_bench_fb_ground_truth PRIVATE mofb_core)
target_compile_options(mofb_bench_fb_ground_truth PRIVATE -Wall -Wextra)

# The cost of one environment step on the rollouts' path (Environment::step and its checks).
add_executable(mofb_bench_env_steps env_steps.cpp)
target_link_libraries(mofb_bench_env_steps PRIVATE mofb_core)
target_compile_options(mofb_bench_env_steps PRIVATE -Wall -Wextra)

add_executable(mofb_bench_rollouts rollouts.cpp)
target_link_libraries(mofb_bench_rollouts PRIVATE mofb_core)
target_compile_options(mofb_bench_rollouts PRIVATE -Wall -Wextra)

# The libraries compared for the GEMM seam (bench/README.md, "The GEMM seam"): built only where
# oneDNN, BLIS (libblis-dev) and libxsmm (libxsmm-dev) are all installed; the library itself
# needs none but the backend it was configured with. OpenBLAS comes first on the link line:
# BLIS exports the BLAS names too, and sgemm_ must be OpenBLAS's.
find_path(MOFB_BLIS_INCLUDE_DIR blis.h PATH_SUFFIXES x86_64-linux-gnu/blis-openmp)
find_library(MOFB_BLIS_LIBRARY blis PATH_SUFFIXES blis-openmp)
find_library(MOFB_XSMM_LIBRARY NAMES libxsmm.a xsmm)
find_library(MOFB_XSMMEXT_LIBRARY NAMES libxsmmext.a xsmmext)
if(MOFB_BLIS_INCLUDE_DIR AND MOFB_BLIS_LIBRARY AND MOFB_XSMM_LIBRARY AND MOFB_XSMMEXT_LIBRARY AND MOFB_USE_OPENMP
   AND MOFB_GEMM_BACKEND STREQUAL "onednn")
  add_executable(mofb_bench_gemm_libraries gemm_libraries.cpp)
  target_include_directories(mofb_bench_gemm_libraries PRIVATE ${MOFB_BLIS_INCLUDE_DIR})
  target_link_libraries(mofb_bench_gemm_libraries PRIVATE ${MOFB_XSMM_LIBRARY}
    ${MOFB_XSMMEXT_LIBRARY} ${BLAS_LIBRARIES} mofb_dnnl ${MOFB_BLIS_LIBRARY} OpenMP::OpenMP_CXX
    ${CMAKE_DL_LIBS} pthread m)
  target_compile_options(mofb_bench_gemm_libraries PRIVATE -Wall -Wextra)
else()
  message(STATUS "mofb_bench_gemm_libraries not built: it needs libblis-dev, libxsmm-dev and OpenMP")
endif()

# The continuous FB agent (core/actor): pretraining speed and the front of its reward-latent
# policies next to the untrained control. Links the core (the agent has no C API of its own yet
# for its buffer's reward latents per weight outside extraction).
add_executable(mofb_bench_actor_fb actor_fb.cpp)
target_link_libraries(mofb_bench_actor_fb PRIVATE mofb_core)
target_compile_options(mofb_bench_actor_fb PRIVATE -Wall -Wextra)
# The same on the MO-MuJoCo tasks, when the plugin is built.
if(TARGET mofb_mujoco_tasks)
  add_executable(mofb_bench_actor_fb_mujoco actor_fb.cpp)
  target_compile_definitions(mofb_bench_actor_fb_mujoco PRIVATE MOFB_BENCH_MUJOCO)
  target_include_directories(mofb_bench_actor_fb_mujoco PRIVATE
                             ${PROJECT_SOURCE_DIR}/plugins/mujoco/bench)
  target_link_libraries(mofb_bench_actor_fb_mujoco PRIVATE mofb_core mofb_mujoco_tasks)
  target_compile_options(mofb_bench_actor_fb_mujoco PRIVATE -Wall -Wextra)
endif()
