# isoz_render: rasteriser, font and PNG (standard C++ and zlib only).
isoz_add_tests(isoz_render_tests isoz_render ${CMAKE_CURRENT_LIST_DIR}/render_test.cpp)
target_link_libraries(isoz_render_tests PRIVATE ZLIB::ZLIB)

# isoz_progressive: the stream decoder, r/d curves, and every prefix of the
# shipped data set (which needs the input side, topology and the distance).
isoz_add_tests(isoz_progressive_tests isoz_progressive
  ${CMAKE_CURRENT_LIST_DIR}/stream_decoder_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/rd_curve_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prefix_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/brick_seam_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hostile_stream_test.cpp
)
target_link_libraries(isoz_progressive_tests PRIVATE isoz_input isoz_openmesh isoz_metrics)

# isoz rd / isoz render end to end: they run the real binary.
isoz_add_tests(isoz_progressive_cli_tests isoz_render ${CMAKE_CURRENT_LIST_DIR}/cli_progressive_test.cpp)
target_compile_definitions(isoz_progressive_cli_tests PRIVATE ISOZ_BINARY="$<TARGET_FILE:isoz_cli>")
target_link_libraries(isoz_progressive_cli_tests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(isoz_progressive_cli_tests isoz_cli)
