# The WebAssembly decoder (emscripten; configured by web/build.sh):
#   isoz_wasm.js + isoz_wasm.wasm   the module, loaded by web/isoz.mjs
# Built from the decoder-only libraries, without threads; C++ exceptions are
# WebAssembly exceptions (-fwasm-exceptions, set for every file in the
# top-level CMakeLists.txt) so that a FormatError reaches isoz_last_error().
set(_isoz_wasm_exports
    _isoz_last_error _isoz_alloc _isoz_free _isoz_info_count
    _isoz_surface_positions _isoz_surface_normals _isoz_surface_indices _isoz_surface_info _isoz_surface_delete
    _isoz_decode
    _isoz_stream_new _isoz_stream_delete _isoz_stream_append _isoz_stream_bytes _isoz_stream_update _isoz_stream_surface
    _isoz_sequence_new _isoz_sequence_delete _isoz_sequence_frame_count _isoz_sequence_is_key _isoz_sequence_frame
    _isoz_sequence_surface)
list(JOIN _isoz_wasm_exports "," _isoz_wasm_exports)

# Size against speed (issue 34): the top-level CMakeLists.txt compiles every file
# at -Os and links at -O3 (a link at -Os makes decoding 3-4x slower). emcc 3.1.6's
# -Os also turns inlining off (its INLINING_LIMIT adds -fno-inline-functions to
# every compile, and a later -O3 does not undo it), which left BitModel::update,
# the bin order and std::vector's growth as calls in the decoder's loops. The
# files on top of a profile of decoding (entropy coder, octree and geometry
# traversals, vertices, Dual Contouring, the draw arrays) get inlining back at
# clang's -Os. benchmarks/wasm.sh --pairs=5 on a loaded machine, gzip total and
# decode against native, bonsai / horse / armadillo (docs/notes/2026-12-24-wasm-inlining.md):
#   hot files -Os -finline-functions (this)     97,967 B   0.86x / 0.96x / 0.90x
#   hot files -O3 without inlining (before)     94,719 B   1.10x / 1.33x / 1.08x
#   hot files -O3 -finline-functions           106,937 B   horse 0.83x (Draco: 99,931 B)
set(_hot -Os -finline-functions)
set(_core ${PROJECT_SOURCE_DIR}/src/isoz/core)
set_source_files_properties(${_core}/entropy/range_coder.cpp ${_core}/codec/decode_stream.cpp
  ${_core}/codec/geometry_coding.cpp ${_core}/codec/geometry_traversal.cpp ${_core}/codec/surface_vertices.cpp
  ${_core}/util/sparse_bit_grid.cpp
  DIRECTORY ${_core} PROPERTIES COMPILE_OPTIONS "${_hot}")
set_source_files_properties(${_core}/mesh/dual_contour.cpp ${_core}/mesh/brick_surface.cpp
  DIRECTORY ${_core}/mesh PROPERTIES COMPILE_OPTIONS "${_hot}")
set_source_files_properties(src/draw_surface.cpp PROPERTIES COMPILE_OPTIONS "${_hot}")

add_executable(isoz_wasm src/isoz_wasm.cpp src/draw_surface.cpp)
set_target_properties(isoz_wasm PROPERTIES OUTPUT_NAME isoz_wasm SUFFIX .js
                                           RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(isoz_wasm PRIVATE isoz::decoder)
target_compile_options(isoz_wasm PRIVATE ${ISOZ_WARNINGS})
# emmalloc: 2.7 kB (gzip) smaller than dlmalloc, decode time within the noise
# of paired runs (docs/RESULTS.md, "WebAssembly decoder"); the decode loop uses it too.
set(ISOZ_WASM_MALLOC -sMALLOC=emmalloc)
target_link_options(isoz_wasm PRIVATE ${ISOZ_WASM_MALLOC}
  -sMODULARIZE=1 -sEXPORT_NAME=createIsozModule -sENVIRONMENT=web,worker,node
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sFILESYSTEM=0
  "-sEXPORTED_FUNCTIONS=[${_isoz_wasm_exports}]" "-sEXPORTED_RUNTIME_METHODS=[UTF8ToString]")

# benchmarks/decode_loop.cpp as a Node program (benchmarks/wasm.sh builds it):
# the native benchmark's decode loop, compiled as the module is, reading files
# through Node (NODERAWFS).
add_executable(isoz_decode_loop EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/benchmarks/decode_loop.cpp src/draw_surface.cpp)
set_target_properties(isoz_decode_loop PROPERTIES SUFFIX .js RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(isoz_decode_loop PRIVATE src)
target_link_libraries(isoz_decode_loop PRIVATE isoz::decoder)
target_compile_options(isoz_decode_loop PRIVATE ${ISOZ_WARNINGS})
target_link_options(isoz_decode_loop PRIVATE ${ISOZ_WASM_MALLOC} -sENVIRONMENT=node -sNODERAWFS=1 -sSINGLE_FILE=1 -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB)
