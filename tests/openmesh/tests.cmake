isoz_add_tests(isoz_openmesh_tests isoz_openmesh
  ${CMAKE_CURRENT_LIST_DIR}/topology_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_io_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/convert_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shipped_meshes_test.cpp
)
