# libFuzzer targets, one per reader (make fuzz; scripts/fuzz.sh runs them).
# Only the torch-free sources of the readers are built, with clang's
# -fsanitize=fuzzer on top of ASan + UBSan.
set(INTENT_FUZZ_TARGETS mdp demos world reward scene model_metadata image CACHE INTERNAL "")
foreach(name IN LISTS INTENT_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE intent_worlds)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_sources(fuzz_model_metadata PRIVATE ${INTENT_ROOT}/intent/irl/mandril/model_spec.cpp ${INTENT_ROOT}/intent/goals/goal_net_spec.cpp
  ${INTENT_ROOT}/intent/goals/concept_posterior.cpp ${INTENT_ROOT}/intent/goals/concept_posterior_io.cpp
  ${INTENT_ROOT}/intent/goals/concept_grammar.cpp ${INTENT_ROOT}/intent/goals/concept_unmet.cpp
  ${INTENT_ROOT}/intent/goals/flo_calibration.cpp
  ${INTENT_ROOT}/intent/goals/metrics.cpp)
target_sources(fuzz_image PRIVATE ${INTENT_ROOT}/intent/goals/images.cpp)
target_link_libraries(fuzz_image PRIVATE opencv_imgcodecs)
