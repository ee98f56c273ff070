# isoz_levelset: decoded surfaces as OpenVDB level sets, the band brick by brick.
isoz_add_tests(isoz_levelset_tests isoz_levelset
  ${CMAKE_CURRENT_LIST_DIR}/surface_sink_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/decoded_level_set_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/partial_level_set_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_pieces_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/split_triangles_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/parallel_leaf_write_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/empty_cone_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/region_scan_test.cpp
)
target_link_libraries(isoz_levelset_tests PRIVATE isoz_input)  # the test streams are encoded from grids
# The same from the command line: runs the real binary.
isoz_add_tests(isoz_levelset_cli_tests isoz_levelset ${CMAKE_CURRENT_LIST_DIR}/cli_level_set_test.cpp)
target_compile_definitions(isoz_levelset_cli_tests PRIVATE ISOZ_BINARY="$<TARGET_FILE:isoz_cli>")
add_dependencies(isoz_levelset_cli_tests isoz_cli)
# The sequence benchmarks' reference (benchmarks/supersampled_grid.h): nearer
# the grid's trilinear level than volumeToMesh of the grid itself.
isoz_add_tests(isoz_supersampled_reference_tests isoz ${CMAKE_CURRENT_LIST_DIR}/supersampled_reference_test.cpp
  ${CMAKE_SOURCE_DIR}/benchmarks/supersampled_grid.cpp)
