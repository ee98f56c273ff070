# Sources of src/isoz/input (target isoz).
target_sources(isoz PRIVATE ${CMAKE_CURRENT_LIST_DIR}/dependency_versions.cpp)
