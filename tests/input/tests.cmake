isoz_add_tests(isoz_input_tests isoz_levelset
  ${CMAKE_CURRENT_LIST_DIR}/synthetic_grid_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/raw_volume_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bad_input_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/level_set_band_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shipped_data_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/format_versions_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/format_feature_table_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/volume_view_test.cpp
)
target_compile_definitions(isoz_input_tests PRIVATE ISOZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # tests/fuzz/regressions
target_link_libraries(isoz_input_tests PRIVATE isoz_input)  # and isoz_levelset for the band tests
# bad_input_test: a read held to a memory limit runs in the CLI, a fresh process.
target_compile_definitions(isoz_input_tests PRIVATE ISOZ_BINARY="$<TARGET_FILE:isoz_cli>")
add_dependencies(isoz_input_tests isoz_cli)
# Issue 30, reading inputs as users have them: every mesh format and line
# ending, bad mesh files, and the grid a multi-grid .vdb gives.
target_sources(isoz_input_tests PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/mesh_formats_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vdb_grid_choice_test.cpp
)

# Meshes of any quality: winding numbers, open meshes, coverage.
isoz_add_tests(isoz_winding_tests isoz_input
  ${CMAKE_CURRENT_LIST_DIR}/winding_number_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/open_mesh_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_sign_cli_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/point_cloud_test.cpp
)
target_link_libraries(isoz_winding_tests PRIVATE isoz_metrics)
target_compile_definitions(isoz_winding_tests PRIVATE ISOZ_BINARY="$<TARGET_FILE:isoz_cli>")
add_dependencies(isoz_winding_tests isoz_cli)

# The encoder's entry point (encode.h): the pipeline of the command line and Python.
isoz_add_tests(isoz_encode_input_tests isoz_input ${CMAKE_CURRENT_LIST_DIR}/encode_input_test.cpp)
