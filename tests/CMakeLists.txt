include(Catch)

# One test program per library, so a module's tests build and run without the
# others (and the decoder core's without OpenVDB). Each folder's tests.cmake
# calls isoz_add_tests(NAME LIBRARY sources...).
set(ISOZ_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "The shared data set (never copied into the repository)")

function(isoz_add_tests name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} Catch2::Catch2WithMain)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE ISOZ_SHARED_DATA="${ISOZ_SHARED_DATA}")
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

foreach(module core dc input openmesh metrics cli progressive python package)
  include(${module}/tests.cmake OPTIONAL)
endforeach()
