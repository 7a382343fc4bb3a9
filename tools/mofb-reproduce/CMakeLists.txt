# mofb-reproduce: the research harness (the paper's protocol, the budget curve, the harder and
# the continuous benchmarks of docs/RESULTS.md). A client of the public API only, like mofb.
# Its commands are a library so that the MPI driver (tools/mofb-mpi) runs `discrete` with its
# own ReproduceContext (reproduce_context.h).
add_library(mofb_reproduce_commands STATIC
  discrete_command.cpp
  seed_paper.cpp
  budget_curve.cpp
  harder.cpp
  continuous.cpp
  agents.cpp
  extraction_jobs.cpp
  outcome.cpp
  results.cpp
  explorer_index.cpp
  task_scheduler.cpp
  reproduce_context.cpp
)
target_include_directories(mofb_reproduce_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mofb_reproduce_commands PUBLIC mofb_cli_common mofb::mofb CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_options(mofb_reproduce_commands PRIVATE -Wall -Wextra)
mofb_unity_batches(mofb_reproduce_commands)
# The plots: scripts/plot_fronts.py, plot_budget_curve.py and plot_harder.py for `discrete`,
# plot_continuous.py for `continuous` (Python + matplotlib), found next to the sources or where
# they are installed.
target_compile_definitions(mofb_reproduce_commands PRIVATE
  MOFB_SOURCE_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/scripts"
  MOFB_INSTALLED_SCRIPT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/mofb")
add_executable(mofb_reproduce main.cpp)
set_target_properties(mofb_reproduce PROPERTIES OUTPUT_NAME mofb-reproduce)
target_link_libraries(mofb_reproduce PRIVATE mofb_reproduce_commands)
target_compile_options(mofb_reproduce PRIVATE -Wall -Wextra)
if(MOFB_SANITIZE)
  # As the mofb tool (tools/mofb/CMakeLists.txt): the time goes to the optimised library.
  target_compile_options(mofb_reproduce_commands PRIVATE -O0)
  target_compile_options(mofb_reproduce PRIVATE -O0)
endif()
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_fronts.py
        ${PROJECT_SOURCE_DIR}/scripts/plot_budget_curve.py ${PROJECT_SOURCE_DIR}/scripts/plot_harder.py
        ${PROJECT_SOURCE_DIR}/scripts/plot_continuous.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mofb)
install(TARGETS mofb_reproduce RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
