intent_test(irl_tests soft_bellman_test.cpp sweep_loops_test.cpp maxent_irl_test.cpp deep_maxent_test.cpp feature_reward_test.cpp metrics_test.cpp sprite_irl_test.cpp numeric_edge_cases_test.cpp laplace_test.cpp options_test.cpp experts_test.cpp linear_map_test.cpp)
target_link_libraries(irl_tests PRIVATE intent_irl intent_limit_kernel)

# A build with several variants of the sweep loops (intent/irl/sweep_loops.hpp) runs the widest this CPU
# runs; the module's tests (the solver's, and the experts' whose hard backup is a variant loop too) run
# again on each variant, skipped where the CPU lacks its instructions.
get_property(sweep_variants GLOBAL PROPERTY INTENT_SWEEP_VARIANT_NAMES)
list(LENGTH sweep_variants sweep_variant_count)
if(sweep_variant_count GREATER 1)
  foreach(variant ${sweep_variants})
    add_test(NAME SweepLoops.IrlTestsPassOn.${variant} COMMAND irl_tests)
    set_tests_properties(SweepLoops.IrlTestsPassOn.${variant} PROPERTIES ENVIRONMENT INTENT_SWEEP_ISA=${variant}
      SKIP_REGULAR_EXPRESSION "is not a variant of the sweep loops that this build holds and this CPU runs")
  endforeach()
endif()
