add_subdirectory(basic)
