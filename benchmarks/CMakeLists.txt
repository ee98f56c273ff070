# Benchmark programs (run through the scripts in this folder; see README.md there).
add_executable(isoz_bench_codec codec_bench.cpp)
target_link_libraries(isoz_bench_codec PRIVATE isoz CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(isoz_bench_codec PRIVATE ${ISOZ_WARNINGS})

add_executable(isoz_bench_meshing meshing_bench.cpp)
target_link_libraries(isoz_bench_meshing PRIVATE isoz CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(isoz_bench_meshing PRIVATE ${ISOZ_WARNINGS})

# The winding-number sign pass against meshToVolume (docs/USAGE.md, "Meshes of any quality").
add_executable(isoz_bench_winding winding_bench.cpp)
target_link_libraries(isoz_bench_winding PRIVATE isoz CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(isoz_bench_winding PRIVATE ${ISOZ_WARNINGS})

# OpenVDB side of peers.sh: reference surfaces (volumeToMesh), .vdb files, dense volumes for ZFP.
add_executable(isoz_bench_vdb_mesh vdb_mesh_bench.cpp supersampled_grid.cpp)
target_link_libraries(isoz_bench_vdb_mesh PRIVATE isoz CLI11::CLI11 nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_options(isoz_bench_vdb_mesh PRIVATE ${ISOZ_WARNINGS})

# The narrow band's region scan alone, on one thread (issue 35; docs/notes/2026-12-24-vdb-output-setup-cost.md).
add_executable(isoz_bench_band_scan band_scan_bench.cpp)
target_link_libraries(isoz_bench_band_scan PRIVATE isoz isoz_levelset)
target_compile_options(isoz_bench_band_scan PRIVATE ${ISOZ_WARNINGS})

# Candidate geometry contexts: ideal code lengths (docs/notes/2026-12-benchmark-rounds.md, "Mixed geometry").
add_executable(isoz_bench_geometry_contexts geometry_contexts_lab.cpp)
target_link_libraries(isoz_bench_geometry_contexts PRIVATE isoz CLI11::CLI11)

# How much of an inter frame's normal bins the previous frame predicts
# (docs/notes/2026-12-benchmark-rounds.md, "What the previous frame predicts").
add_executable(isoz_bench_sequence_predictors sequence_predictors_lab.cpp)
target_link_libraries(isoz_bench_sequence_predictors PRIVATE isoz CLI11::CLI11)
target_compile_options(isoz_bench_sequence_predictors PRIVATE ${ISOZ_WARNINGS})

# What a skip mode per block could copy from the previous frame (signs, vertices)
# (docs/notes/2026-12-24-skip-mode.md).
add_executable(isoz_bench_skip_potential skip_potential_lab.cpp)
target_link_libraries(isoz_bench_skip_potential PRIVATE isoz CLI11::CLI11)
target_compile_options(isoz_bench_skip_potential PRIVATE ${ISOZ_WARNINGS})
# Whether a smooth sub-voxel motion field pays for an inter frame's normal
# bins: the geometry coder's bytes with block and smooth motion
# (docs/notes/2026-12-24-smooth-motion.md).
add_executable(isoz_bench_smooth_motion smooth_motion_lab.cpp)
target_link_libraries(isoz_bench_smooth_motion PRIVATE isoz CLI11::CLI11)
target_compile_options(isoz_bench_smooth_motion PRIVATE ${ISOZ_WARNINGS})

# What the previous frame, moved by no, the true or a sampled true motion,
# predicts of the next (normal offsets, sign flips): the bound of any motion
# field on a generated sequence (docs/notes/2026-12-24-liquid-inter.md).
add_executable(isoz_bench_liquid_inter liquid_inter_lab.cpp)
target_link_libraries(isoz_bench_liquid_inter PRIVATE isoz CLI11::CLI11)
target_compile_options(isoz_bench_liquid_inter PRIVATE ${ISOZ_WARNINGS})

# The decode loop of the WebAssembly decoder, native (benchmarks/wasm.sh runs
# both; web/CMakeLists.txt builds the WebAssembly one).
add_executable(isoz_bench_decode_loop decode_loop.cpp ${PROJECT_SOURCE_DIR}/web/src/draw_surface.cpp)
target_include_directories(isoz_bench_decode_loop PRIVATE ${PROJECT_SOURCE_DIR}/web/src)
target_link_libraries(isoz_bench_decode_loop PRIVATE isoz::decoder)
target_compile_options(isoz_bench_decode_loop PRIVATE ${ISOZ_WARNINGS})

# Animated level sets (one .vdb per frame): Enright test, rigid motion, morph.
add_executable(isoz_make_sequence make_sequence.cpp sequence_motion.cpp surface_topology.cpp)
target_link_libraries(isoz_make_sequence PRIVATE isoz isoz_metrics CLI11::CLI11)
target_compile_options(isoz_make_sequence PRIVATE ${ISOZ_WARNINGS})

# The benchmarks share the command line's timer and memory reading.
foreach(bench isoz_bench_codec isoz_bench_winding isoz_bench_meshing isoz_bench_vdb_mesh isoz_make_sequence isoz_bench_geometry_contexts
              isoz_bench_sequence_predictors isoz_bench_skip_potential isoz_bench_smooth_motion isoz_bench_liquid_inter)
  if(TARGET ${bench})
    target_include_directories(${bench} PRIVATE ${PROJECT_SOURCE_DIR}/apps/isoz)
  endif()
endforeach()

# The BD-rate code of rd.sh checks itself against hand-computed cases (needs numpy).
if(ISOZ_BUILD_TESTS)
  find_program(ISOZ_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT ISOZ_PYTHON3)
    find_program(ISOZ_PYTHON3 NAMES python3)
  endif()
  if(ISOZ_PYTHON3)
    execute_process(COMMAND ${ISOZ_PYTHON3} -c "import numpy" RESULT_VARIABLE isoz_numpy OUTPUT_QUIET ERROR_QUIET)
    if(isoz_numpy EQUAL 0)
      add_test(NAME bdrate_self_test COMMAND ${ISOZ_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/bdrate.py)
    endif()
    # Each mode's --help shows its own default number of frames.
    foreach(mode_frames liquid:240 sphere:60)
      string(REPLACE ":" ";" mode_frames ${mode_frames})
      list(GET mode_frames 0 mode)
      list(GET mode_frames 1 frames)
      add_test(NAME make_sequence_${mode}_help COMMAND isoz_make_sequence ${mode} --help)
      set_tests_properties(make_sequence_${mode}_help PROPERTIES PASS_REGULAR_EXPRESSION "--frames INT:INT in \\[1 - 100000\\]=${frames}[^0-9]")
    endforeach()
    # isoz_make_sequence's motion.tsv against a sphere's motion in closed form (no numpy needed).
    add_test(NAME make_sequence_motion COMMAND ${ISOZ_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/motion_check.py
                                               $<TARGET_FILE:isoz_make_sequence> ${CMAKE_CURRENT_BINARY_DIR})
    # isoz_bench_liquid_inter's back-tracing: Enright's frames follow their true velocity.
    add_test(NAME liquid_inter_lab COMMAND ${ISOZ_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/liquid_inter_check.py
                                           $<TARGET_FILE:isoz_make_sequence> $<TARGET_FILE:isoz_bench_liquid_inter>
                                           ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endif()
