# isoz_sequence: .isozs time sequences (standard C++ only, synthetic frames).
isoz_add_tests(isoz_sequence_tests isoz_sequence
  ${CMAKE_CURRENT_LIST_DIR}/sequence_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/frame_cost_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tangent_flags_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/smooth_motion_sequence_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/field_and_flags_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/zero_area_faces_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/refined_references_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/clamped_tangents_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trials_ahead_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/referenced_normal_rdo_test.cpp
)
