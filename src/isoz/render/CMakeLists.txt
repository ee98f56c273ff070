# isoz_render: offscreen pictures of decoded surfaces (isoz/render/render.h).
#   raster.cpp  camera fitting, z-buffered flat-shaded triangle rasteriser
#   font.cpp    the built-in 5x7 bitmap font for labels
#   png.cpp     PNG writer (and reader, for tests) on zlib
# Standard C++ plus zlib; PolygonMesh comes from isoz_dc (standard C++ only).
add_library(isoz_render STATIC
  raster.cpp
  font.cpp
  png.cpp
)
target_link_libraries(isoz_render PUBLIC isoz_dc PRIVATE ZLIB::ZLIB)
target_compile_options(isoz_render PRIVATE ${ISOZ_WARNINGS})
