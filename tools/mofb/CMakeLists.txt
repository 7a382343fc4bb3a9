# The mofb command-line tool: a client of the public API only (it links the shared library and
# includes nothing but <mofb.hpp>, the header-only C++ layer over <mofb.h>).
# The user commands, shared by `mofb` and the MPI driver `mofb-mpi` (tools/mofb-mpi), which
# differ only in the ExtractContext they give `extract` (extract_context.h).
add_library(mofb_cli_commands STATIC
  commands_info.cpp
  commands_front.cpp
  commands_agent.cpp
  commands_extract.cpp
  job_option_flags.cpp
  commands_moved.cpp
)
target_include_directories(mofb_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mofb_cli_commands PUBLIC mofb_cli_common mofb::mofb CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_options(mofb_cli_commands PRIVATE -Wall -Wextra)
mofb_unity_batches(mofb_cli_commands)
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
install(TARGETS mofb_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
