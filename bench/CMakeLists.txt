# Benchmarks: programs that print figures (not tests). Clients of the public API.
add_executable(mofb_bench_hypervolume hypervolume.c)
target_link_libraries(mofb_bench_hypervolume PRIVATE mofb::mofb m)
target_compile_options(mofb_bench_hypervolume PRIVATE -Wall -Wextra)
