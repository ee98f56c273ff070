# A program that encodes a .vdb file with the installed isoz::isoz (the
# package finds OpenVDB, TBB, OpenMesh, zlib and Embree for it).
cmake_minimum_required(VERSION 3.18)
project(isoz_full_consumer LANGUAGES CXX)

find_package(isoz 0.1 REQUIRED)
add_executable(encode_vdb encode_vdb.cpp)
target_link_libraries(encode_vdb PRIVATE isoz::isoz)
target_compile_features(encode_vdb PRIVATE cxx_std_17)
