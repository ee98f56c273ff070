# isoz_levelset: decoded surfaces as OpenVDB level sets (decode -o x.vdb):
# the narrow band computed where the mesh is made, brick by brick.
add_library(isoz_levelset STATIC
  narrow_band.cpp
  band_dispatch.cpp
  band_grid.cpp
  split_triangles.cpp
  mesh_level_set.cpp
  mesh_pieces.cpp
  vdb_transform.cpp
  parallel_leaf_write.cpp
)
target_link_libraries(isoz_levelset PUBLIC isoz_core isoz_dc OpenVDB::openvdb TBB::tbb)
target_compile_options(isoz_levelset PRIVATE ${ISOZ_WARNINGS})

# The band's builder (narrow_band.cpp) keeps its bits on every CPU: no FMA
# contraction (the x86-64-v3 copy below has FMA; clang contracts a * b + c
# by default, GCC across statements). Without errno, std::sqrt is one
# instruction, not a test and a library call for negative arguments (the
# band never reads errno; the values are the same).
set(_isoz_band_flags -ffp-contract=off -fno-math-errno)
set_source_files_properties(narrow_band.cpp PROPERTIES COMPILE_OPTIONS "${_isoz_band_flags}")

# On x86-64, narrow_band.cpp a second time for x86-64-v3 (band_target_begin.h),
# picked at run time by band_dispatch.cpp. Other processors and compilers
# build the baseline only.
set(_isoz_band_x86_64 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_SIZEOF_VOID_P EQUAL 8
   AND CMAKE_CXX_COMPILER_ID MATCHES "Clang|GNU" AND NOT EMSCRIPTEN)
  set(_isoz_band_x86_64 ON)
endif()
option(ISOZ_BAND_DISPATCH "x86-64: also build the narrow band for x86-64-v3, chosen at run time" ${_isoz_band_x86_64})
if(ISOZ_BAND_DISPATCH AND _isoz_band_x86_64)
  add_library(isoz_levelset_band_x86_64_v3 OBJECT narrow_band.cpp)
  target_link_libraries(isoz_levelset_band_x86_64_v3 PRIVATE isoz_core TBB::tbb)
  target_compile_definitions(isoz_levelset_band_x86_64_v3 PRIVATE ISOZ_BAND_TARGET_X86_64_V3 ISOZ_BAND_HAS_X86_64_V3)
  target_compile_options(isoz_levelset_band_x86_64_v3 PRIVATE ${ISOZ_WARNINGS})
  target_sources(isoz_levelset PRIVATE $<TARGET_OBJECTS:isoz_levelset_band_x86_64_v3>)
  target_compile_definitions(isoz_levelset PRIVATE ISOZ_BAND_HAS_X86_64_V3)
endif()
