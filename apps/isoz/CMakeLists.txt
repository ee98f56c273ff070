# The isoz command line: an executable that decodes without OpenVDB, and the
# tools module it loads for everything else (tools_module.h).
include(GNUInstallDirs)

add_executable(isoz_cli)
set_target_properties(isoz_cli PROPERTIES OUTPUT_NAME isoz)
target_link_libraries(isoz_cli PRIVATE isoz_core isoz_dc isoz_sequence isoz_openmesh isoz_report CLI11::CLI11
                                       nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_options(isoz_cli PRIVATE ${ISOZ_WARNINGS})
# Where the module lies relative to the installed executable.
file(RELATIVE_PATH _isoz_tools_from_bin "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}/isoz")
target_compile_definitions(isoz_cli PRIVATE ISOZ_TOOLS_MODULE_FROM_BIN="${_isoz_tools_from_bin}/libisoz_tools.so")

add_library(isoz_tools MODULE)
set_target_properties(isoz_tools PROPERTIES OUTPUT_NAME isoz_tools PREFIX lib
                                            LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                                            CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(isoz_tools PRIVATE isoz isoz_report CLI11::CLI11 nlohmann_json::nlohmann_json)
# Only isoz_tools_module() is exported, not the static libraries inside.
target_link_options(isoz_tools PRIVATE -Wl,--exclude-libs,ALL)
target_compile_options(isoz_tools PRIVATE ${ISOZ_WARNINGS})
add_dependencies(isoz_cli isoz_tools)

include(sources.cmake)
# Freed memory kept for reuse (allocator_tuning.cpp).
target_sources(isoz_cli PRIVATE allocator_tuning.cpp)
# Huge pages for large blocks (huge_pages.cpp). Not under the sanitizers,
# whose own operator new checks every delete.
if(NOT ISOZ_SANITIZE)
  target_sources(isoz_cli PRIVATE huge_pages.cpp)
  target_compile_definitions(isoz_cli PRIVATE ISOZ_HUGE_PAGES)
else()
  # Under the sanitizers the module's code is linked in, not loaded:
  # LeakSanitizer's exit check crashes now and then on the dynamic TLS of
  # libraries a process dlopens (TBB's, OpenVDB's), a sanitizer limitation.
  get_target_property(_isoz_tools_sources isoz_tools SOURCES)
  list(REMOVE_ITEM _isoz_tools_sources ${CMAKE_CURRENT_LIST_DIR}/batch.cpp)
  target_sources(isoz_cli PRIVATE ${_isoz_tools_sources})
  target_link_libraries(isoz_cli PRIVATE isoz)
  target_compile_definitions(isoz_cli PRIVATE ISOZ_TOOLS_BUILTIN)
endif()
