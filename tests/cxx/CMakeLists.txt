# GoogleTest suite for the C++ layer, include/mofb.hpp. Like the C suite it links only the
# shared library (mofb::mofb), so it sees exactly what a C++ user of <mofb.hpp> sees.
find_package(GTest REQUIRED)

add_executable(mofb_cxx_api_tests test_cxx_api.cpp)
target_link_libraries(mofb_cxx_api_tests PRIVATE mofb::mofb GTest::gtest_main)
target_compile_options(mofb_cxx_api_tests PRIVATE -Wall -Wextra -Werror -pedantic)
set_target_properties(mofb_cxx_api_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)
include(GoogleTest)
gtest_discover_tests(mofb_cxx_api_tests TEST_PREFIX "cxx.")
