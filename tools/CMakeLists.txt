# The command-line tools: mofb (the user commands), mofb-reproduce (the research harness: the
# paper's protocol and the benchmarks of docs/RESULTS.md) and the MPI driver mofb-mpi, over
# what they share (common/).
# CLI11 here: its imported target is visible to the subdirectories that use it.
find_package(CLI11 REQUIRED)
add_subdirectory(common)
add_subdirectory(mofb)
add_subdirectory(mofb-reproduce)
# The MPI driver: built when MPI is found (AUTO), always (ON: MPI required) or never (OFF).
if(NOT MOFB_BUILD_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_subdirectory(mofb-mpi)
  elseif(MOFB_BUILD_MPI STREQUAL "ON")
    message(FATAL_ERROR "MOFB_BUILD_MPI is ON but no MPI was found (Debian: libopenmpi-dev)")
  else()
    message(STATUS "mofb-mpi is not built: no MPI found (Debian: libopenmpi-dev openmpi-bin)")
  endif()
endif()
