# The Python module `isoz` (pybind11): python/isoz/__init__.py over the
# extension isoz._isoz. Built into ${CMAKE_BINARY_DIR}/python, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import isoz"
# works from the build tree; installed into ISOZ_PYTHON_INSTALL_DIR.
#
# Debian's interpreter is /usr/bin/python3 (a pyenv python3 first on PATH
# cannot see Debian's numpy and pyopenvdb): it is preferred unless
# Python_EXECUTABLE says otherwise.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "isoz: no Python module (pybind11 or Python 3 development files not found; Debian: pybind11-dev python3-dev)")
  return()
endif()

# OpenVDB's Python binding (python3-openvdb) is Boost.Python. With
# Boost.Python's headers and library a FloatGrid crosses between the two
# bindings in memory (pyopenvdb_bridge.cpp); without them the module goes
# through a temporary .vdb file.
set(_isoz_boost_python "python${Python_VERSION_MAJOR}${Python_VERSION_MINOR}")
find_package(Boost 1.70 QUIET COMPONENTS ${_isoz_boost_python})

pybind11_add_module(isoz_python MODULE isoz_module.cpp)
set_target_properties(isoz_python PROPERTIES OUTPUT_NAME _isoz LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/isoz)
target_link_libraries(isoz_python PRIVATE isoz_input isoz_levelset isoz_progressive isoz_sequence isoz_openmesh isoz_report
                                          nlohmann_json::nlohmann_json)
target_compile_options(isoz_python PRIVATE ${ISOZ_WARNINGS})
if(Boost_FOUND AND TARGET Boost::${_isoz_boost_python})
  target_sources(isoz_python PRIVATE pyopenvdb_bridge.cpp)
  target_link_libraries(isoz_python PRIVATE Boost::${_isoz_boost_python})
  target_compile_definitions(isoz_python PRIVATE ISOZ_PYOPENVDB_BRIDGE=1)
  message(STATUS "isoz: Python module with the in-memory pyopenvdb bridge (Boost.Python ${Boost_VERSION})")
else()
  message(STATUS "isoz: Python module; pyopenvdb grids go through temporary files (no Boost.Python: libboost-python-dev)")
endif()

# The pure-Python part, next to the extension.
foreach(f __init__.py)
  configure_file(isoz/${f} ${CMAKE_BINARY_DIR}/python/isoz/${f} COPYONLY)
endforeach()

set(ISOZ_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the isoz package (relative to the prefix; Debian's layout)")
install(TARGETS isoz_python LIBRARY DESTINATION ${ISOZ_PYTHON_INSTALL_DIR}/isoz)
install(FILES isoz/__init__.py DESTINATION ${ISOZ_PYTHON_INSTALL_DIR}/isoz)
set(ISOZ_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
