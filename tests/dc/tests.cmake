isoz_add_tests(isoz_dc_tests isoz_dc
  ${CMAKE_CURRENT_LIST_DIR}/cell_sheets_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sign_topology_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dual_contour_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/volume_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vertex_split_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/newell_normal_test.cpp
)
# Only the tests read the shipped .raw.gz volumes; the library stays zlib-free.
target_link_libraries(isoz_dc_tests PRIVATE ZLIB::ZLIB)
