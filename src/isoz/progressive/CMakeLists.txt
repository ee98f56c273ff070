# isoz_progressive: progressive decoding as bytes arrive, and rate-distortion curves.
#   stream_decoder.cpp  StreamDecoder: append bytes, current() surface      isoz/stream_decoder.h
#   rd_curve.cpp        cut planning, r/d CSV and the hand-written SVG plot  isoz/progressive/rd_curve.h
# Standard C++ only (it travels with the decoder: isoz_core + isoz_dc).
add_library(isoz_progressive STATIC
  stream_decoder.cpp
  rd_curve.cpp
)
target_link_libraries(isoz_progressive PUBLIC isoz_dc)
target_compile_options(isoz_progressive PRIVATE ${ISOZ_WARNINGS})
