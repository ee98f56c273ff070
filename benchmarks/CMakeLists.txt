# Benchmark programs (run through the scripts in this folder; see README.md there).
add_executable(isoz_bench_codec codec_bench.cpp)
target_link_libraries(isoz_bench_codec PRIVATE isoz CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(isoz_bench_codec PRIVATE ${ISOZ_WARNINGS})

add_executable(isoz_bench_meshing meshing_bench.cpp)
target_link_libraries(isoz_bench_meshing PRIVATE isoz CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(isoz_bench_meshing PRIVATE ${ISOZ_WARNINGS})

# OpenVDB side of peers.sh: reference surfaces (volumeToMesh), .vdb files, dense volumes for ZFP.
add_executable(isoz_bench_vdb_mesh vdb_mesh_bench.cpp)
target_link_libraries(isoz_bench_vdb_mesh PRIVATE isoz CLI11::CLI11 nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_options(isoz_bench_vdb_mesh PRIVATE ${ISOZ_WARNINGS})

# The benchmarks share the command line's timer and memory reading.
foreach(bench isoz_bench_codec isoz_bench_meshing isoz_bench_vdb_mesh)
  if(TARGET ${bench})
    target_include_directories(${bench} PRIVATE ${PROJECT_SOURCE_DIR}/apps/isoz)
  endif()
endforeach()
