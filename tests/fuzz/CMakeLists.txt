# libFuzzer targets (cmake -DISOZ_FUZZ=ON, clang). tests/fuzz/run.sh TARGET
# SECONDS builds and runs one on its seed corpus (tests/fuzz/corpus/TARGET).
function(isoz_add_fuzzer name library)
  add_executable(${name} ${name}.cpp fuzz_support.cpp)
  target_link_libraries(${name} PRIVATE ${library})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# The check of every decoded mesh, without libFuzzer's coverage: it is not the
# code under test, and traced it cost up to half of an execution and fed the
# corpus inputs that differ only in the mesh's size (fuzz_support.cpp).
set_source_files_properties(fuzz_support.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=fuzzer-no-link)

# The stream decoders: the decoding core only (no OpenVDB, no OpenMesh).
isoz_add_fuzzer(fuzz_decode isoz_dc)
isoz_add_fuzzer(fuzz_decode_prefix isoz_dc)
isoz_add_fuzzer(fuzz_stream_decoder isoz_progressive)
isoz_add_fuzzer(fuzz_sequence isoz_sequence)
# The headers-only reader of info --headers (isoz/report/headers_fields.h):
# the core's framing and header parsers, its JSON through nlohmann (isoz_report).
isoz_add_fuzzer(fuzz_headers isoz_sequence)
target_link_libraries(fuzz_headers PRIVATE isoz_report)
# The encoder's input parsers.
isoz_add_fuzzer(fuzz_raw_volume isoz_input)
isoz_add_fuzzer(fuzz_mesh isoz_input)
isoz_add_fuzzer(fuzz_vdb isoz_input)
