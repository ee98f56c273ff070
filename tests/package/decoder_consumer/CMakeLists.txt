# A program that decodes .isoz streams with the installed isoz::decoder:
# standard C++ only, so OpenVDB, TBB and OpenMesh are kept out on purpose.
cmake_minimum_required(VERSION 3.18)
project(isoz_decoder_consumer LANGUAGES CXX)
set(CMAKE_DISABLE_FIND_PACKAGE_OpenVDB TRUE)
set(CMAKE_DISABLE_FIND_PACKAGE_TBB TRUE)
set(CMAKE_DISABLE_FIND_PACKAGE_OpenMesh TRUE)

find_package(isoz 0.1 REQUIRED COMPONENTS decoder)
add_executable(decode_stream decode_stream.cpp)
target_link_libraries(decode_stream PRIVATE isoz::decoder)
target_compile_features(decode_stream PRIVATE cxx_std_17)
