# cmake -P check.cmake: builds isoz with -DISOZ_DECODER_ONLY=ON in WORK, with
# OpenVDB, TBB and OpenMesh hidden from find_package, then checks that its
# isoz-decode writes the same files as the full build's `isoz decode` (binary
# and ascii PLY, OBJ and OFF byte for byte: one writer, core/mesh/mesh_writer.h; a whole
# stream of 64 bricks, a prefix, a sequence frame), reports the same `info
# --json` and `info --headers --json`, and the same `info --headers` text (a cut sequence too), rejects a corrupt stream with the decoder's error, and links none
# of the libraries the decoder must not need.
# Variables: SOURCE, WORK, CXX, LAUNCHER (may be empty), GENERATOR, ISOZ (the full CLI), DATA.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

set(vdb "${DATA}/vdb/eight_ls_128.vdb")
set(sphere "${DATA}/vdb/sphere.vdb")
if(NOT EXISTS "${vdb}" OR NOT EXISTS "${sphere}")
  message("shared data not found: ${vdb}")  # the test's SKIP_REGULAR_EXPRESSION
  return()
endif()

file(REMOVE_RECURSE "${WORK}")
set(build "${WORK}/build")
set(launcher "")
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run(${CMAKE_COMMAND} -S "${SOURCE}" -B "${build}" -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${CXX} ${launcher} -DISOZ_DECODER_ONLY=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_OpenVDB=ON -DCMAKE_DISABLE_FIND_PACKAGE_TBB=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_OpenMesh=ON --no-warn-unused-cli)
run(${CMAKE_COMMAND} --build "${build}" --target isoz_decode)
set(dec "${build}/apps/isoz_decode/isoz-decode")

# Nothing of the full build's dependencies was looked for, or is linked.
file(READ "${build}/CMakeCache.txt" cache)
foreach(dep OpenVDB TBB OpenMesh Boost pybind11 embree CLI11 nlohmann_json ZLIB)
  string(REGEX MATCH "\n${dep}_DIR:PATH=([^\n]*)" found "${cache}")
  if(found AND NOT CMAKE_MATCH_1 MATCHES "NOTFOUND$")
    message(FATAL_ERROR "the decoder-only build found ${dep} (${CMAKE_MATCH_1})")
  endif()
endforeach()
run(ldd "${dec}")
if(out MATCHES "(openvdb|tbb|OpenMesh|boost|embree|python|libz\\.)")
  message(FATAL_ERROR "isoz-decode links ${CMAKE_MATCH_1}:\n${out}")
endif()

# The streams: 64 bricks (so the whole-stream decode goes brick by brick), and a sequence of 3 frames.
set(stream "${WORK}/eight.isoz")
set(sequence "${WORK}/sphere.isozs")
run("${ISOZ}" encode "${vdb}" --brick-level 3 -o "${stream}" -q)
run("${ISOZ}" encode "${sphere}" "${sphere}" "${sphere}" --sequence -o "${sequence}" -q)

function(same a b what)
  file(SHA256 "${a}" ha)
  file(SHA256 "${b}" hb)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "${what}: isoz-decode wrote ${b}, not the same bytes as isoz's ${a}")
  endif()
endfunction()

foreach(case "whole.ply" "whole_ascii.ply;--ascii" "whole.obj" "whole.off" "prefix.ply;--bytes;2500"
             "prefix.obj;--bytes;2500" "whole_tri.ply;--triangulate")
  set(options ${case})
  list(POP_FRONT options name)
  run("${ISOZ}" decode "${stream}" -o "${WORK}/full_${name}" ${options} -q)
  run("${dec}" decode "${stream}" -o "${WORK}/dec_${name}" ${options} -q)
  same("${WORK}/full_${name}" "${WORK}/dec_${name}" "${name} ${options}")
endforeach()
run("${ISOZ}" decode "${sequence}" --frame 2 -o "${WORK}/full_frame2.ply" -q)
run("${dec}" decode "${sequence}" --frame 2 -o "${WORK}/dec_frame2.ply" -q)
same("${WORK}/full_frame2.ply" "${WORK}/dec_frame2.ply" "sequence frame 2")

