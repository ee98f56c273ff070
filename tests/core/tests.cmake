isoz_add_tests(isoz_core_tests isoz_core
  ${CMAKE_CURRENT_LIST_DIR}/range_coder_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stream_format_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/octree_codec_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/geometry_codec_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/brick_codec_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sparse_bit_grid_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/radix_sort_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/symmetric_eigen3_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/exact_round_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hex_digits_test.cpp
)
# EncodeOptions::validate, the encoder's option checks.
isoz_add_tests(isoz_encode_options_tests isoz_core ${CMAKE_CURRENT_LIST_DIR}/encode_options_test.cpp)
# SmoothMotion: the smooth motion field's fit and bytes (issue 33).
isoz_add_tests(isoz_smooth_motion_tests isoz_core ${CMAKE_CURRENT_LIST_DIR}/smooth_motion_test.cpp
               ${CMAKE_CURRENT_LIST_DIR}/reference_planes_test.cpp
               ${CMAKE_CURRENT_LIST_DIR}/smooth_motion_pairs_order_test.cpp)
