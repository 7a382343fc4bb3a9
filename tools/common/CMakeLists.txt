# What the command-line tools share (mofb, mofb-reproduce, mofb-mpi): hyperparameter
# assignments, the library's enum names as options, tables, progress lines, durable file writes
# and the end of a tool's main (parse_and_run.h). A client of the public API only (<mofb.hpp>),
# like the tools.
add_library(mofb_cli_common STATIC output.cpp parse_and_run.cpp)
target_include_directories(mofb_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mofb_cli_common PUBLIC mofb::mofb CLI11::CLI11)
target_compile_options(mofb_cli_common PRIVATE -Wall -Wextra)
mofb_unity_batches(mofb_cli_common)
if(MOFB_SANITIZE)
  target_compile_options(mofb_cli_common PRIVATE -O0)  # as the tools' own code (tools/mofb)
endif()
