add_subdirectory(isoz)
