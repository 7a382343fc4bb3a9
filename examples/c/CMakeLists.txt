# C examples: clients of the public API only.
add_executable(mofb_example_custom_env custom_env.c)
target_link_libraries(mofb_example_custom_env PRIVATE mofb::mofb)
target_compile_options(mofb_example_custom_env PRIVATE -Wall -Wextra -pedantic)
add_executable(mofb_example_extract_custom_env extract_custom_env.c)
target_link_libraries(mofb_example_extract_custom_env PRIVATE mofb::mofb)
target_compile_options(mofb_example_extract_custom_env PRIVATE -Wall -Wextra -pedantic)
