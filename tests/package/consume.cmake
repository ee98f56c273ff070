# cmake -P consume.cmake: installs the build tree into a fresh prefix, then
# builds and runs the two consumer projects against it (tests/package/).
# Variables: BUILD_DIR, SOURCE, WORK, CXX, GENERATOR, DATA, PYTHON,
# PYTHON_MODULE (1 when the build has the Python module).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

set(vdb "${DATA}/vdb/sphere.vdb")
if(NOT EXISTS "${vdb}")
  # A data test never skips: missing data fails it (tests/support/shared_data.h).
  message(FATAL_ERROR "shared data file ${vdb} is missing (configure with -DISOZ_SHARED_DATA=/path/to/shared/data)")
endif()

file(REMOVE_RECURSE "${WORK}")
set(prefix "${WORK}/prefix")
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(f bin/isoz include/isoz/decoder.h include/isoz/input.h lib/cmake/isoz/isozConfig.cmake
          lib/cmake/isoz/isozConfigVersion.cmake lib/libisoz_core.a)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()

# The installed CLI writes the reference stream.
run("${prefix}/bin/isoz" encode "${vdb}" -o "${WORK}/cli.isoz" -q)
run("${prefix}/bin/isoz" info "${WORK}/cli.isoz" --json)
string(JSON vertices GET "${out}" vertices)

foreach(consumer decoder_consumer full_consumer)
  run(${CMAKE_COMMAND} -S "${SOURCE}/${consumer}" -B "${WORK}/${consumer}" -G "${GENERATOR}"
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_PREFIX_PATH=${prefix}")
  run(${CMAKE_COMMAND} --build "${WORK}/${consumer}")
endforeach()

run("${WORK}/decoder_consumer/decode_stream" "${WORK}/cli.isoz")
if(NOT out MATCHES "^vertices ${vertices} faces [0-9]+ complete 1 same 1")
  message(FATAL_ERROR "decode_stream: ${out} (isoz info: ${vertices} vertices)")
endif()
run("${WORK}/decoder_consumer/decode_stream" "${WORK}/cli.isoz" 500)
if(NOT out MATCHES "complete 0")
  message(FATAL_ERROR "decode_stream of a prefix: ${out}")
endif()

run("${WORK}/full_consumer/encode_vdb" "${vdb}" "${WORK}/consumer.isoz")
if(NOT out MATCHES "^[0-9]+ bytes, [0-9.]+ bits/vertex")  # isoz_report's fields, through the package
  message(FATAL_ERROR "encode_vdb: ${out}")
endif()
file(SHA256 "${WORK}/cli.isoz" a)
file(SHA256 "${WORK}/consumer.isoz" b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "encode_vdb wrote other bytes than isoz encode")
endif()

# The installed Python module imports from the prefix. A build with the
# module (PYTHON_MODULE) must install it: its absence is the failure to catch.
if(PYTHON_MODULE AND NOT EXISTS "${prefix}/lib/python3/dist-packages/isoz/__init__.py")
  message(FATAL_ERROR "the build has the Python module, but the install has no "
                      "${prefix}/lib/python3/dist-packages/isoz/__init__.py")
endif()
if(PYTHON_MODULE)
  run(${CMAKE_COMMAND} -E env "PYTHONPATH=${prefix}/lib/python3/dist-packages" ${PYTHON} -c
      "import isoz\nprint(isoz.__file__)\nprint(isoz.info(open('${WORK}/cli.isoz', 'rb').read())['vertices'])")
  if(NOT out MATCHES "^${prefix}/lib/python3/dist-packages/isoz/__init__.py\n${vertices}\n")
    message(FATAL_ERROR "installed Python module: ${out}")
  endif()
endif()
message("consumers built and run against ${prefix}: ${vertices} vertices, same bytes")
