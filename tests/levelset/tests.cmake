# isoz_levelset: decoded surfaces as OpenVDB level sets, the band brick by brick.
isoz_add_tests(isoz_levelset_tests isoz_levelset
  ${CMAKE_CURRENT_LIST_DIR}/surface_sink_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/decoded_level_set_test.cpp
)
