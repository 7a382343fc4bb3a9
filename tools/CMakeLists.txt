add_subdirectory(mofb)
