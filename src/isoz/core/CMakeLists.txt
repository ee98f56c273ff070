target_sources(isoz_core PRIVATE
  entropy/range_coder.cpp
  format/crc32.cpp
  format/stream_format.cpp
  octree/sign_octree.cpp
  octree/octree_build.cpp
  codec/codec.cpp
)
include(mesh/sources.cmake OPTIONAL)
