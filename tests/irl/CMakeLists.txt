intent_test(irl_tests soft_bellman_test.cpp maxent_irl_test.cpp metrics_test.cpp sprite_irl_test.cpp)
target_link_libraries(irl_tests PRIVATE intent_irl)
