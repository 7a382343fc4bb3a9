# The public header must compile on its own as strict C99 and as C++, with every warning an
# error. Each check is a test that runs the compiler, so a failure shows up in ctest.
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
