# mofb-mpi: `mofb extract` with each job's candidates sharded over MPI ranks, and the tasks of
# `mofb-reproduce discrete` shared by the ranks (docs/scaling.md). A client of the public API
# only, like the tools whose commands it runs in its own contexts.
add_executable(mofb_mpi main.cpp mpi_job_runner.cpp mpi_rank.cpp mpi_tasks.cpp)
set_target_properties(mofb_mpi PROPERTIES OUTPUT_NAME mofb-mpi)
target_link_libraries(mofb_mpi PRIVATE mofb_cli_commands mofb_reproduce_commands MPI::MPI_CXX)
target_compile_options(mofb_mpi PRIVATE -Wall -Wextra)
mofb_unity_batches(mofb_mpi)
install(TARGETS mofb_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
