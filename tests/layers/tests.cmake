# The include layers (.ci/check_layers.py, also run first by .ci/run): a
# source file that includes a header of a layer it may not see fails here.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME isoz_check_layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.ci/check_layers.py
                                          ${PROJECT_SOURCE_DIR})
endif()
