isoz_add_tests(isoz_input_tests isoz_levelset
  ${CMAKE_CURRENT_LIST_DIR}/synthetic_grid_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/raw_volume_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bad_input_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/level_set_band_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shipped_data_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/format_versions_test.cpp
)
target_compile_definitions(isoz_input_tests PRIVATE ISOZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # tests/fuzz/regressions
