# The executable: decode, info and stats, and the loader of the module.
target_sources(isoz_cli PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/main.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tools_module_loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_info.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_decode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_stats.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sequence_commands.cpp
  ${CMAKE_CURRENT_LIST_DIR}/batch.cpp
)
# The tools module: the commands that read inputs or measure distances.
target_sources(isoz_tools PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/tools_module.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_encode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/list_grids.cpp
  ${CMAKE_CURRENT_LIST_DIR}/encode_sequence.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_distance.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_rd.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_render.cpp
  ${CMAKE_CURRENT_LIST_DIR}/batch.cpp
)
