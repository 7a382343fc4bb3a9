# Benchmarks: programs that print figures (not tests). Clients of the public API.
add_executable(mofb_bench_hypervolume hypervolume.c)
target_link_libraries(mofb_bench_hypervolume PRIVATE mofb::mofb m)
target_compile_options(mofb_bench_hypervolume PRIVATE -Wall -Wextra)

# Pretraining on DST with the goal-reaching table (links the core directly: it reads the
# replay buffer for coverage figures, which the public API does not expose).
add_executable(mofb_bench_fb_dst_goals fb_dst_goals.cpp)
target_link_libraries(mofb_bench_fb_dst_goals PRIVATE mofb_core)
