# The mofb command-line tool: a client of the public API only (it links the shared library and
# includes nothing but <mofb.hpp>, the header-only C++ layer over <mofb.h>).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)

# The subcommands, shared by `mofb` and the MPI driver `mofb-mpi` (tools/mofb-mpi), which
# differ only in how they run extraction jobs (job_runner.h).
add_library(mofb_cli_commands STATIC
  commands_info.cpp
  commands_front.cpp
  commands_agent.cpp
  commands_extract.cpp
  commands_reproduce.cpp
  reproduce_budget.cpp
  reproduce_harder.cpp
  reproduce_common.cpp
  explorer_index.cpp
  reproduce_tasks.cpp
  reproduce_continuous.cpp
  output.cpp
  job_runner.cpp
)
target_include_directories(mofb_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mofb_cli_commands PUBLIC mofb::mofb CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_options(mofb_cli_commands PRIVATE -Wall -Wextra)
add_executable(mofb_cli main.cpp)
set_target_properties(mofb_cli PROPERTIES OUTPUT_NAME mofb)
target_link_libraries(mofb_cli PRIVATE mofb_cli_commands)
target_compile_options(mofb_cli PRIVATE -Wall -Wextra)
if(MOFB_SANITIZE)
  # Sanitizer builds: the CLI spends its time in the (optimised) library, while its CLI11 and
  # JSON code takes twice as long to compile optimised. (Only safe because it links the shared
  # library: a static link could pick unoptimised copies of the core's inline functions.)
  target_compile_options(mofb_cli_commands PRIVATE -O0)
  target_compile_options(mofb_cli PRIVATE -O0)
endif()
# `mofb reproduce` draws its plots with scripts/plot_fronts.py, scripts/plot_budget_curve.py and
# scripts/plot_harder.py, `mofb reproduce-continuous` with scripts/plot_continuous.py
# (Python + matplotlib), found next to the sources or where they are installed.
target_compile_definitions(mofb_cli_commands PRIVATE
  MOFB_SOURCE_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/scripts"
  MOFB_INSTALLED_SCRIPT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/mofb")
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_fronts.py ${PROJECT_SOURCE_DIR}/scripts/plot_budget_curve.py
  ${PROJECT_SOURCE_DIR}/scripts/plot_harder.py ${PROJECT_SOURCE_DIR}/scripts/plot_continuous.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mofb)
install(TARGETS mofb_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
