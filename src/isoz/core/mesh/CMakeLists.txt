# isoz_dc: Dual Contouring of a (partial) sign octree into plain arrays. Standard C++ only.
add_library(isoz_dc STATIC
  brick_surface.cpp
  decode_surface.cpp
  salvage_surface.cpp
  polygon_mesh.cpp
  dual_contour.cpp
  sign_topology.cpp
  vertex_split.cpp
  mesh_writer.cpp
)
target_link_libraries(isoz_dc PUBLIC isoz_core)
target_compile_options(isoz_dc PRIVATE ${ISOZ_WARNINGS})
