# isoz_sequence: time sequences (.isozs), frames coded against the previous one. Standard C++ only.
add_library(isoz_sequence STATIC
  sequence_format.cpp
  sequence_codec.cpp
  frame_candidates.cpp
  refined_candidate.cpp
  trials_ahead.cpp
  frame_cost.cpp
  zero_area_faces.cpp
)
target_link_libraries(isoz_sequence PUBLIC isoz_dc)
target_compile_options(isoz_sequence PRIVATE ${ISOZ_WARNINGS} -ffp-contract=off)
