add_executable(isoz_cli)
set_target_properties(isoz_cli PROPERTIES OUTPUT_NAME isoz)
target_link_libraries(isoz_cli PRIVATE isoz CLI11::CLI11)
include(sources.cmake)
