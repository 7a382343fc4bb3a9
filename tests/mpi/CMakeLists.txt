# mofb-mpi on 1, 2 and 4 ranks (oversubscribed on a small machine) against the single-process
# tools (mofb, mofb-reproduce), and its failure paths. They need mpiexec (Debian: openmpi-bin).
if(NOT MPIEXEC_EXECUTABLE)
  message(STATUS "the MPI tests are not run: no mpiexec (Debian: openmpi-bin)")
  return()
endif()
add_test(NAME mpi_extract_matches_one_process
         COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi_extract.py
                 $<TARGET_FILE:mofb_cli> $<TARGET_FILE:mofb_reproduce> $<TARGET_FILE:mofb_mpi>
                 ${MPIEXEC_EXECUTABLE}
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(mpi_extract_matches_one_process PROPERTIES COST 60 TIMEOUT 900)
# The mpi4py example (examples/python/mpi_extract.py) on 2 ranks: the merged run equals one
# process's (it checks itself with --check). Needs the bindings and Debian's python3-mpi4py.
if(MOFB_BUILD_PYTHON)
  execute_process(COMMAND ${MOFB_PYTHON_EXECUTABLE} -c "import mpi4py"
                  RESULT_VARIABLE MOFB_NO_MPI4PY OUTPUT_QUIET ERROR_QUIET)
  if(MOFB_NO_MPI4PY)
    message(STATUS "mpi_python_example is not run: no mpi4py (Debian: python3-mpi4py)")
  else()
    add_test(NAME mpi_python_example
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -n 2 ${MOFB_PYTHON_EXECUTABLE}
                     ${PROJECT_SOURCE_DIR}/examples/python/mpi_extract.py --check --steps 3000
                     --gaussians 1024)
    set_tests_properties(mpi_python_example PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
      PASS_REGULAR_EXPRESSION "the same results as one process alone" TIMEOUT 300)
  endif()
endif()
