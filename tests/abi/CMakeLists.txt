# The exported dynamic symbols, the version script and the MOFB_API declarations of the public
# headers must be the same list.
add_test(NAME abi_symbol_lists
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh $<TARGET_FILE:mofb>
          ${PROJECT_SOURCE_DIR}/src/libmofb.map ${PROJECT_SOURCE_DIR}/include
          ${PROJECT_BINARY_DIR}/include)

# abidiff of the committed 1.0 baseline against the built library, and proof that the gate
# fails on deliberately broken copies (docs/api-stability.md). Needs abigail-tools.
find_program(MOFB_ABIDIFF abidiff)
find_program(MOFB_ABIDW abidw)
if(MOFB_ABIDIFF AND MOFB_ABIDW)
  add_test(NAME abi_abidiff_baseline
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_abidiff.sh $<TARGET_FILE:mofb> ${PROJECT_SOURCE_DIR}
            ${PROJECT_BINARY_DIR})
  # And against the 1.1 release's baseline: what 1.1 added is frozen too.
  add_test(NAME abi_abidiff_baseline_1_1
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_abidiff.sh $<TARGET_FILE:mofb> ${PROJECT_SOURCE_DIR}
            ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/libmofb.so.1.1.abi)
  set_tests_properties(abi_abidiff_baseline abi_abidiff_baseline_1_1 PROPERTIES
    PASS_REGULAR_EXPRESSION "^PASS|\nPASS")
  if(MOFB_PYTHON_EXECUTABLE)
    add_test(NAME abi_gate_catches_breaks
      COMMAND ${MOFB_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_gate_catches_breaks.py
              ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} $<TARGET_FILE:mofb>)
    # Long (it rebuilds the library several times): started first (tests/cpp/CMakeLists.txt).
    set_tests_properties(abi_gate_catches_breaks PROPERTIES COST 90)
  endif()
else()
  message(WARNING "abigail-tools (abidw, abidiff) not found: the ABI gate tests are not built")
endif()

# A client compiled against the frozen 1.0 headers runs against the current library. It links
# the library file, not the target, so that no current include directory reaches it.
add_executable(abi_client_1_0 client_1_0.c)
target_include_directories(abi_client_1_0 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include-1.0)
target_link_libraries(abi_client_1_0 PRIVATE $<TARGET_LINKER_FILE:mofb>)
add_dependencies(abi_client_1_0 mofb)
target_compile_options(abi_client_1_0 PRIVATE -Wall -Wextra -Werror -pedantic)
set_target_properties(abi_client_1_0 PROPERTIES C_STANDARD 99 BUILD_RPATH $<TARGET_FILE_DIR:mofb>)
add_test(NAME abi_client_1_0
  COMMAND abi_client_1_0 ${CMAKE_CURRENT_BINARY_DIR}/abi_client_1_0.mofb)
set_tests_properties(abi_client_1_0 PROPERTIES PASS_REGULAR_EXPRESSION "abi client 1.0 .*: OK")
