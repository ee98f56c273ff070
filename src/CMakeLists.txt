# The libraries, from the portable core outwards (docs/ARCHITECTURE.md):
#
#   isoz_core      format, entropy coding, sign octree, codec traversal     std C++ only
#   isoz_dc        Dual Contouring of any (partial) octree into arrays      std C++ only
#   isoz_sequence  time sequences (.isozs): inter-frame coding              std C++ only
#   isoz_input     OpenVDB inputs and the TBB-parallel octree builder       OpenVDB, TBB
#   isoz_levelset  decoded surfaces as OpenVDB level sets (decode -o .vdb)   OpenVDB, TBB
#   isoz_openmesh  half-edge meshes: topology checks, mesh file I/O         OpenMesh
#   isoz_metrics   Metro-style surface distance                             Embree, TBB
#   isoz_report    what isoz reports about a stream (info, encode, Python)   nlohmann/json
#   isoz           everything above (what the command line links)
#
# The first two are what a stand-alone decoder (or a WebAssembly build) needs.


# Each module folder defines its own library target in its CMakeLists.txt.
set(_isoz_decoder_modules core core/mesh core/sequence progressive)
foreach(module ${_isoz_decoder_modules})
  add_subdirectory(isoz/${module})
endforeach()

# isoz::decoder: the standard-C++ decoder, in both builds (ISOZ_DECODER_ONLY
# builds nothing else).
add_library(isoz_decoder INTERFACE)
target_link_libraries(isoz_decoder INTERFACE isoz_core isoz_dc isoz_sequence isoz_progressive)
set_target_properties(isoz_decoder PROPERTIES EXPORT_NAME decoder)
add_library(isoz::decoder ALIAS isoz_decoder)
if(ISOZ_DECODER_ONLY)
  return()
endif()

foreach(module input levelset openmesh metrics render report)
  add_subdirectory(isoz/${module})
endforeach()

add_library(isoz INTERFACE)
foreach(lib isoz_core isoz_dc isoz_sequence isoz_input isoz_levelset isoz_openmesh isoz_metrics isoz_progressive isoz_render
           isoz_report)
  if(TARGET ${lib})
    target_link_libraries(isoz INTERFACE ${lib})
  endif()
endforeach()
