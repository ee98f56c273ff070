include(Catch)

# One test program per layer, so the decoder core's tests build without OpenVDB.
add_executable(isoz_core_tests)
target_link_libraries(isoz_core_tests PRIVATE isoz_core Catch2::Catch2WithMain)
target_include_directories(isoz_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
include(core/sources.cmake)
catch_discover_tests(isoz_core_tests)

# Sources of the full-library tests; each tests/<module>/sources.cmake appends to it.
set(ISOZ_TEST_SOURCES "")
include(input/sources.cmake OPTIONAL)
include(mesh/sources.cmake OPTIONAL)
include(metrics/sources.cmake OPTIONAL)
include(cli/sources.cmake OPTIONAL)
if(NOT ISOZ_TEST_SOURCES)
  return()
endif()
add_executable(isoz_tests ${ISOZ_TEST_SOURCES})
target_link_libraries(isoz_tests PRIVATE isoz Catch2::Catch2WithMain)
target_include_directories(isoz_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Tests may read the shared data set (never copied into the repository).
target_compile_definitions(isoz_tests PRIVATE ISOZ_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
target_compile_definitions(isoz_core_tests PRIVATE ISOZ_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
catch_discover_tests(isoz_tests)
