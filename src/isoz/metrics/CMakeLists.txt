# isoz_metrics: Metro-style symmetric surface distance (isoz/distance.h).
# Closest points come from Embree 3 point queries (BVH in float, exact
# double-precision point-triangle distance in the callback); TBB runs the
# queries in parallel. Embree's config finds TBB itself (TBB::tbb).
find_package(embree 3 CONFIG REQUIRED)

add_library(isoz_metrics STATIC
  distance.cpp
  triangle_index.cpp
)
target_link_libraries(isoz_metrics PUBLIC isoz_dc PRIVATE embree TBB::tbb)
target_compile_options(isoz_metrics PRIVATE ${ISOZ_WARNINGS})
