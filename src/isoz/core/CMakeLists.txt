add_library(isoz_core STATIC
  entropy/range_coder.cpp
  format/crc32.cpp
  format/stream_format.cpp
  octree/sign_octree.cpp
  octree/octree_build.cpp
  codec/codec.cpp
  codec/local_frame.cpp
  codec/surface_vertices.cpp
)
# Public headers are included as "isoz/...", from src/.
target_include_directories(isoz_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
# Encoder and decoder must round alike (geometry contexts use doubles): no FMA contraction.
target_compile_options(isoz_core PRIVATE ${ISOZ_WARNINGS} -ffp-contract=off)
