# isoz_levelset: decoded surfaces as OpenVDB level sets (decode -o x.vdb):
# the narrow band computed where the mesh is made, brick by brick.
add_library(isoz_levelset STATIC
  narrow_band.cpp
  band_grid.cpp
  split_triangles.cpp
  mesh_level_set.cpp
  mesh_pieces.cpp
  vdb_transform.cpp
  parallel_leaf_write.cpp
)
target_link_libraries(isoz_levelset PUBLIC isoz_core isoz_dc OpenVDB::openvdb TBB::tbb)
target_compile_options(isoz_levelset PRIVATE ${ISOZ_WARNINGS})
