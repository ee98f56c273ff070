# End-to-end tests of the isoz program: they run the real binary.
isoz_add_tests(isoz_cli_tests isoz_core ${CMAKE_CURRENT_LIST_DIR}/cli_test.cpp ${CMAKE_CURRENT_LIST_DIR}/batch_test.cpp
               ${CMAKE_CURRENT_LIST_DIR}/info_layout_cli_test.cpp)
target_link_libraries(isoz_cli_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(isoz_cli_tests PRIVATE ISOZ_BINARY="$<TARGET_FILE:isoz_cli>"
                                          ISOZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # tests/fuzz/regressions
add_dependencies(isoz_cli_tests isoz_cli)
if(ISOZ_SANITIZE)
  target_compile_definitions(isoz_cli_tests PRIVATE ISOZ_SANITIZE_BUILD)  # the tools module is linked in there
endif()
# Inputs as users have them (issue 30): it writes .vdb files, so it links OpenVDB through isoz_input.
isoz_add_tests(isoz_cli_input_tests isoz_input ${CMAKE_CURRENT_LIST_DIR}/input_formats_cli_test.cpp
               ${CMAKE_CURRENT_LIST_DIR}/empty_frames_cli_test.cpp)
target_link_libraries(isoz_cli_input_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(isoz_cli_input_tests PRIVATE ISOZ_BINARY="$<TARGET_FILE:isoz_cli>"
                                                ISOZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(isoz_cli_input_tests isoz_cli isoz_tools)

# Options isoz cannot honour (another input kind's, an inverted --bbox, a value
# out of range): one "isoz: error:" line, exit 1.
isoz_add_tests(isoz_cli_option_errors_tests isoz_core ${CMAKE_CURRENT_LIST_DIR}/cli_option_errors_test.cpp)
target_compile_definitions(isoz_cli_option_errors_tests PRIVATE ISOZ_BINARY="$<TARGET_FILE:isoz_cli>"
                                                        ISOZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(isoz_cli_option_errors_tests isoz_cli isoz_tools)
