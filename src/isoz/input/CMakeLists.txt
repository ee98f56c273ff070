# isoz_input: OpenVDB inputs (.vdb, raw volumes, meshes) and the TBB-parallel octree builder.
add_library(isoz_input STATIC
  dependency_versions.cpp
)
target_link_libraries(isoz_input PUBLIC isoz_core OpenVDB::openvdb TBB::tbb OpenMeshCore ZLIB::ZLIB)
target_compile_options(isoz_input PRIVATE ${ISOZ_WARNINGS})
