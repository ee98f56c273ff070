# The include layers (.ci/check_layers.py, also run first by .ci/run): a
# source file that includes a header of a layer it may not see fails here,
# and so does a docs/ARCHITECTURE.md "Libraries" table that disagrees with
# CMake (.ci/check_module_table.py, which check_layers.py runs).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME isoz_check_layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.ci/check_layers.py
                                          ${PROJECT_SOURCE_DIR})
  # The module table check fails on each one-step break of the table.
  add_test(NAME isoz_check_module_table_test
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/layers/check_module_table_test.py
                   ${PROJECT_SOURCE_DIR})
endif()
