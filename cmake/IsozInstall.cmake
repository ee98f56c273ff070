# Install rules and the CMake package (cmake --install build --prefix P):
#
#   P/bin/isoz                          the command line (decode, info, stats)
#   P/lib/isoz/libisoz_tools.so         ... and the module it loads for the other commands
#   P/lib/libisoz_*.a                   the libraries (position independent)
#   P/include/isoz/...                  the public headers (and the internal ones they include)
#   P/lib/cmake/isoz/isozConfig.cmake   find_package(isoz):
#       isoz::decoder  isoz_core + isoz_dc + isoz_sequence + isoz_progressive: standard C++ only,
#                      decodeSurface (decoder.h), StreamDecoder (stream_decoder.h), SequenceDecoder (sequence.h)
#       isoz::isoz     everything (input.h, encode.h, mesh_io.h, distance.h, report/ ...); the
#                      config finds OpenVDB, TBB, OpenMesh, zlib, Embree and nlohmann_json for the consumer
#   `find_package(isoz COMPONENTS decoder)` looks for none of those.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ISOZ_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/isoz" CACHE STRING "Where isozConfig.cmake is installed")

# isoz_core names its include folder by absolute path (src/isoz/core/CMakeLists.txt);
# an installed target must name the installed one instead.
set_property(TARGET isoz_core PROPERTY INTERFACE_INCLUDE_DIRECTORIES
             "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>" "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")

# isoz::decoder (isoz_decoder) is defined in src/CMakeLists.txt.
set(ISOZ_DECODER_LIBRARIES isoz_core isoz_dc isoz_sequence isoz_progressive isoz_decoder)
install(TARGETS ${ISOZ_DECODER_LIBRARIES} EXPORT isozDecoderTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS isoz_decode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT isozDecoderTargets NAMESPACE isoz:: DESTINATION ${ISOZ_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/isozConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/isozConfig.cmake INSTALL_DESTINATION ${ISOZ_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/isozConfigVersion.cmake
                                  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isozConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/isozConfigVersion.cmake
        DESTINATION ${ISOZ_INSTALL_CMAKEDIR})
if(ISOZ_DECODER_ONLY)
  # The headers of the decoder's folders (the full build installs them all).
  install(FILES ${PROJECT_SOURCE_DIR}/src/isoz/codec.h ${PROJECT_SOURCE_DIR}/src/isoz/decoder.h
                ${PROJECT_SOURCE_DIR}/src/isoz/stream_decoder.h ${PROJECT_SOURCE_DIR}/src/isoz/sequence.h
                ${PROJECT_SOURCE_DIR}/src/isoz/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isoz)
  foreach(dir core progressive)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/isoz/${dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isoz
            FILES_MATCHING PATTERN "*.h")
  endforeach()
  return()
endif()

add_library(isoz::isoz ALIAS isoz)
set(ISOZ_FULL_LIBRARIES isoz_input isoz_levelset isoz_openmesh isoz_metrics isoz_render isoz_report isoz)
install(TARGETS ${ISOZ_FULL_LIBRARIES} EXPORT isozTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS isoz_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS isoz_tools LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/isoz)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/isoz DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")

install(EXPORT isozTargets NAMESPACE isoz:: DESTINATION ${ISOZ_INSTALL_CMAKEDIR})
