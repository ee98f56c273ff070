# The whole pipeline (input, placement, codec, decoder) against exact surfaces:
# distance bounds derived from the voxel size and the quantisation.
isoz_add_tests(isoz_accuracy_tests isoz_input ${CMAKE_CURRENT_LIST_DIR}/exact_surface_test.cpp)
target_link_libraries(isoz_accuracy_tests PRIVATE isoz_openmesh isoz_metrics)
