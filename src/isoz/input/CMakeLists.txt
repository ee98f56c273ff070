# isoz_input: OpenVDB inputs (.vdb, raw volumes, meshes) and the TBB-parallel octree builder.
add_library(isoz_input STATIC
  dependency_versions.cpp
  load_input.cpp
  vdb_input.cpp
  vdb_grid_choice.cpp
  vdb_sandbox.cpp
  raw_volume.cpp
  mesh_input.cpp
  winding_number.cpp
  point_winding.cpp
  point_cloud.cpp
  mesh_classify.cpp
  winding_sign.cpp
  mesh_sign.cpp
  mesh_coverage.cpp
  mesh_level_set.cpp
  grid_transform.cpp
  inside_mask.cpp
  surface_cells.cpp
  octree_builder.cpp
  vertex_placement.cpp
  encode_input.cpp
)
target_link_libraries(isoz_input PUBLIC isoz_core isoz_dc isoz_sequence isoz_openmesh OpenVDB::openvdb TBB::tbb OpenMeshCore ZLIB::ZLIB)
target_compile_options(isoz_input PRIVATE ${ISOZ_WARNINGS})
