# Installs the build into a temporary prefix and uses it as a user would (C and C++ through pkg-config,
# Python from dist-packages).
add_test(NAME install_prefix_c_and_python
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_installed.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${MOFB_PYTHON_EXECUTABLE})
set_tests_properties(install_prefix_c_and_python PROPERTIES
  PASS_REGULAR_EXPRESSION "installed library, C and C\\+\\+ examples and Python package: OK")
