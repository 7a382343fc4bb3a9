# C++ examples: clients of the public API only, through the header-only C++ layer <mofb.hpp>.
add_executable(mofb_example_cpp_extract_custom_env extract_custom_env.cpp)
target_link_libraries(mofb_example_cpp_extract_custom_env PRIVATE mofb::mofb)
target_compile_options(mofb_example_cpp_extract_custom_env PRIVATE -Wall -Wextra -pedantic)
set_target_properties(mofb_example_cpp_extract_custom_env PROPERTIES CXX_STANDARD 17
  CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
