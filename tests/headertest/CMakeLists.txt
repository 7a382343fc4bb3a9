# The public header must compile on its own as strict C99 and as C++, with every warning an
# error (the C++ layer, mofb.hpp, as C++17 and C++20). Each check is a test that runs the compiler, so a failure shows up in ctest.
set(MOFB_HEADER_INCLUDES -I${PROJECT_SOURCE_DIR}/include -I${PROJECT_BINARY_DIR}/include)

add_test(NAME header_c99
  COMMAND ${CMAKE_C_COMPILER} -std=c99 -Wall -Wextra -Werror -pedantic -fsyntax-only
          ${MOFB_HEADER_INCLUDES} ${CMAKE_CURRENT_SOURCE_DIR}/header.c)
add_test(NAME header_c11
  COMMAND ${CMAKE_C_COMPILER} -std=c11 -Wall -Wextra -Werror -pedantic -fsyntax-only
          ${MOFB_HEADER_INCLUDES} ${CMAKE_CURRENT_SOURCE_DIR}/header.c)
add_test(NAME header_cxx11
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++11 -Wall -Wextra -Werror -pedantic -fsyntax-only
          ${MOFB_HEADER_INCLUDES} -x c++ ${CMAKE_CURRENT_SOURCE_DIR}/header.c)
add_test(NAME header_cxx17
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -Wall -Wextra -Werror -pedantic -fsyntax-only
          ${MOFB_HEADER_INCLUDES} -x c++ ${CMAKE_CURRENT_SOURCE_DIR}/header.c)
# The C++ layer, include/mofb.hpp: C++17 and later.
foreach(std 17 20)
  add_test(NAME header_hpp_cxx${std}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++${std} -Wall -Wextra -Werror -pedantic -Wshadow
            -Wconversion -Wold-style-cast -fsyntax-only ${MOFB_HEADER_INCLUDES}
            ${CMAKE_CURRENT_SOURCE_DIR}/header.cpp)
endforeach()
# MOFB_DEPRECATED warns at a call, with its message, in C and in C++.
add_test(NAME header_deprecated_warns_c
  COMMAND ${CMAKE_C_COMPILER} -std=c99 -Wall -fsyntax-only ${MOFB_HEADER_INCLUDES}
          ${CMAKE_CURRENT_SOURCE_DIR}/deprecated.c)
add_test(NAME header_deprecated_warns_cxx
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -Wall -fsyntax-only ${MOFB_HEADER_INCLUDES}
          -x c++ ${CMAKE_CURRENT_SOURCE_DIR}/deprecated.c)
set_tests_properties(header_deprecated_warns_c header_deprecated_warns_cxx PROPERTIES
  PASS_REGULAR_EXPRESSION "deprecated.*use mofb_replacement_for_this_test")
