# isoz_core: format, entropy coding, sign octree, codec traversal and Dual Contouring.
# Standard C++ only (no OpenVDB, no OpenMesh) so the decoder can ship alone.
add_library(isoz_core STATIC)
target_include_directories(isoz_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(isoz_core PRIVATE -Wall -Wextra)
add_subdirectory(isoz/core)

# isoz: the encoder side (OpenVDB inputs, TBB-parallel octree building), OpenMesh
# topology and export, and metrics. Everything the command line needs.
add_library(isoz STATIC)
target_include_directories(isoz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isoz PUBLIC isoz_core OpenVDB::openvdb TBB::tbb OpenMeshCore OpenMeshTools ZLIB::ZLIB)
target_compile_options(isoz PRIVATE -Wall -Wextra)
add_subdirectory(isoz/input)
add_subdirectory(isoz/openmesh)
add_subdirectory(isoz/metrics)
