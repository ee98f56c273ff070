add_library(isoz_core STATIC
  entropy/range_coder.cpp
  format/crc32.cpp
  format/stream_format.cpp
  format/stream_layout.cpp
  format/substreams.cpp
  octree/sign_octree.cpp
  octree/octree_build.cpp
  octree/bricks.cpp
  octree/point_signs.cpp
  reference/motion_field.cpp
  reference/smooth_motion.cpp
  reference/smooth_fit_system.cpp
  reference/reference_planes.cpp
  reference/plane_fit.cpp
  reference/vertex_reference.cpp
  codec/codec.cpp
  codec/encode_stream.cpp
  codec/decode_checks.cpp
  codec/decode_stream.cpp
  codec/geometry_coding.cpp
  codec/geometry_traversal.cpp
  codec/tangent_flags.cpp
  codec/clamped_tangents.cpp
  codec/referenced_normal_rdo.cpp
  codec/local_frame.cpp
  codec/surface_vertices.cpp
  util/parallel_for.cpp
  util/sparse_bit_grid.cpp
  util/symmetric_eigen3.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(isoz_core PUBLIC Threads::Threads)
# Public headers are included as "isoz/...", from src/.
target_include_directories(isoz_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
# Encoder and decoder must round alike (geometry contexts use doubles): no FMA contraction.
target_compile_options(isoz_core PRIVATE ${ISOZ_WARNINGS} -ffp-contract=off)
