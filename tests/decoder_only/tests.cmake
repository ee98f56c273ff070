# The decoder-only build (-DISOZ_DECODER_ONLY=ON): configured in a fresh folder
# with OpenVDB, TBB and OpenMesh hidden from find_package, built (isoz-decode
# and the decoder libraries only), and checked against this build's `isoz`
# (tests/decoder_only/check.cmake). Needs the full CLI to encode the streams.
add_test(NAME isoz_decoder_only_build
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/decoder_only_test
                 -DCXX=${CMAKE_CXX_COMPILER} "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}" "-DGENERATOR=${CMAKE_GENERATOR}"
                 -DISOZ=$<TARGET_FILE:isoz_cli> -DDATA=${ISOZ_SHARED_DATA}
                 -P ${CMAKE_CURRENT_LIST_DIR}/check.cmake)
set_tests_properties(isoz_decoder_only_build PROPERTIES SKIP_REGULAR_EXPRESSION "shared data not found" TIMEOUT 900)
