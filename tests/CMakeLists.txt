include(Catch)

# One test program per library, so a module's tests build and run without the
# others (and the decoder core's without OpenVDB). Each folder's tests.cmake
# calls isoz_add_tests(NAME LIBRARY sources...).
set(ISOZ_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "The shared data set (never copied into the repository)")
# Many tests read the shared data set, and a data test fails when its file is
# missing. Fail here already, with the reason, unless the user opts out.
option(ISOZ_REQUIRE_SHARED_DATA "Fail the configure step when ISOZ_SHARED_DATA does not hold the shared data set" ON)
if(NOT EXISTS "${ISOZ_SHARED_DATA}/MANIFEST.md")
  if(ISOZ_REQUIRE_SHARED_DATA)
    message(FATAL_ERROR "ISOZ_SHARED_DATA=${ISOZ_SHARED_DATA} does not hold the shared data set (no MANIFEST.md "
                        "there). Pass -DISOZ_SHARED_DATA=/path/to/shared/data, or -DISOZ_REQUIRE_SHARED_DATA=OFF to "
                        "configure without it (the tests that read it will then fail).")
  else()
    message(WARNING "ISOZ_SHARED_DATA=${ISOZ_SHARED_DATA} holds no MANIFEST.md: the tests that read the shared data "
                    "set will fail.")
  endif()
endif()

function(isoz_add_tests name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} Catch2::Catch2WithMain)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE ISOZ_SHARED_DATA="${ISOZ_SHARED_DATA}")
  # Each test case runs as a ctest test of its own. --warn NoAssertions fails
  # one that checked nothing; the regular expression one whose name matched
  # no test case (a name cut by the discovery; Catch 2 takes one --warn).
  # .ci/check_ctest_names.py checks that every name reaches ctest whole.
  catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS --warn NoAssertions
                       PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched")
endfunction()

foreach(module core dc sequence input levelset openmesh metrics cli progressive accuracy python package fuzz golden decoder_only web layers)
  include(${module}/tests.cmake OPTIONAL)
endforeach()
