intent_test(worlds_tests formats_test.cpp grid_world_test.cpp grid_tasks_test.cpp sprite_world_test.cpp tabletop_test.cpp fuzz_regression_test.cpp nav2d_test.cpp options_test.cpp)
target_link_libraries(worlds_tests PRIVATE intent_worlds opencv_imgcodecs)
target_compile_definitions(worlds_tests PRIVATE INTENT_SOURCE_DIR="${INTENT_ROOT}")
