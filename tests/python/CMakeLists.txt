# The pytest suite of the Python bindings, one ctest per file (so ctest runs them in parallel),
# with Debian's interpreter and the package built into <build>/python.
file(GLOB MOFB_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${MOFB_PYTEST_FILES})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${MOFB_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MOFB_CLI=$<TARGET_FILE:mofb_cli>;MOFB_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
# The MuJoCo environments are reached by id through their plugin when it is built.
if(TARGET mofb_mujoco_plugin)
  set_property(TEST python_test_continuous_agent APPEND PROPERTY ENVIRONMENT
               "MOFB_PLUGIN_PATH=${PROJECT_BINARY_DIR}/plugins")
endif()
