intent_test(cli_tests cli_test.cpp cli_goals_and_plans_test.cpp cli_bad_input_test.cpp cli_task_set_test.cpp cli_image_set_test.cpp)
target_link_libraries(cli_tests PRIVATE intent_worlds opencv_imgcodecs)
target_compile_definitions(cli_tests PRIVATE INTENT_BINARY="$<TARGET_FILE:intent>" INTENT_SOURCE_DIR="${INTENT_ROOT}")
add_dependencies(cli_tests intent intent-torch)
