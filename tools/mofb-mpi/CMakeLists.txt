# mofb-mpi: `mofb extract` with each job's candidates sharded over MPI ranks (docs/scaling.md).
# A client of the public API only, like the mofb tool, whose subcommands it shares.
add_executable(mofb_mpi main.cpp mpi_job_runner.cpp mpi_rank.cpp mpi_tasks.cpp)
set_target_properties(mofb_mpi PROPERTIES OUTPUT_NAME mofb-mpi)
target_link_libraries(mofb_mpi PRIVATE mofb_cli_commands MPI::MPI_CXX)
target_compile_options(mofb_mpi PRIVATE -Wall -Wextra)
install(TARGETS mofb_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
