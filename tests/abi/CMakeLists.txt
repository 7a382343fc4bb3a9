# The exported dynamic symbols, the version script and the MOFB_API declarations of the public
# headers must be the same list.
add_test(NAME abi_symbol_lists
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh $<TARGET_FILE:mofb>
          ${PROJECT_SOURCE_DIR}/src/libmofb.map ${PROJECT_SOURCE_DIR}/include
          ${PROJECT_BINARY_DIR}/include)
