add_executable(isoz_cli)
set_target_properties(isoz_cli PROPERTIES OUTPUT_NAME isoz)
target_link_libraries(isoz_cli PRIVATE isoz CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(isoz_cli PRIVATE ${ISOZ_WARNINGS})
include(sources.cmake)
# Huge pages for large blocks (huge_pages.cpp). Not under the sanitizers,
# whose own operator new checks every delete.
if(NOT ISOZ_SANITIZE)
  target_sources(isoz_cli PRIVATE huge_pages.cpp)
endif()
