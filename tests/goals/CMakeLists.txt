intent_test(goals_tests concept_posterior_test.cpp concept_grammar_test.cpp metrics_test.cpp flo_calibration_test.cpp images_test.cpp goal_net_test.cpp cell_head_test.cpp anchored_head_test.cpp flo_test.cpp image_set_test.cpp familiarity_test.cpp baselines_test.cpp options_test.cpp)
target_link_libraries(goals_tests PRIVATE intent_goals opencv_imgcodecs)
# The reused header was compiled as PIC for the library (whose objects also go
# into the Python modules); the tests' sources must be compiled the same way.
set_target_properties(goals_tests PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_compile_options(goals_tests PRIVATE -fPIC)
target_precompile_headers(goals_tests REUSE_FROM intent_goals)
target_compile_definitions(goals_tests PRIVATE INTENT_SOURCE_DIR="${INTENT_ROOT}")
