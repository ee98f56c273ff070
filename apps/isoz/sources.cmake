target_sources(isoz_cli PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/main.cpp
)
