isoz_add_tests(isoz_dc_tests isoz_dc
  ${CMAKE_CURRENT_LIST_DIR}/cell_sheets_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sign_topology_test.cpp
)
