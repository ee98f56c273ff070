# All third-party dependencies come from Debian packages (see .ci/install-deps.sh).
#
# OpenVDB ships only a find module, in its own folder next to its FindTBB etc.
# Preferring CONFIG packages makes TBB come from oneTBB's own TBBConfig (TBB::tbb).
set(CMAKE_FIND_PACKAGE_PREFER_CONFIG ON)
foreach(dir /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
  if(EXISTS "${dir}/FindOpenVDB.cmake")
    list(APPEND CMAKE_MODULE_PATH "${dir}")
  endif()
endforeach()

find_package(TBB REQUIRED)
find_package(OpenVDB REQUIRED MODULE)
# OpenMeshConfig.cmake has no version file: do not ask for a version.
find_package(OpenMesh REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(ISOZ_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
endif()
