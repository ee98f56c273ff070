isoz_add_tests(isoz_metrics_tests isoz_metrics
  ${CMAKE_CURRENT_LIST_DIR}/closest_point_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/distance_test.cpp
)