# info --json: every key of the full build's, with the same values.
run("${ISOZ}" info "${stream}" --json)
set(full "${out}")
run("${dec}" info "${stream}" --json)
set(mine "${out}")
string(JSON n LENGTH "${full}")
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON key MEMBER "${full}" ${i})
  string(JSON va GET "${full}" ${key})
  string(JSON vb ERROR_VARIABLE missing GET "${mine}" ${key})
  if(missing OR NOT va STREQUAL vb)
    # Numbers may be printed with other digits: compare them as JSON does.
    string(JSON equal ERROR_VARIABLE why EQUAL "${va}" "${vb}")
    if(missing OR NOT equal)
      message(FATAL_ERROR "info --json: ${key} is ${va} in isoz, '${vb}' in isoz-decode ${missing}")
    endif()
  endif()
endforeach()
run("${dec}" info "${sequence}" --json)
string(JSON frames LENGTH "${out}" frames)
string(JSON v0 GET "${out}" frames 0 vertices)
if(NOT frames EQUAL 3 OR v0 LESS 1000)
  message(FATAL_ERROR "info --json of the sequence: ${out}")
endif()

# info --headers --json: the same object as the full build's (one code,
# report/headers_fields.h), for the stream, the sequence and the sequence cut
# short (frames as far as they go, the last cut: still exit 0).
file(SIZE "${sequence}" size)
math(EXPR cut "${size} - 100")  # inside the last frame's stream
run(sh -c "head -c ${cut} '${sequence}' > '${WORK}/cut.isozs'")
foreach(file "${stream}" "${sequence}" "${WORK}/cut.isozs")
  run("${ISOZ}" info "${file}" --headers --json)
  set(full "${out}")
  run("${dec}" info "${file}" --headers --json)
  string(JSON equal ERROR_VARIABLE why EQUAL "${full}" "${out}")
  if(NOT equal)
    message(FATAL_ERROR "info --headers --json of ${file}: isoz gives\n${full}\nisoz-decode gives\n${out}\n${why}")
  endif()
endforeach()
string(JSON complete GET "${out}" complete)
string(JSON cutFrames LENGTH "${out}" frames)
if(complete OR NOT cutFrames EQUAL 3)
  message(FATAL_ERROR "info --headers --json of the cut sequence: ${out}")
endif()
# info --headers as text: the same lines too (report/headers_fields.h: the
# sizes with their units, "12.3 kB", where isoz-decode printed "12345 B").
foreach(file "${stream}" "${sequence}" "${WORK}/cut.isozs")
  run("${ISOZ}" info "${file}" --headers)
  set(full "${out}")
  run("${dec}" info "${file}" --headers)
  if(NOT full STREQUAL out)
    message(FATAL_ERROR "info --headers of ${file}: isoz prints\n${full}\nisoz-decode prints\n${out}")
  endif()
endforeach()
if(NOT out MATCHES "\ntotal +[0-9.]+ kB, ")
  message(FATAL_ERROR "info --headers of the cut sequence: no size in kB on its total line:\n${out}")
endif()

# A corrupt stream (ten bytes of the first chunk overwritten: its CRC fails):
# one clear error, exit 1.
file(COPY_FILE "${stream}" "${WORK}/corrupt.isoz")
run(sh -c "printf '\\377\\377\\377\\377\\377\\377\\377\\377\\377\\377' | dd of='${WORK}/corrupt.isoz' bs=1 seek=120 conv=notrunc 2>/dev/null")
file(SHA256 "${WORK}/corrupt.isoz" hc)
file(SHA256 "${stream}" hs)
if(hc STREQUAL hs)
  message(FATAL_ERROR "the corrupt copy was not changed")
endif()
execute_process(COMMAND "${dec}" decode "${WORK}/corrupt.isoz" -o "${WORK}/corrupt.ply" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "^isoz: error: [^\n]+\n$")
  message(FATAL_ERROR "a corrupt stream: exit ${rc}, stderr '${err}' (expected exit 1 and one line 'isoz: error: ...')")
endif()
message("decoder-only build: same files as isoz (bricks, prefix, sequence frame, PLY/OBJ/OFF), same info and "
        "info --headers (JSON and text); "
        "corrupt stream: ${err}")
