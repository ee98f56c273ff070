# Every seed and finding of tests/fuzz/corpus/TARGET through the same checks as
# the libFuzzer target TARGET (tests/fuzz/TARGET_check.h), in a normal build:
# one ctest a target. (The libFuzzer targets themselves: tests/fuzz/CMakeLists.txt.)
isoz_add_tests(isoz_fuzz_replay_tests isoz_input ${CMAKE_CURRENT_LIST_DIR}/replay_corpus_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fuzz_support.cpp)
target_link_libraries(isoz_fuzz_replay_tests PRIVATE isoz_progressive isoz_sequence isoz_dc isoz_report)
target_compile_definitions(isoz_fuzz_replay_tests PRIVATE ISOZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Every committed fuzz_sequence seed takes the coding make_corpus.sh makes it
# for, as `isoz info --json --headers` reads it (make_corpus.sh --check).
find_program(ISOZ_BASH bash)
if(ISOZ_BASH AND EXISTS /usr/bin/python3)
  add_test(NAME isoz_info_headers_fuzz_sequence_seeds
           COMMAND ${ISOZ_BASH} ${CMAKE_CURRENT_LIST_DIR}/make_corpus.sh $<TARGET_FILE:isoz_cli> unused --check)
endif()
