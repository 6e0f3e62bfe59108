intent_test(mandril_tests bridge_test.cpp meta_train_test.cpp reward_prior_test.cpp typed_prior_test.cpp implicit_prior_test.cpp options_test.cpp)
target_link_libraries(mandril_tests PRIVATE intent_mandril)
# The reused header was compiled as PIC for the library (whose objects also go
# into the Python modules); the tests' sources must be compiled the same way.
set_target_properties(mandril_tests PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_compile_options(mandril_tests PRIVATE -fPIC)
target_precompile_headers(mandril_tests REUSE_FROM intent_mandril)
target_compile_definitions(mandril_tests PRIVATE INTENT_SOURCE_DIR="${INTENT_ROOT}")
