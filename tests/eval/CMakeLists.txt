intent_test(eval_tests detection_eval_test.cpp goal_calibration_test.cpp goal_eval_flags_test.cpp goal_families_test.cpp irl_eval_test.cpp irl_eval_methods_test.cpp plan_episodes_test.cpp options_test.cpp)
target_link_libraries(eval_tests PRIVATE intent_eval)
target_compile_definitions(eval_tests PRIVATE INTENT_SOURCE_DIR="${INTENT_ROOT}")
