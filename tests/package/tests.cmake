# The installed CMake package: `cmake --install` into a fresh prefix, then two
# small projects build against it with find_package(isoz) and run
# (tests/package/consume.cmake). Needs every library and the CLI built.
add_test(NAME isoz_package_consumers
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_LIST_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_test -DCXX=${CMAKE_CXX_COMPILER}
                 "-DGENERATOR=${CMAKE_GENERATOR}" -DDATA=${ISOZ_SHARED_DATA} -DPYTHON=${Python_EXECUTABLE}
                 -DPYTHON_MODULE=$<TARGET_EXISTS:isoz_python>
                 -P ${CMAKE_CURRENT_LIST_DIR}/consume.cmake)
set_tests_properties(isoz_package_consumers PROPERTIES TIMEOUT 300)
