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
