# isoz_openmesh: OpenMesh half-edge meshes for topology checks and mesh file I/O.
#   topology.cpp  computeTopology / signedVolume (from the raw face list)   isoz/topology.h
#   mesh_io.cpp   readMesh / writeMesh through OpenMesh's readers, writers   isoz/mesh_io.h
#   convert.cpp   PolygonMesh <-> OpenMesh::PolyMesh_ArrayKernelT<>         isoz/openmesh/convert.h
#   ply_header.cpp  the PLY header grammar, checked before OpenMesh reads one  isoz/openmesh/ply_header.h
#   line_endings.cpp  CR-only text files copied with LF line endings          isoz/openmesh/line_endings.h
#   stl_file.cpp  binary or ASCII STL, and its triangle count                isoz/openmesh/stl_file.h
add_library(isoz_openmesh STATIC
  topology.cpp
  mesh_io.cpp
  convert.cpp
  ply_header.cpp
  gzip_file.cpp
  line_endings.cpp
  stl_file.cpp
)
target_link_libraries(isoz_openmesh PUBLIC isoz_dc OpenMeshCore OpenMeshTools ZLIB::ZLIB)
target_compile_options(isoz_openmesh PRIVATE ${ISOZ_WARNINGS})
