cmake_minimum_required(VERSION 3.18)
project(isoz VERSION 0.1.0 LANGUAGES CXX)

# Guarded so that -DCMAKE_CXX_STANDARD=... on the command line still wins.
if(NOT DEFINED CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The decoder alone (isoz::decoder and isoz-decode): a C++17 compiler, CMake
# and threads, nothing else (no OpenVDB, TBB, OpenMesh, Boost, pybind11,
# Embree). What a stand-alone or WebAssembly decoder builds (web/).
option(ISOZ_DECODER_ONLY "Build only the standard-C++ decoder library and isoz-decode" OFF)
option(ISOZ_BUILD_TESTS "Build the Catch2 test suite" ON)
option(ISOZ_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(ISOZ_BUILD_PYTHON "Build the Python module isoz (when pybind11 and Python 3 are found)" ON)
# The static libraries also go into shared objects: the Python module, and
# consumers' shared libraries through the installed package.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# AddressSanitizer + UndefinedBehaviorSanitizer for everything built here
# (tests/sanitize.sh builds and runs the tests so in a separate folder).
# Undefined behaviour aborts, so a test that hits it fails.
option(ISOZ_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ISOZ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # False positives in third-party headers (see the file), for clang; other
  # compilers have no ignorelist and may report them.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/cmake/sanitize-ignorelist.txt)
  else()
    message(WARNING "ISOZ_SANITIZE without clang: no sanitizer ignorelist, so UBSan may report TBB's known false "
                    "positive (cmake/sanitize-ignorelist.txt)")
  endif()
endif()

# libFuzzer targets (tests/fuzz; tests/fuzz/run.sh builds and runs one). The
# whole build gets the sanitizers too, and stream CRCs go unchecked
# (ISOZ_FUZZING_SKIP_CRC) so that mutated bytes reach the decoder instead of
# stopping at the CRC. Never ship such a build.
# ISOZ_FUZZ_ASAN=OFF leaves AddressSanitizer out (UBSan only): several times
# the executions a second, for long runs; the ASan runs find memory errors.
option(ISOZ_FUZZ "Build the libFuzzer targets (clang); a fuzzing build does not check CRCs" OFF)
option(ISOZ_FUZZ_ASAN "Fuzzing build with AddressSanitizer (with UBSan either way)" ON)
if(ISOZ_FUZZ)
  if(ISOZ_FUZZ_ASAN AND NOT ISOZ_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  elseif(NOT ISOZ_SANITIZE)
    add_compile_options(-fsanitize=undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=undefined)
  endif()
  if(NOT ISOZ_SANITIZE)
    add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/cmake/sanitize-ignorelist.txt)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_compile_definitions(ISOZ_FUZZING_SKIP_CRC=1)
  add_compile_definitions(ISOZ_FUZZING_BUILD=1)  # src/isoz/input/vdb_sandbox.cpp: the child leaves libFuzzer out
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
set(ISOZ_WARNINGS -Wall -Wextra)
if(ISOZ_DECODER_ONLY)
  # src/ builds the standard-C++ libraries only; no tests, Python, benchmarks.
  if(EMSCRIPTEN)
    # The WebAssembly decoder (web/build.sh): exceptions in every file, as WebAssembly's.
    add_compile_options(-fwasm-exceptions)
    add_link_options(-fwasm-exceptions)
    # Size: every file at -Os, the decoder's hot files with inlining back (web/CMakeLists.txt
    # lists them) and the link (wasm-opt) at -O3; a link at -Os makes decoding 3-4x slower.
    add_compile_options(-Os)
    add_link_options(-O3)
    add_subdirectory(src)
    add_subdirectory(web)
    return()
  endif()
  add_subdirectory(src)
  add_subdirectory(apps/isoz_decode)
  include(IsozInstall)
  return()
endif()

include(IsozDependencies)
add_subdirectory(src)
add_subdirectory(apps)
if(ISOZ_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(IsozInstall)
if(ISOZ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ISOZ_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(ISOZ_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
