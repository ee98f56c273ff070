add_subdirectory(isoz)
add_subdirectory(isoz_decode)
