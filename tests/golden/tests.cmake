# Golden streams: a saved stream of every format version the decoder reads
# (tests/data/golden), decoded to a saved checksum of its mesh.
isoz_add_tests(isoz_golden_tests isoz_sequence ${CMAKE_CURRENT_LIST_DIR}/golden_stream_test.cpp)
target_compile_definitions(isoz_golden_tests PRIVATE ISOZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
