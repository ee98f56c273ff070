# The Python module's tests (pytest, Debian's python3-pytest), against the
# build tree's module and the real isoz binary. Three ctest entries, so that
# ctest -j2 runs them side by side.
if(TARGET isoz_python)
  set(_isoz_pytest ${CMAKE_COMMAND} -E env PYTHONPATH=${ISOZ_PYTHON_BUILD_DIR} ISOZ_BINARY=$<TARGET_FILE:isoz_cli>
      ISOZ_SHARED_DATA=${ISOZ_SHARED_DATA} ISOZ_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -W ignore::DeprecationWarning)
  foreach(t module mesh_sign dask readme)
    add_test(NAME isoz_python_${t} COMMAND ${_isoz_pytest} ${CMAKE_CURRENT_LIST_DIR}/test_${t}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endforeach()
  set_tests_properties(isoz_python_dask PROPERTIES TIMEOUT 120)
endif()
