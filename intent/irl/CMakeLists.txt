# The sweep loops (sweep_loops.hpp), compiled once per instruction set: for the build machine alone
# when INTENT_MARCH is native (or the CPU is not x86-64), else for INTENT_MARCH and each wider x86-64
# level, the widest the CPU runs chosen at load time (sweep_dispatch.cpp).
set(intent_sweep_variants)
set(intent_sweep_definitions)
function(intent_sweep_variant namespace name march)
  set(target intent_sweep_loops_${namespace})
  add_library(${target} OBJECT sweep_loops.cpp deterministic_loops.cpp)
  target_compile_definitions(${target} PRIVATE INTENT_SWEEP_ISA=${namespace} INTENT_SWEEP_ISA_NAME="${name}")
  target_link_libraries(${target} PRIVATE intent_common Eigen3::Eigen)
  if(march)
    # After the directory's -march, so this one is the one that counts. Without contraction, a product
    # and a sum round apart as they do in the code compiled for the baseline, which recomputes some of
    # what the loops compute (SoftBellmanSolver::log_policy's Q); with it, the policy of ±1e3 rewards
    # summed to 1 only within 2e-12, against 1e-12 in every build whose code all rounds alike.
    target_compile_options(${target} PRIVATE -march=${march} -ffp-contract=off)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-array-bounds)
    endif()
  endif()
  set(intent_sweep_variants ${intent_sweep_variants} ${target} PARENT_SCOPE)
  set_property(GLOBAL APPEND PROPERTY INTENT_SWEEP_VARIANT_NAMES "${name}")
endfunction()

set(intent_x86_64 FALSE)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(intent_x86_64 TRUE)
endif()
if(INTENT_MARCH STREQUAL "native" OR NOT intent_x86_64)
  intent_sweep_variant(native native "")
  list(APPEND intent_sweep_definitions INTENT_SWEEP_NATIVE)
else()
  if(INTENT_MARCH)
    intent_sweep_variant(baseline "${INTENT_MARCH}" "")
  else()
    intent_sweep_variant(baseline "x86-64" "")
  endif()
  # The wider levels, where INTENT_MARCH is a level below them (another -march name: itself only).
  if(INTENT_MARCH MATCHES "^(|x86-64|x86-64-v2)$")
    intent_sweep_variant(x86_64_v3 x86-64-v3 x86-64-v3)
    list(APPEND intent_sweep_definitions INTENT_SWEEP_X86_64_V3)
  endif()
  if(INTENT_MARCH MATCHES "^(|x86-64|x86-64-v2|x86-64-v3)$")
    intent_sweep_variant(x86_64_v4 x86-64-v4 x86-64-v4)
    list(APPEND intent_sweep_definitions INTENT_SWEEP_X86_64_V4)
  endif()
endif()

set(intent_sweep_objects)
foreach(variant ${intent_sweep_variants})
  list(APPEND intent_sweep_objects $<TARGET_OBJECTS:${variant}>)
endforeach()

add_library(intent_irl
  sweep_kernels.cpp
  deterministic_sweeps.cpp
  sweep_dispatch.cpp
  ${intent_sweep_objects}
  soft_bellman.cpp
  maxent.cpp
  hard_bellman.cpp
  metrics.cpp
  experts.cpp
  lbfgs.cpp
  maxent_irl.cpp
  mlp_reward.cpp
  feature_reward.cpp
  laplace.cpp
  linear_map.cpp)
target_compile_definitions(intent_irl PRIVATE ${intent_sweep_definitions})
target_link_libraries(intent_irl PUBLIC intent_worlds PRIVATE OpenMP::OpenMP_CXX)

# A variant compiled for wider registers must define nothing another variant's code could link to.
list(LENGTH intent_sweep_variants intent_sweep_count)
if(intent_sweep_count GREATER 1)
  foreach(variant ${intent_sweep_variants})
    string(REPLACE "intent_sweep_loops_" "" namespace ${variant})
    add_custom_command(TARGET intent_irl POST_BUILD
      COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:${variant}>,|>"
              -DNAMESPACE=intent::irl::detail::${namespace} -P ${PROJECT_SOURCE_DIR}/cmake/check_isa_objects.cmake
      VERBATIM)
  endforeach()
endif()
