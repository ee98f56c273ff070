# isoz-decode: the decoder-only command line (standard C++ only; built in
# both builds, and the only program of -DISOZ_DECODER_ONLY=ON).
add_executable(isoz_decode main.cpp mesh_files.cpp stream_info.cpp json_writer.cpp)
set_target_properties(isoz_decode PROPERTIES OUTPUT_NAME isoz-decode)
target_link_libraries(isoz_decode PRIVATE isoz::decoder)
target_compile_options(isoz_decode PRIVATE ${ISOZ_WARNINGS})
