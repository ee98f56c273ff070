# The Python module's tests (pytest, Debian's python3-pytest), against the
# build tree's module and the real isoz binary. Three ctest entries, so that
# ctest -j2 runs them side by side.
if(TARGET isoz_python AND NOT ISOZ_SANITIZE)
  set(_isoz_pytest ${CMAKE_COMMAND} -E env PYTHONPATH=${ISOZ_PYTHON_BUILD_DIR} ISOZ_BINARY=$<TARGET_FILE:isoz_cli>
      ISOZ_SHARED_DATA=${ISOZ_SHARED_DATA} ISOZ_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -W ignore::DeprecationWarning)
  foreach(t module mesh_sign dask readme)
    add_test(NAME isoz_python_${t} COMMAND ${_isoz_pytest} ${CMAKE_CURRENT_LIST_DIR}/test_${t}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endforeach()
  set_tests_properties(isoz_python_dask PROPERTIES TIMEOUT 120)
elseif(TARGET isoz_python)
  # The sanitizer build (tests/sanitize.sh): Debian's python3 is not built
  # with AddressSanitizer, so its runtime is preloaded into the interpreter;
  # leaks are not reported (the interpreter's own would be). A subset, to keep
  # the stage's time: numpy volumes of every sample type, strided and
  # negative-stride views (the VolumeView reader), meshes, decodes and hostile
  # streams through the module.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                  OUTPUT_VARIABLE _isoz_asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  add_test(NAME isoz_python_module_asan
           COMMAND ${CMAKE_COMMAND} -E env LD_PRELOAD=${_isoz_asan_runtime}
                   ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
                   PYTHONPATH=${ISOZ_PYTHON_BUILD_DIR} ISOZ_BINARY=$<TARGET_FILE:isoz_cli>
                   ISOZ_SHARED_DATA=${ISOZ_SHARED_DATA} ISOZ_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -W ignore::DeprecationWarning
                   -k "numpy_volume or uint16_volume or mesh_path or decode_gives or untrusted or nearest_bins"
                   ${CMAKE_CURRENT_LIST_DIR}/test_module.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
